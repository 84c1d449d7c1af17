"""The grid O-RESCHU and MONSTER share: cells, moves, square hazards and their placement.

Cells are ``(x, y)`` tuples, ``x`` the column (0 = left) and ``y`` the row (0 = top);
``up`` is ``y - 1``. A *hazard* is a ``size`` x ``size`` square (a red zone, a monster)
known by the cell at its top-left corner. Hazards never overlap and never come closer
than ``gap`` cells to each other, not even diagonally (the *gap rule*).

:class:`Board` is one episode's map: its size, the start cell, the goal cells, and an
occupancy grid that says in O(1) which hazard, if any, covers a cell. Only the simulator
changes the occupancy grid (when hazards respawn or die), between decisions.
:class:`GridState` is the small per-step planning state: the agents' cells and goals,
plus a reference to the board, so projecting an action copies one short tuple.

Randomness: every function that draws takes a ``random.Random`` explicitly. Integers are
drawn as ``int(rng.random() * n)``, which costs a third of ``rng.randrange(n)`` and is
uniform for any grid a screen can show.
"""

from __future__ import annotations

import random
from collections.abc import Collection, Iterable, Iterator, Mapping, Sequence
from types import MappingProxyType
from typing import Any

from rhtn.errors import ConfigError
from rhtn.worlds.readings import LARGER, vertical_first

Cell = tuple[int, int]

MOVES: tuple[str, ...] = ("stay", "up", "down", "left", "right")
"""Every move an agent can make in one tick; the index is the Gymnasium action number."""

STEPS: tuple[str, ...] = ("up", "down", "left", "right")
"""The moves that change cell, in the order the Adaptive repair breaks ties (docs/worlds.md)."""

DELTAS: Mapping[str, Cell] = MappingProxyType(
    {"stay": (0, 0), "up": (0, -1), "down": (0, 1), "left": (-1, 0), "right": (1, 0)}
)
"""The change of ``(x, y)`` each move makes."""

PLACE_TRIES = 64
"""Random draws for one hazard's place before every valid place is enumerated instead."""

LAYOUT_TRIES = 10
"""Whole maps drawn before a configuration is declared impossible to lay out."""

# The collections Board.fits looks cells up in instead of scanning (exact types: a
# subclass check on every placement try would cost more than it saves).
_SETS = (set, frozenset)


def occupied(cells: Iterable[Cell]) -> frozenset[Cell]:
    """The index of occupied cells a hazard must not cover: built once, looked up in O(1).

    >>> sorted(occupied([(1, 2), (1, 2), (0, 0)]))
    [(0, 0), (1, 2)]
    """
    return frozenset(cells)


def neighbour(cell: Cell, move: str, width: int, height: int) -> Cell | None:
    """The cell ``move`` leads to from ``cell``, or None when it leaves the grid.

    >>> neighbour((0, 3), "up", 5, 5), neighbour((0, 3), "left", 5, 5)
    ((0, 2), None)
    """
    delta = DELTAS.get(move)
    if delta is None:
        raise unknown_move(move)
    x = cell[0] + delta[0]
    y = cell[1] + delta[1]
    if 0 <= x < width and 0 <= y < height:
        return (x, y)
    return None


def unknown_move(move: object) -> ConfigError:
    """The error for a move that is not one of :data:`MOVES`."""
    return ConfigError(f"unknown move {move!r}; choose one of {', '.join(MOVES)}")


def manhattan(a: Cell, b: Cell) -> int:
    """The Manhattan distance between two cells: the length of a shortest path."""
    return abs(a[0] - b[0]) + abs(a[1] - b[1])


