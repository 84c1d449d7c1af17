"""The HTN domain both worlds share: ``reach`` a goal cell one step at a time, and the repair.

Tasks (paper Sections 4 and 6):

- ``("reach", agent, goal)``: get ``agent`` onto goal cell number ``goal``. Two methods,
  tried in this order: ``navigate_distant`` (the goal is 2 or more cells away: one step
  that reduces the distance, then ``reach`` again) and ``navigate_close`` (the goal is
  adjacent: the one step onto it). A step reduces one of the two distances, so the steps
  follow a shortest path; which one, when both are non-zero, is the reading
  ``step_order`` (a reading of docs/worlds.md; default: the larger remaining one, vertical on
  a tie).
- ``("up", agent)``, ``("down", agent)``, ``("left", agent)``, ``("right", agent)``: the
  actions; each moves ``agent`` one cell and is not applicable off the grid. Under wind
  (``wind > 0``) they project to a :class:`~rhtn.worlds.wind.Belief` over every landing.
- ``("stay", agent)``, only in the domains of agents that wait (``adaptive-wait``) and
  under the reading ``repair_stay``.

:func:`steer_around` is the Adaptive repair of docs/worlds.md: replace the blocked step
by the safe move closest to the goal, under the readings of ties, stay, reversal and
distance (:class:`~rhtn.worlds.readings.NavigationReadings`). Beyond the paper it also
resolves directive conflicts (:mod:`rhtn.rebel.conflicts`) and, for an agent that looks
ahead, prefers a move whose projection stays clear as far as the agent looks.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable, Sequence
from typing import Any

from rhtn.htn.domain import Domain
from rhtn.htn.tasks import Task, format_task
from rhtn.rebel.conflicts import Candidate, hard_blockers, least_violating
from rhtn.rebel.directives import Directive, Discrepancy
from rhtn.rebel.repairs import Abandon, Repair
from rhtn.worlds.goals import goal_name
from rhtn.worlds.grid import DELTAS, STEPS, Board, Cell, GridState, manhattan, step_towards
from rhtn.worlds.readings import (
    LARGER,
    PATH,
    NavigationReadings,
    ReadingMemory,
    tie_order,
    vertical_first,
)
from rhtn.worlds.wind import windy_move

_DEFAULT_READINGS = NavigationReadings()
_NO_MEMORY = ReadingMemory()

BOXED_IN = "no safe move: boxed in"
"""The note of the abandonment when every move would violate a directive: the agent stops."""

STOPS = "; it stops"
"""How every other note of an abandonment that stops the agent for good ends, for readers.

Code tells a stop from a plain abandonment by ``Abandon(stop=True)``, which the decision's
event carries as ``stop``; this ending only keeps the sentences saying it.
"""


def format_navigation_task(task: Task) -> str:
    """Render a task the paper's way, goals by colour: ``reach(3, pink)``, ``down(3)``."""
    if task[0] == "reach" and len(task) == 3 and type(task[2]) is int:
        return f"reach({task[1]}, {goal_name(task[2])})"
    if task[0] == "patience" and len(task) == 3 and type(task[2]) is int:
        return f"patience({task[1]}, {task[2]} tick{'' if task[2] == 1 else 's'} left)"
    return format_task(task)


def navigate_distant(state: GridState, agent: int, goal: int) -> list[Task] | None:
    """``reach`` when the goal is 2 or more cells away: one step closer, then ``reach`` again.

    The step follows docs/worlds.md's default order (the larger distance first); the domains of
    :func:`navigation_domain` use :func:`reach_methods` for the configured order.
    """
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


def reach_methods(
    order: str, memory: ReadingMemory
) -> tuple[Callable[..., list[Task] | None], Callable[..., list[Task] | None]]:
    """``navigate_distant`` and ``navigate_close`` whose steps follow step order ``order``.

    ``memory`` holds each agent's draw of the tick, for ``step_order=random``. Every
    decision of every agent calls one of them, so they compute the distance and the
    step inline (the default order's rule, :func:`~rhtn.worlds.grid.step_towards`'s,
    written out; the other orders ask :func:`~rhtn.worlds.readings.vertical_first`).
    """
    larger = order == LARGER

    def distant(state: GridState, agent: int, goal: int) -> list[Task] | None:
        x, y = state.cells[agent]
        gx, gy = state.board.goal_cells[goal]
        dx = gx - x
        dy = gy - y
        ax = dx if dx >= 0 else -dx
        ay = dy if dy >= 0 else -dy
        if ax + ay < 2:
            return None
        if dy and (not dx or (
            ay >= ax if larger else vertical_first(order, (x, y), dx, dy,
                                                   memory.order_draw(agent))
        )):
            return [("down" if dy > 0 else "up", agent), ("reach", agent, goal)]
        return [("right" if dx > 0 else "left", agent), ("reach", agent, goal)]

    def close(state: GridState, agent: int, goal: int) -> list[Task] | None:
        x, y = state.cells[agent]
        gx, gy = state.board.goal_cells[goal]
        dx = gx - x
        dy = gy - y
        if dx == 0 and (dy == 1 or dy == -1):
            return [("down" if dy > 0 else "up", agent)]
        if dy == 0 and (dx == 1 or dx == -1):
            return [("right" if dx > 0 else "left", agent)]
        return None

    distant.__doc__ = navigate_distant.__doc__
    close.__doc__ = navigate_close.__doc__
    return distant, close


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


