"""Plan-based repair (``adaptive-plan``): A(s) from feasible plans, not from one step (Section 6).

The paper: "In other task domains where the agent *can* be boxed in, no matter which
alternative it takes, then A(s) would be defined as the set of all first actions in
feasible plans for reaching g. If A(s) is empty, then our agent will cease its
execution." Here a feasible plan is a path to the goal over cells no hazard covers,
found by breadth-first search from the goal on the current map, and:

- A(s) is the clean moves (no directive broken by any outcome, wind included) whose cell
  still has a safe path to the goal; the repair takes the one whose path is shortest,
  ties in docs/worlds.md's order (up, down, left, right). Without wind that is exactly the first
  actions of the shortest safe paths.
- The repaired task list spells out the path's steps up to the first cell from which the
  HTN's own route (vertical distance first) is clear to the goal, then ``reach`` again.
  Handing back to ``reach`` only there is what keeps the agent from oscillating: a
  one-step repair would be undone by ``reach`` stepping straight back towards the goal,
  as the greedy repair is (``tests/worlds/test_planning.py`` draws such a map). The
  steps are still checked one by one when their turn comes, so a hazard that respawns
  onto the path is caught and repaired from the state of that decision.
- An empty A(s) stops the agent, and its decision says it is boxed in; when the goal
  itself is under a hazard no safe path reaches it, and the decision says that.
- With lookahead, the spelled-out steps and ``reach``'s route after them are clear on
  the current map, so the agent's n-step projection agrees with the plan.
- A directive conflict (no clean move, some directive soft) is resolved as the greedy
  repair does, with :func:`~rhtn.worlds.navigation.resolve_conflict`.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Sequence

from rhtn.htn.domain import Domain
from rhtn.htn.tasks import Task, format_task
from rhtn.rebel.directives import Discrepancy
from rhtn.rebel.repairs import Abandon, Repair
from rhtn.worlds.goals import goal_name
from rhtn.worlds.grid import DELTAS, STEPS, Board, Cell, GridState, manhattan, step_towards
from rhtn.worlds.navigation import STOPS, resolve_conflict, step_options
from rhtn.worlds.readings import LARGER

UNREACHABLE = -1
"""The distance of a cell with no safe path to the targets."""


def safe_distances(board: Board, targets: Sequence[Cell]) -> list[list[int]]:
    """``dist[y][x]``: the fewest steps from ``(x, y)`` to the nearest target, over free cells.

    Breadth-first search from every target at once, through cells no hazard covers;
    :data:`UNREACHABLE` where no such path exists. A target under a hazard is no target.
    """
    width, height = board.width, board.height
    hazard_at = board.hazard_at
    dist = [[UNREACHABLE] * width for _ in range(height)]
    queue: deque[Cell] = deque()
    for x, y in targets:
        if hazard_at[y][x] is None and dist[y][x] == UNREACHABLE:
            dist[y][x] = 0
            queue.append((x, y))
    while queue:
        x, y = queue.popleft()
        d = dist[y][x] + 1
        for nx, ny in ((x, y - 1), (x, y + 1), (x - 1, y), (x + 1, y)):
            if (
                0 <= nx < width
                and 0 <= ny < height
                and dist[ny][nx] == UNREACHABLE
                and hazard_at[ny][nx] is None
            ):
                dist[ny][nx] = d
                queue.append((nx, ny))
    return dist


def descend(dist: list[list[int]], cell: Cell) -> list[str]:
    """The moves of a shortest safe path from ``cell`` down ``dist`` to a target.

    Each step goes to a neighbour one step nearer, the first such in the order up, down,
    left, right; ``cell`` must have a finite distance.
    """
    moves = []
    x, y = cell
    height, width = len(dist), len(dist[0])
    while dist[y][x] > 0:
        for move in STEPS:
            dx, dy = DELTAS[move]
            nx, ny = x + dx, y + dy
            if 0 <= nx < width and 0 <= ny < height and dist[ny][nx] == dist[y][x] - 1:
                moves.append(move)
                x, y = nx, ny
                break
    return moves


def route_is_clear(board: Board, cell: Cell, goal: Cell, order: str = LARGER) -> bool:
    """True when ``reach``'s own route from ``cell`` (in step order ``order``) meets no hazard.

    Under ``step_order=random`` the route is projected with draws of 0 (vertical first).
    """
    hazard_at = board.hazard_at
    x, y = cell
    while (x, y) != goal:
        move = step_towards((x, y), goal, order)
        assert move is not None
        dx, dy = DELTAS[move]
        x, y = x + dx, y + dy
        if hazard_at[y][x] is not None:
            return False
    return True


def until_clear(
    board: Board, cell: Cell, moves: Sequence[str], goal: Cell, order: str = LARGER
) -> list[str]:
    """The first of ``moves`` from ``cell`` up to the first cell whose own route is clear."""
    taken = []
    x, y = cell
    for move in moves:
        if route_is_clear(board, (x, y), goal, order):
            break
        taken.append(move)
        dx, dy = DELTAS[move]
        x, y = x + dx, y + dy
    return taken


def compound_rest(tasks: Sequence[Task], agent: int, goal: int) -> list[Task]:
    """What follows the blocked step once an earlier plan's spelled-out steps are dropped.

    The steps after the blocked one belong to the path it was on; from the first
    compound task on (``reach``, a patient agent's ``patience``) the list is kept, with
    ``reach`` put first if it is missing.
    """
    rest = list(tasks[1:])
    while rest and rest[0][0] in DELTAS:
        rest.pop(0)
    if not rest or rest[0][0] != "reach":
        rest.insert(0, ("reach", agent, goal))
    return rest


def plan_around(
    domain: Domain,
    discrepancy: Discrepancy,
    state: GridState,
    tasks: Sequence[Task],
    *,
    hazard: str = "hazard",
    order: str = LARGER,
) -> Repair | Abandon:
    """The plan-based repair: the first step of a shortest safe path, spelled out until
    ``reach`` can take over, or a stop when no safe path is left (see the module docstring).

    ``hazard`` names the world's hazards in the note of a stop ("red zone", "monster");
    ``order`` is the world's step order (a reading of docs/worlds.md), which ``reach`` takes
    over with.
    """
    agent = discrepancy.agent
    goal = state.goals[agent]
    if goal is None:
        return Abandon("it has no goal to plan for")
    board = state.board
    target = board.goal_cells[goal]
    dist = safe_distances(board, [target])
    options = step_options(domain, state, agent)
    rest = compound_rest(tasks, agent, goal)
    feasible = []
    for task, after, breaks in options:
        x, y = after.cells[agent]
        if not breaks and dist[y][x] != UNREACHABLE:
            feasible.append((task, after, dist[y][x]))
    if not feasible:
        conflicted = [option for option in options if option[2]]
        if conflicted and not all(d.hard for d in domain.directives):
            return resolve_conflict(
                domain, conflicted, lambda after: manhattan(after.cells[agent], target),
                tasks, rest,
            )
        return Abandon(_boxed_in(board, target, goal, hazard), stop=True)
    best, after, steps = min(feasible, key=lambda f: f[2])  # min keeps the first of ties
    cell = after.cells[agent]
    path = [(move, agent) for move in until_clear(board, cell, descend(dist, cell), target, order)]
    alternatives = tuple((task, d + 1) for task, _, d in feasible)
    note = _why(steps + 1, path, goal)
    if tasks and best == tasks[0]:
        # The blocked step is on a shortest safe path (the trouble lay further ahead):
        # keep it, and spell out the rest of the path if reach cannot take over yet.
        if not path:
            return Repair(tuple(tasks), alternatives=alternatives, note=note)
        return Repair((best, *path, *rest), alternatives=alternatives, note=note)
    return Repair((best, *path, *rest), replacement=best, alternatives=alternatives, note=note)


def _boxed_in(board: Board, target: Cell, goal: int, hazard: str) -> str:
    """The note of the stop: the goal is covered, or every way to it is."""
    cover = board.hazard_of(target)
    name = goal_name(goal)
    if cover is not None:
        return f"{name} is inside {hazard} {cover}, so no safe path reaches it{STOPS}"
    return f"boxed in: no safe path to {name}{STOPS}"


def _why(steps: int, path: Sequence[Task], goal: int) -> str:
    """``"on a shortest safe path to pink (9 steps)"``, with the spelled-out steps if any."""
    plural = "" if steps == 1 else "s"
    where = f"on a shortest safe path to {goal_name(goal)} ({steps} step{plural})"
    if not path:
        return where
    return f"{where}; then {_runs(path)}, from where reach's own route is clear"


def _runs(path: Sequence[Task]) -> str:
    """``"up(0), 4 x right(0)"``: the steps, runs of three or more counted."""
    parts: list[str] = []
    i = 0
    while i < len(path):
        j = i
        while j < len(path) and path[j] == path[i]:
            j += 1
        step = format_task(path[i])
        parts.append(f"{j - i} x {step}" if j - i >= 3 else ", ".join([step] * (j - i)))
        i = j
    return ", ".join(parts)