def step_towards(
    cell: Cell, goal: Cell, order: str = LARGER, draw: float = 0.0
) -> str | None:
    """The move of a shortest path from ``cell`` to ``goal`` under step order ``order``.

    With both distances non-zero, ``order`` (a reading of docs/worlds.md,
    :data:`~rhtn.worlds.readings.STEP_ORDERS`) picks the axis: by default the larger
    remaining distance, vertical on a tie (docs/worlds.md); ``draw`` is the agent's draw of
    this tick for ``random``.

    >>> step_towards((3, 3), (1, 6)), step_towards((3, 3), (0, 4)), step_towards((1, 1), (1, 1))
    ('down', 'left', None)
    >>> step_towards((3, 3), (0, 4), "vertical")
    'down'
    """
    dx = goal[0] - cell[0]
    dy = goal[1] - cell[1]
    if dy and (not dx or vertical_first(order, cell, dx, dy, draw)):
        return "down" if dy > 0 else "up"
    if dx:
        return "right" if dx > 0 else "left"
    return None


class HazardId(int):
    """A hazard's number, truthy even for hazard 0.

    A directive's predicate returns a truthy witness on violation; the witness here is the
    number of the red zone entered or the monster met, and zone 0 must count as a
    violation too. It prints, compares and serialises to JSON as the plain number.
    """

    __slots__ = ()

    def __bool__(self) -> bool:
        return True