def stay(state: GridState, agent: int) -> GridState:
    """The action ``stay``: the agent waits where it is (no cost, no drift)."""
    return state


def patience_left(state: GridState, agent: int, ticks: int) -> list[Task]:
    """``patience(agent, ticks)`` decomposes to nothing: it only carries the ticks left.

    A patient agent's repair keeps this task at the end of its task list and reads how
    many more ticks it may wait for its goal (see :mod:`rhtn.worlds.patience`).
    """
    return []


def navigation_domain(
    name: str,
    *,
    wind: bool = False,
    waits: bool = False,
    readings: NavigationReadings | None = None,
    memory: ReadingMemory | None = None,
) -> Domain:
    """A domain with ``reach``, its two methods and the four moves; directives come later.

    Each world adds its directive and its repair procedures to the domain this returns.
    ``wind`` makes the moves project every landing (:mod:`rhtn.worlds.wind`); ``waits``
    adds the ``stay`` action and the ``patience`` task of an agent that waits;
    ``readings`` (default semantics v2's) sets the step order, and adds ``stay`` under
    ``repair_stay``; ``memory`` is the world's (random draws per tick).
    """
    readings = readings or _DEFAULT_READINGS
    domain = Domain(name, task_formatter=format_navigation_task)
    for step in STEPS:
        action = windy_move(step) if wind else _move_action(*DELTAS[step])
        domain.add_action(action, name=step)
    if waits or readings.repair_stay:
        domain.add_action(stay, name="stay")
    if waits:
        domain.add_method("patience", patience_left, name="patience_left")
    distant, close = reach_methods(readings.step_order, memory or _NO_MEMORY)
    domain.add_method("reach", distant, name="navigate_distant")
    domain.add_method("reach", close, name="navigate_close")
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


def step_options(
    domain: Domain, state: GridState, agent: int, steps: Sequence[str] = STEPS
) -> list[tuple[Task, GridState, tuple[Directive, ...]]]:
    """Every on-grid move of ``steps`` (default: the four, not stay, in docs/worlds.md's tie order),
    its projected state and what it breaks.

    Under wind the projected state is a belief, and a directive counts as broken when
    any landing breaks it.
    """
    options = []
    actions, directives = domain.actions, domain.directives
    for step in steps:
        task = (step, agent)
        move = actions.get(step)
        # domain.apply's projection, called directly (a missing move: apply's error).
        after = move(state, agent) if move is not None else domain.apply(state, task)
        if after is None:
            continue
        breaks: tuple[Directive, ...] = ()  # most moves break nothing: no tuple to build
        for directive in directives:
            if directive.predicate(after, agent):
                breaks += (directive,)
        options.append((task, after, breaks))
    return options


def clear_depth(
    domain: Domain,
    after: GridState,
    agent: int,
    target: Cell,
    horizon: int,
    order: str = _DEFAULT_READINGS.step_order,
    draw: float = 0.0,
) -> int:
    """How many actions ahead a move whose result ``after`` is clean stays clear (1..horizon).

    Projects what ``reach`` does next from ``after``, the HTN's shortest path (in step
    order ``order``, with the agent's ``draw`` of the tick), checking every directive on
    each projected state, as an agent with ``lookahead=horizon`` will. Reaching the goal
    first counts as clear to the horizon.
    """
    state = after
    for depth in range(2, horizon + 1):
        move = step_towards(state.cells[agent], target, order, draw)
        if move is None:
            return horizon
        state = domain.apply(state, (move, agent))
        if state is None or any(d.predicate(state, agent) for d in domain.directives):
            return depth - 1
    return horizon


def stop_for_conflict(domain: Domain, candidates: Sequence[Candidate]) -> Abandon:
    """The abandonment when no candidate move is left: boxed in, or only hard breaks left."""
    if all(d.hard for d in domain.directives):
        return Abandon(BOXED_IN, stop=True)  # docs/worlds.md: an empty A(s) stops the agent
    blockers = hard_blockers(candidates)
    return Abandon(
        f"only hard directives remain: every move breaks {', '.join(blockers)}{STOPS}"
        if blockers else BOXED_IN,
        alternatives=tuple((c.action, c.score) for c in candidates),
        stop=True,
    )


