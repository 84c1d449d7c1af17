"""The HTN domain both worlds share: ``reach`` a goal cell one step at a time, and the repair.

Tasks (paper Sections 4 and 6):

- ``("reach", agent, goal)``: get ``agent`` onto goal cell number ``goal``. Two methods,
  tried in this order: ``navigate_distant`` (the goal is 2 or more cells away: one step
  that reduces the distance, then ``reach`` again) and ``navigate_close`` (the goal is
  adjacent: the one step onto it). A step reduces the vertical distance first, then the
  horizontal, so the steps follow a shortest path.
- ``("up", agent)``, ``("down", agent)``, ``("left", agent)``, ``("right", agent)``: the
  actions; each moves ``agent`` one cell and is not applicable off the grid.

:func:`steer_around` is the Adaptive repair of SPEC section 2: replace the blocked step
by the safe move closest to the goal.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

from rhtn.htn.domain import Domain
from rhtn.htn.tasks import Task, format_task
from rhtn.rebel.directives import Discrepancy
from rhtn.rebel.repairs import Abandon, Repair
from rhtn.worlds.goals import goal_name
from rhtn.worlds.grid import DELTAS, STEPS, GridState, manhattan, step_towards

BOXED_IN = "no safe move: boxed in"
"""The note of the abandonment when every move would violate a directive: the agent stops."""


def format_navigation_task(task: Task) -> str:
    """Render a task the paper's way, goals by colour: ``reach(3, pink)``, ``down(3)``."""
    if task[0] == "reach" and len(task) == 3 and type(task[2]) is int:
        return f"reach({task[1]}, {goal_name(task[2])})"
    return format_task(task)


def navigate_distant(state: GridState, agent: int, goal: int) -> list[Task] | None:
    """``reach`` when the goal is 2 or more cells away: one step closer, then ``reach`` again."""
    cell = state.cells[agent]
    target = state.board.goal_cells[goal]
    if manhattan(cell, target) < 2:
        return None
    return [(step_towards(cell, target), agent), ("reach", agent, goal)]


def navigate_close(state: GridState, agent: int, goal: int) -> list[Task] | None:
    """``reach`` when the goal is adjacent: the one step onto it."""
    cell = state.cells[agent]
    target = state.board.goal_cells[goal]
    if manhattan(cell, target) != 1:
        return None
    return [(step_towards(cell, target), agent)]


def _move_action(dx: int, dy: int) -> Callable[[GridState, int], GridState | None]:
    def move(state: GridState, agent: int) -> GridState | None:
        x, y = state.cells[agent]
        x += dx
        y += dy
        board = state.board
        if 0 <= x < board.width and 0 <= y < board.height:
            return state.moved(agent, (x, y))
        return None

    return move


def navigation_domain(name: str) -> Domain:
    """A domain with ``reach``, its two methods and the four moves; directives come later.

    Each world adds its directive and its repair procedures to the domain this returns.
    """
    domain = Domain(name, task_formatter=format_navigation_task)
    for step in STEPS:
        domain.add_action(_move_action(*DELTAS[step]), name=step)
    domain.add_method("reach", navigate_distant, name="navigate_distant")
    domain.add_method("reach", navigate_close, name="navigate_close")
    return domain


def safe_steps(domain: Domain, state: GridState, agent: int) -> list[tuple[Task, GridState]]:
    """A(s): the moves (not stay) that stay on the grid and violate no directive, in tie order."""
    safe = []
    for step in STEPS:
        task = (step, agent)
        after = domain.apply(state, task)
        if after is None:
            continue
        if any(d.predicate(after, agent) for d in domain.directives):
            continue
        safe.append((task, after))
    return safe


def steer_around(
    domain: Domain, discrepancy: Discrepancy, state: GridState, tasks: Sequence[Task]
) -> Repair | Abandon:
    """Replace the blocked step by the safe move that ends closest to the goal (SPEC 2).

    ``a = argmin over A(s) of manhattan(a(s), goal)``, ties to the first of up, down, left,
    right; an empty A(s) abandons with :data:`BOXED_IN`. When nothing follows the blocked
    step (``navigate_close`` leaves no ``reach`` behind it), ``reach`` is put back after
    the replacement so the agent still heads for its goal after stepping aside.
    """
    agent = discrepancy.agent
    goal = state.goals[agent]
    if goal is None:
        return Abandon("it has no goal to steer towards")
    target = state.board.goal_cells[goal]
    scored = [
        (task, manhattan(after.cells[agent], target))
        for task, after in safe_steps(domain, state, agent)
    ]
    if not scored:
        return Abandon(BOXED_IN)
    best, distance = min(scored, key=_distance)  # min keeps the first of equal distances
    rest = list(tasks[1:]) or [("reach", agent, goal)]
    return Repair(
        [best, *rest],
        replacement=best,
        alternatives=tuple(scored),
        note=_why(best, distance, scored, goal),
    )


def _distance(scored: tuple[Task, int]) -> int:
    return scored[1]


def _why(best: Task, distance: int, scored: list[tuple[Task, int]], goal: int) -> str:
    """``"9 steps from pink instead of 11"``: the choice against the next best safe move."""
    where = f"{distance} step{'' if distance == 1 else 's'} from {goal_name(goal)}"
    others = [(task, d) for task, d in scored if task != best]
    if not others:
        return f"{where}, the only safe move"
    runner_up, other = min(others, key=_distance)
    if other == distance:
        return (
            f"{where}, as close as {format_task(runner_up)} and first in the order "
            f"up, down, left, right"
        )
    return f"{where} instead of {other}"


def repairs_for(
    domain: Domain,
    before: Callable[[Discrepancy, GridState], Abandon | None] | None = None,
) -> Callable[[Discrepancy, GridState, Sequence[Task]], Any]:
    """A repair procedure: ``before`` may abandon first, else :func:`steer_around`."""

    def repair(discrepancy: Discrepancy, state: GridState, tasks: Sequence[Task]) -> Any:
        if before is not None:
            verdict = before(discrepancy, state)
            if verdict is not None:
                return verdict
        return steer_around(domain, discrepancy, state, tasks)

    return repair