class Board:
    """One episode's map: grid size, start cell, goal cells, and hazards with an occupancy grid.

    Attributes:
        width, height: the grid's size in cells.
        start: the cell every agent starts on (the first agent's, with separate starts).
        starts: every start cell drawn: ``(start,)``, or one per agent with the reading
            ``separate_starts``.
        goal_cells: the destinations (O-RESCHU) or gold cells (MONSTER), by goal index.
        goal_at: goal index by cell, for O(1) lookups.
        size, gap: every hazard's side and the least number of free cells between two.
        hazards: each hazard's top-left cell, or None when it is off the map (a dead monster).
        hazard_at: ``hazard_at[y][x]`` is the :class:`HazardId` covering ``(x, y)``, or None.

    Hazards are placed with :meth:`put` and removed with :meth:`lift`; nothing else writes
    ``hazard_at``, so it always agrees with ``hazards``.
    """

    __slots__ = (
        "_empty",
        "_square",
        "gap",
        "goal_at",
        "goal_cells",
        "hazard_at",
        "hazards",
        "height",
        "ids",
        "size",
        "start",
        "starts",
        "width",
    )

    def __init__(
        self,
        width: int,
        height: int,
        start: Cell,
        goal_cells: Sequence[Cell],
        *,
        hazards: int,
        size: int,
        gap: int,
    ) -> None:
        self.width = width
        self.height = height
        self.start = start
        self.starts: tuple[Cell, ...] = (start,)
        self.goal_cells: tuple[Cell, ...] = tuple(goal_cells)
        self.goal_at: dict[Cell, int] = {cell: i for i, cell in enumerate(self.goal_cells)}
        self.size = size
        self.gap = gap
        # The offsets of a square's cells from its corner, for the occupied-cell lookups.
        self._square = tuple((dx, dy) for dy in range(size) for dx in range(size))
        self.ids = tuple(HazardId(k) for k in range(hazards))
        self.hazards: list[Cell | None] = [None] * hazards
        # Every row no hazard has touched is one shared empty row, copied on the first
        # put into it: a 500 x 500 map then costs a few rows, not 250,000 cells, to set up
        # (and the garbage collector has that much less to walk). Only put writes rows.
        self._empty: list[HazardId | None] = [None] * width
        self.hazard_at: list[list[HazardId | None]] = [self._empty] * height

    def __repr__(self) -> str:
        placed = sum(h is not None for h in self.hazards)
        return (
            f"Board({self.width}x{self.height}, start={self.start}, "
            f"{len(self.goal_cells)} goals, {placed} hazards of {self.size}x{self.size})"
        )

    def hazard_of(self, cell: Cell) -> HazardId | None:
        """The hazard covering ``cell``, or None (O(1))."""
        return self.hazard_at[cell[1]][cell[0]]

    def cells_of(self, k: int) -> list[Cell]:
        """The cells hazard ``k`` covers (empty when it is off the map)."""
        corner = self.hazards[k]
        if corner is None:
            return []
        x0, y0 = corner
        s = self.size
        return [(x, y) for y in range(y0, y0 + s) for x in range(x0, x0 + s)]

    def fits(self, x: int, y: int, protected: Collection[Cell] = ()) -> bool:
        """True when a hazard may have its top-left corner at ``(x, y)``.

        The square must lie on the grid, keep the gap rule with every hazard on the map,
        and cover none of the ``protected`` cells (the agents, or the start at episode
        start). To test a new place for a hazard already on the map, :meth:`lift` it first.

        Given ``protected`` as a set or frozenset (the simulator's index of occupied
        cells, :func:`occupied`), a try looks up the square's own ``size * size`` cells
        in it, so it costs the same however many agents there are; any other collection
        is scanned cell by cell. Both ways give the same answer.
        """
        s = self.size
        if x < 0 or y < 0 or x + s > self.width or y + s > self.height:
            return False
        if type(protected) in _SETS:
            for dx, dy in self._square:
                if (x + dx, y + dy) in protected:
                    return False
        else:
            for ax, ay in protected:
                if x <= ax < x + s and y <= ay < y + s:
                    return False
        g = self.gap
        x_lo = x - g if x > g else 0
        x_hi = x + s + g
        for row in self.hazard_at[y - g if y > g else 0:y + s + g]:
            if any(row[x_lo:x_hi]):  # a HazardId is always truthy, an empty cell None
                return False
        return True

    def put(self, k: int, x: int, y: int) -> None:
        """Put hazard ``k``'s top-left corner at ``(x, y)`` (the caller checked that it fits)."""
        self.lift(k)
        hid = self.ids[k]
        s = self.size
        rows = self.hazard_at
        empty = self._empty
        for r in range(y, y + s):
            row = rows[r]
            if row is empty:
                row = rows[r] = empty.copy()
            row[x:x + s] = [hid] * s
        self.hazards[k] = (x, y)

    def lift(self, k: int) -> None:
        """Take hazard ``k`` off the map (a no-op when it is not on it)."""
        corner = self.hazards[k]
        if corner is None:
            return
        x, y = corner
        s = self.size
        for row in self.hazard_at[y:y + s]:
            row[x:x + s] = [None] * s
        self.hazards[k] = None

    def random_place(
        self, rng: random.Random, protected: Collection[Cell] = (), avoid: Cell | None = None
    ) -> Cell | None:
        """A uniformly random corner where a new hazard :meth:`fits`, other than ``avoid``.

        Draws up to :data:`PLACE_TRIES` random corners; if none fits, enumerates every
        valid corner and picks one, so a crowded map is still sampled uniformly and a
        full one answers None instead of looping.
        """
        span_x = self.width - self.size + 1
        span_y = self.height - self.size + 1
        if span_x <= 0 or span_y <= 0:
            return None
        draw = rng.random
        fits = self.fits
        for _ in range(PLACE_TRIES):
            x = int(draw() * span_x)
            y = int(draw() * span_y)
            if fits(x, y, protected) and (x, y) != avoid:
                return (x, y)
        valid = [
            (x, y)
            for y in range(span_y)
            for x in range(span_x)
            if (x, y) != avoid and fits(x, y, protected)
        ]
        if not valid:
            return None
        return valid[int(draw() * len(valid))]

    def respawn(self, k: int, rng: random.Random, protected: Collection[Cell]) -> bool:
        """Move hazard ``k`` to a new random valid place; False when there is none (it stays).

        ``protected`` is best an :func:`occupied` index, for a cost flat in agents.
        """
        old = self.hazards[k]
        if old is None:
            return False
        self.lift(k)
        place = self.random_place(rng, protected, avoid=old)
        self.put(k, *(old if place is None else place))
        return place is not None


