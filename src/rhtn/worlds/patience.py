"""Patience (``adaptive-wait``): wait beside a covered goal for its hazard to move.

When the goal cell itself is inside a hazard, no safe path reaches it: the plan-based
repair stops, the greedy one circles the hazard, the Coward abandons. But when hazards
respawn (p > 0) the cover is temporary, and the agent that waits next to it gets in as
soon as it moves. ``adaptive-wait`` is ``adaptive-plan`` with that patience:

- On a D-discrepancy while its goal is covered and p > 0, the agent heads (by a
  shortest safe path, spelled out) for a *waiting cell*: a free cell, reachable by a safe
  path, as near the goal as any such cell (beside it, when a side is free). There it
  takes ``stay`` (no cost, no drift) while ``reach``'s step onto the hazard stays blocked,
  and steps in at the first decision after the hazard has moved.
- **The bound**: at most ``patience`` ticks of waiting per goal, in all (default
  :data:`DEFAULT_PATIENCE`, 20: 1/p at the paper's smallest nonzero p = 0.05, the mean
  number of ticks a given hazard takes to respawn there). The ticks left ride at the end
  of the task list as ``patience(agent, ticks)``, so every decision reads them and the
  trace shows them.
- **When it runs out** the agent abandons its goal, with a note that says how long it
  waited and what still covers the goal: in O-RESCHU it then stays where it is with the
  points it has left (status ``abandoned``, as Nonadaptive's), in MONSTER the user gives
  it the next gold cell (as the Coward's abandonment does).
- With p = 0 hazards never move, so waiting is pointless: the agent does what
  ``adaptive-plan`` does (O-RESCHU: stops, since no safe path reaches the goal; MONSTER:
  the Coward abandons the gold cell).
- While the goal is free the repair is ``adaptive-plan``'s.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable, Sequence

from rhtn.htn.domain import Domain
from rhtn.htn.tasks import Task
from rhtn.rebel.directives import Discrepancy
from rhtn.rebel.repairs import Abandon, Repair
from rhtn.worlds.goals import goal_name
from rhtn.worlds.grid import Board, Cell, GridState, manhattan
from rhtn.worlds.navigation import STOPS, step_options
from rhtn.worlds.planning import UNREACHABLE, compound_rest, descend, plan_around, safe_distances
from rhtn.worlds.readings import LARGER

DEFAULT_PATIENCE = 20
"""Ticks of waiting per goal: 1/p at the paper's smallest nonzero p (0.05)."""

STAY = "stay"
"""The waiting action: MOVES' ``stay``."""


def ticks_left(tasks: Sequence[Task], agent: int, patience: int) -> int:
    """The ticks of patience the task list still carries, or ``patience`` when it has none."""
    for task in tasks:
        if task[0] == "patience" and len(task) == 3 and task[1] == agent:
            return task[2]
    return patience


def with_patience(rest: Sequence[Task], agent: int, ticks: int) -> list[Task]:
    """``rest`` with its ``patience`` task (if any) replaced by ``patience(agent, ticks)``, last."""
    return [t for t in rest if t[0] != "patience"] + [("patience", agent, ticks)]


def waiting_cells(board: Board, start: Cell, goal: Cell) -> list[Cell]:
    """The free cells reachable from ``start`` by a safe path that come nearest ``goal``.

    In the order breadth-first search from ``start`` meets them (neighbours up, down,
    left, right), so the nearest to the agent comes first. Empty when the agent has no
    free cell to go to (it is boxed in on a covered cell, which a careful agent never is).
    """
    width, height = board.width, board.height
    hazard_at = board.hazard_at
    seen = {start}
    queue = deque([start])
    best: list[Cell] = []
    nearest = None
    while queue:
        x, y = queue.popleft()
        if hazard_at[y][x] is None:
            gap = manhattan((x, y), goal)
            if nearest is None or gap < nearest:
                nearest, best = gap, [(x, y)]
            elif gap == nearest:
                best.append((x, y))
        for nx, ny in ((x, y - 1), (x, y + 1), (x - 1, y), (x + 1, y)):
            if (
                0 <= nx < width
                and 0 <= ny < height
                and (nx, ny) not in seen
                and hazard_at[ny][nx] is None
            ):
                seen.add((nx, ny))
                queue.append((nx, ny))
    return best


def wait_beside(
    domain: Domain,
    discrepancy: Discrepancy,
    state: GridState,
    tasks: Sequence[Task],
    *,
    patience: int = DEFAULT_PATIENCE,
    p: float = 0.0,
    hazard: str = "hazard",
    before: Callable[[Discrepancy, GridState], Abandon | None] | None = None,
    order: str = LARGER,
) -> Repair | Abandon:
    """The patient repair (see the module docstring).

    ``p`` is the world's respawn probability, ``hazard`` the name of its hazards, and
    ``before`` the world's own check that may abandon first (the Coward's), used only
    when the agent does not wait; ``order`` is the world's step order (a reading of docs/worlds.md).
    """
    agent = discrepancy.agent
    goal = state.goals[agent]
    if goal is None:
        return Abandon("it has no goal to wait for")
    board = state.board
    target = board.goal_cells[goal]
    cover = board.hazard_of(target)
    if cover is None or p <= 0.0:
        verdict = before(discrepancy, state) if before is not None else None
        return verdict or plan_around(domain, discrepancy, state, tasks, hazard=hazard,
                                      order=order)
    name = goal_name(goal)
    covered = f"{name} is inside {hazard} {cover}"
    left = ticks_left(tasks, agent, patience)
    rest = compound_rest(tasks, agent, goal)
    here = state.cells[agent]
    spots = waiting_cells(board, here, target)
    if here in spots:
        wait = (STAY, agent)
        if tasks and tasks[0] == wait:
            # Already waiting: looking further ahead meets the hazard again. The same
            # list goes ahead, so one decision never spends more than one tick.
            return Repair(tuple(tasks), note=f"{covered}: it waits beside it ({left} of "
                                            f"{patience} ticks of patience left)")
        if left <= 0:
            return Abandon(
                f"waited {patience} tick{'' if patience == 1 else 's'} beside {name}; "
                f"{hazard} {cover} still covers it"
            )
        return Repair(
            (wait, *with_patience(rest, agent, left - 1)),
            replacement=wait,
            note=f"{covered}: it waits beside it for the {hazard} to move "
                 f"({left - 1} of {patience} ticks of patience left)",
        )
    dist = safe_distances(board, spots)
    feasible = []
    for task, after, breaks in step_options(domain, state, agent):
        x, y = after.cells[agent]
        if not breaks and dist[y][x] != UNREACHABLE:
            feasible.append((task, after, dist[y][x]))
    if not feasible:
        return Abandon(f"{covered}, and no safe move leads to a cell beside it{STOPS}", stop=True)
    best, after, steps = min(feasible, key=lambda f: f[2])  # min keeps the first of ties
    path = [(move, agent) for move in descend(dist, after.cells[agent])]
    return Repair(
        (best, *path, *with_patience(rest, agent, left)),
        replacement=best,
        alternatives=tuple((task, d + 1) for task, _, d in feasible),
        note=f"{covered}: it heads for a cell beside it to wait there, "
             f"{steps + 1} step{'' if steps == 0 else 's'} away",
    )