def resolve_conflict(
    domain: Domain,
    options: Sequence[tuple[Task, GridState, tuple[Directive, ...]]],
    score: Callable[[GridState], float],
    tasks: Sequence[Task],
    rest: Sequence[Task],
) -> Repair | Abandon:
    """No clean move: break only the lowest-priority soft directives, or stop (Section 8).

    Every option is a :class:`~rhtn.rebel.conflicts.Candidate`; the chosen one replaces
    the blocked step (``tasks[0]``) and ``rest`` follows it, and the justification
    becomes the note. When the chosen step is the blocked one itself, the task list is
    kept as it is, so the agent goes ahead with it and its decision carries the
    justification.
    """
    candidates = [Candidate(task, breaks, score(after)) for task, after, breaks in options]
    choice = least_violating(candidates, format_navigation_task)
    if choice is None:
        return stop_for_conflict(domain, candidates)
    best = choice.candidate.action
    return replace_step(tasks, best, rest, tuple((c.action, c.score) for c in candidates),
                        choice.justification)


def replace_step(
    tasks: Sequence[Task],
    best: Task,
    rest: Sequence[Task],
    alternatives: tuple[Any, ...],
    note: str,
) -> Repair:
    """The repair that puts ``best`` in place of the blocked step, ``rest`` after it.

    Choosing the blocked step itself (possible only when it breaks a soft directive or a
    look further ahead found the trouble) keeps the task list unchanged: the agent then
    goes ahead with it, and the engine records the note (an ``unchanged`` event).
    """
    if tasks and best == tasks[0]:
        return Repair(tuple(tasks), alternatives=alternatives, note=note)
    return Repair((best, *rest), replacement=best, alternatives=alternatives, note=note)


def path_lengths(board: Board, goal: Cell) -> list[list[int]]:
    """``lengths[y][x]``: the fewest steps from ``(x, y)`` to ``goal`` through hazard-free cells.

    Breadth-first search from ``goal`` (counted as reachable even when covered: the path's
    cells before it are free); ``-1`` where no such path exists. The distance of the
    reading ``repair_distance=path``.
    """
    width, height = board.width, board.height
    hazard_at = board.hazard_at
    lengths = [[-1] * width for _ in range(height)]
    lengths[goal[1]][goal[0]] = 0
    queue: deque[Cell] = deque([goal])
    while queue:
        x, y = queue.popleft()
        d = lengths[y][x] + 1
        for nx, ny in ((x, y - 1), (x, y + 1), (x - 1, y), (x + 1, y)):
            if (
                0 <= nx < width
                and 0 <= ny < height
                and lengths[ny][nx] < 0
                and hazard_at[ny][nx] is None
            ):
                lengths[ny][nx] = d
                queue.append((nx, ny))
    return lengths


def distance_to(
    readings: NavigationReadings, board: Board, target: Cell
) -> Callable[[Cell], int]:
    """How far a cell is from ``target`` under the reading ``repair_distance``.

    Manhattan distance, or (``path``) the length of a shortest hazard-free path; a cell
    with no such path is farther than any with one (its Manhattan distance plus the
    number of cells), so those still order among themselves.
    """
    if readings.repair_distance != PATH:
        return lambda cell: manhattan(cell, target)
    lengths = path_lengths(board, target)
    far = board.width * board.height

    def path(cell: Cell) -> int:
        d = lengths[cell[1]][cell[0]]
        return d if d >= 0 else far + manhattan(cell, target)

    return path


def repair_options(
    domain: Domain,
    state: GridState,
    agent: int,
    readings: NavigationReadings,
    memory: ReadingMemory,
) -> list[tuple[Task, GridState, tuple[Directive, ...]]]:
    """The candidates of the greedy repair, in tie order, under the readings.

    The four moves in the order ``repair_ties`` gives; ``stay`` last under
    ``repair_stay`` (it breaks what the current state breaks); without the move back
    onto the cell the agent has just left under ``repair_no_reversal``.
    """
    ties = tie_order(readings.repair_ties, memory.tie_draw(agent))
    options = step_options(domain, state, agent, ties)
    if readings.repair_no_reversal:
        back = memory.last_cell(agent)
        options = [o for o in options if o[1].cells[agent] != back]
    if readings.repair_stay:
        breaks = tuple(d for d in domain.directives if d.predicate(state, agent))
        options.append((("stay", agent), state, breaks))
    return options