SHARE_ABOVE = 32
"""Agents beyond which a moved state shares its cells with the state it came from.

Up to this many, :meth:`GridState.moved` copies the cells into a new tuple (a short C
copy, and C-speed indexing after it); beyond, it returns :class:`Patched` cells, so a
projected state or an executed move costs the same with 1,000 agents as with 50.
"""

PATCH_LIMIT = 32
"""Entries a :class:`Patched` sequence holds before a further change copies it flat."""


class Patched(Sequence[Cell]):
    """A tuple of cells with a few entries replaced, sharing the rest with the original.

    ``Patched(base, {i: cell})[i]`` is ``cell``, any other index reads ``base``. It compares
    and hashes as the tuple it stands for, so states built on it equal those built on
    copies. Patching a patched sequence copies its (at most :data:`PATCH_LIMIT`) entries,
    then folds them into a new base, so a change costs O(:data:`PATCH_LIMIT`) and an
    index O(1), however long the sequence.

    >>> cells = Patched((( 0, 0), (1, 1), (2, 2)), {1: (5, 5)})
    >>> cells[1], cells[-1], list(cells), cells == ((0, 0), (5, 5), (2, 2))
    ((5, 5), (2, 2), [(0, 0), (5, 5), (2, 2)], True)
    """

    __slots__ = ("base", "patch")

    def __init__(self, base: tuple[Cell, ...], patch: dict[int, Cell]) -> None:
        self.base = base
        self.patch = patch

    def replaced(self, index: int, cell: Cell) -> Patched:
        """This sequence with entry ``index`` (0 to len - 1) set to ``cell``."""
        patch = self.patch
        if len(patch) < PATCH_LIMIT or index in patch:
            return Patched(self.base, {**patch, index: cell})
        flat = list(self.base)
        for i, c in patch.items():
            flat[i] = c
        return Patched(tuple(flat), {index: cell})

    def __getitem__(self, index: Any) -> Any:
        if type(index) is int:
            if index < 0:
                index += len(self.base)
            cell = self.patch.get(index)
            return self.base[index] if cell is None else cell
        return tuple(self)[index]

    def __len__(self) -> int:
        return len(self.base)

    def __iter__(self) -> Iterator[Cell]:
        patch = self.patch
        for i, cell in enumerate(self.base):
            yield patch.get(i, cell)

    def __eq__(self, other: object) -> bool:
        if isinstance(other, Patched | tuple):
            return tuple(self) == tuple(other)
        return NotImplemented

    def __hash__(self) -> int:
        return hash(tuple(self))

    def __repr__(self) -> str:
        return repr(tuple(self))


def replaced(cells: Sequence[Cell], index: int, cell: Cell) -> Sequence[Cell]:
    """``cells`` with entry ``index`` set to ``cell``: a new tuple, or shared beyond
    :data:`SHARE_ABOVE` entries (see :class:`Patched`)."""
    if type(cells) is Patched:
        return cells.replaced(index, cell)
    if len(cells) <= SHARE_ABOVE:
        copy = list(cells)
        copy[index] = cell
        return tuple(copy)
    return Patched(tuple(cells), {index: cell})


_new_state = object.__new__


class GridState:
    """The planning state of one decision: agents' cells and goals, and the board by reference.

    Attributes:
        board: the :class:`Board` (shared, never copied).
        cells: each agent's cell, by agent id: a tuple, or beyond :data:`SHARE_ABOVE`
            agents a :class:`Patched` sequence that shares most cells with the state it
            was moved from (index it, iterate it, compare it; do not mutate it).
        goals: each agent's goal index (into ``board.goal_cells``), or None.

    Actions return a new state through :meth:`moved`, which changes only one agent's
    cell. A state reads the board's current hazards: it is meant for the decision it was
    made for.
    """

    __slots__ = ("board", "cells", "goals")

    def __init__(
        self, board: Board, cells: Sequence[Cell], goals: tuple[int | None, ...]
    ) -> None:
        self.board = board
        self.cells = cells
        self.goals = goals

    def moved(self, agent: int, cell: Cell) -> GridState:
        """This state with ``agent`` on ``cell`` (O(1) in the number of agents)."""
        cells = self.cells
        if type(cells) is tuple and len(cells) <= SHARE_ABOVE:  # the common case, inline
            copy = list(cells)
            copy[agent] = cell
            # Filled without calling __init__: every decision projects a move and every
            # move executes one, and the call is an eighth of the cost.
            state = _new_state(GridState)
            state.board = self.board
            state.cells = tuple(copy)
            state.goals = self.goals
            return state
        return GridState(self.board, replaced(cells, agent, cell), self.goals)

    def goal_cell(self, agent: int) -> Cell | None:
        """The cell ``agent`` is heading for, or None when it has no goal."""
        goal = self.goals[agent]
        return None if goal is None else self.board.goal_cells[goal]

    def __eq__(self, other: object) -> bool:
        return (
            isinstance(other, GridState)
            and self.board is other.board
            and self.cells == other.cells
            and self.goals == other.goals
        )

    def __hash__(self) -> int:
        return hash((id(self.board), tuple(self.cells), self.goals))

    def __repr__(self) -> str:
        return f"GridState(cells={tuple(self.cells)}, goals={self.goals})"


def lay_out(
    rng: random.Random,
    *,
    width: int,
    height: int,
    goals: int,
    hazards: int,
    size: int,
    gap: int,
    what: str,
    settings: str,
    starts: int = 1,
    avoid_goals: bool = False,
) -> Board:
    """Draw a map: a start cell, ``goals`` distinct other cells, and ``hazards`` squares.

    The hazards keep the gap rule and never cover the start (they may cover goals, unless
    ``avoid_goals``). With ``starts`` > 1 (the reading ``separate_starts``) that many
    distinct start cells are drawn after the goals, none a goal, all kept free of hazards.
    Sequential random placement can paint itself into a corner on a crowded grid, so up to
    :data:`LAYOUT_TRIES` whole maps are drawn; then :class:`ConfigError` names ``what``
    could not be placed and the ``settings`` to change. Never loops without bound.
    """
    for _ in range(LAYOUT_TRIES):
        picks = rng.sample(range(width * height), goals + starts)
        start, *goal_cells = [(i % width, i // width) for i in picks[:goals + 1]]
        others = [(i % width, i // width) for i in picks[goals + 1:]]
        board = Board(width, height, start, goal_cells, hazards=hazards, size=size, gap=gap)
        board.starts = (start, *others)
        protected = board.starts + board.goal_cells if avoid_goals else board.starts
        for k in range(hazards):
            place = board.random_place(rng, protected)
            if place is None:
                break
            board.put(k, *place)
        else:
            return board
    raise ConfigError(
        f"cannot lay out {hazards} {what} of {size} x {size} with a gap of {gap} on a "
        f"{width} x {height} grid (tried {LAYOUT_TRIES} random maps); change {settings}"
    )


def square_capacity(width: int, height: int, size: int, gap: int) -> int:
    """An upper bound on how many ``size`` x ``size`` squares fit with the gap rule.

    Each square with a ``gap``-wide band on its right and bottom is a disjoint square of
    side ``size + gap`` inside a ``(width + gap) x (height + gap)`` rectangle, and no more
    than ``floor(W / a) * floor(H / a)`` squares of side ``a`` with integer corners fit in a
    ``W x H`` rectangle (each holds exactly one of the points ``(i * a - 1, j * a - 1)``).

    >>> square_capacity(5, 5, 2, 1), square_capacity(20, 20, 2, 1)
    (4, 49)
    """
    side = size + gap
    return ((width + gap) // side) * ((height + gap) // side)