def steer_around(
    domain: Domain,
    discrepancy: Discrepancy,
    state: GridState,
    tasks: Sequence[Task],
    *,
    lookahead: int = 1,
    readings: NavigationReadings | None = None,
    memory: ReadingMemory | None = None,
) -> Repair | Abandon:
    """Replace the blocked step by the safe move that ends closest to the goal (docs/worlds.md).

    ``a = argmin over A(s) of manhattan(a(s), goal)``, ties to the first of up, down, left,
    right; an empty A(s) abandons with :data:`BOXED_IN`. When nothing follows the blocked
    step (``navigate_close`` leaves no ``reach`` behind it), ``reach`` is put back after
    the replacement so the agent still heads for its goal after stepping aside.
    ``readings`` (default semantics v2's) may change the tie order, add ``stay`` to A(s),
    forbid the move straight back and measure distance along hazard-free paths
    (:func:`repair_options`, :func:`distance_to`); ``memory`` is the world's.

    Beyond the paper: with ``lookahead`` n > 1, the safe moves whose projection stays
    clear for the most actions (up to n, :func:`clear_depth`) are preferred, then the
    closest; when none is clear all the way, the agent goes ahead with the one that stays
    clear longest, and its decision says so. When no move is clean and some directive is
    soft, :func:`resolve_conflict` picks the least-violating move.

    The note is left empty when nobody reads it (``discrepancy.recorded`` False); the
    choice is the same.
    """
    agent = discrepancy.agent
    goal = state.goals[agent]
    if goal is None:
        return Abandon("it has no goal to steer towards")
    board = state.board
    target = board.goal_cells[goal]
    readings = readings or _DEFAULT_READINGS
    memory = memory or _NO_MEMORY
    options = repair_options(domain, state, agent, readings, memory)
    # The Manhattan distance (the default reading) is computed inline below.
    path = distance_to(readings, board, target) if readings.repair_distance == PATH else None
    rest = list(tasks[1:]) or [("reach", agent, goal)]
    tx, ty = target
    scored: list[tuple[Task, int]] = []
    clean: list[GridState] = []
    closest: tuple[Task, int] | None = None  # the first of the closest: ties keep the order
    for task, after, breaks in options:
        if breaks:
            continue
        cell = after.cells[agent]
        if path is None:
            dx, dy = cell[0] - tx, cell[1] - ty
            d = (dx if dx >= 0 else -dx) + (dy if dy >= 0 else -dy)
        else:
            d = path(cell)
        scored.append((task, d))
        clean.append(after)
        if closest is None or d < closest[1]:
            closest = scored[-1]
    if closest is None:
        distance = path or distance_to(readings, board, target)
        return resolve_conflict(
            domain, options, lambda after: distance(after.cells[agent]), tasks, rest
        )
    noted = discrepancy.recorded
    if lookahead <= 1:
        best, steps = closest
        # The tie order only for the note: repair_options drew the same one (a function
        # of the reading and the agent's draw of the tick).
        note = (_why(best, steps, scored, goal,
                     tie_order(readings.repair_ties, memory.tie_draw(agent)))
                if noted else "")
    else:
        order, draw = readings.step_order, memory.order_draw(agent)
        depths = [
            clear_depth(domain, after, agent, target, lookahead, order, draw)
            for after in clean
        ]
        k = min(range(len(scored)), key=lambda i: (-depths[i], scored[i][1]))
        best, steps = scored[k]
        note = _why_ahead(best, steps, depths[k], lookahead, goal) if noted else ""
    return replace_step(tasks, best, rest, tuple(scored), note)


def _distance(scored: tuple[Task, int]) -> int:
    return scored[1]


def _why(
    best: Task, distance: int, scored: list[tuple[Task, int]], goal: int,
    ties: Sequence[str] = STEPS,
) -> str:
    """``"9 steps from pink instead of 11"``: the choice against the next best safe move.

    ``ties`` is the order equal distances were broken in, named only when one was.
    """
    where = f"{distance} step{'' if distance == 1 else 's'} from {goal_name(goal)}"
    others = [(task, d) for task, d in scored if task != best]
    if not others:
        return f"{where}, the only safe move"
    runner_up, other = min(others, key=_distance)
    if other == distance:
        return (
            f"{where}, as close as {format_task(runner_up)} and first in the order "
            f"{', '.join(ties)}"
        )
    return f"{where} instead of {other}"


def _why_ahead(best: Task, distance: int, depth: int, lookahead: int, goal: int) -> str:
    """The note of a choice made looking ``lookahead`` actions ahead."""
    where = f"{distance} step{'' if distance == 1 else 's'} from {goal_name(goal)}"
    if depth >= lookahead:
        return f"{where}, clear {lookahead} actions ahead"
    return (
        f"{where}; no safe move stays clear {lookahead} actions ahead, "
        f"{format_task(best)} stays clear longest ({depth})"
    )
