"""Wind: nondeterministic moves, and the projected check over every outcome (paper Section 8).

The paper's example: "due to wind conditions, when executing the action up from a
location in cell (x, y), an agent may find itself in location (x, y-1) or (x+1, y-1)".
With the world setting ``wind=q``, each step (not ``stay``) drifts with probability
``q``: the agent lands on a cell beside the one it aimed at, one cell across the
direction of the move, either side with probability ``q / 2``. ``up`` from ``(x, y)``
lands on ``(x, y-1)``, ``(x-1, y-1)`` or ``(x+1, y-1)``.

- A drift that would leave the grid does not happen: the agent lands on the cell it
  aimed at (the edge of the map stops the wind). A move whose aimed cell is off the
  grid is not applicable, with or without wind.
- One draw from the episode's own ``wind`` stream per step decides the drift, so turning
  wind on shifts none of the other streams (map, user, respawn, place, fight).
- A drifted step is one step: it costs as a step between its two cells does, and ends
  inside a hazard (a D-discrepancy) if its landing cell does.

Planning: the projected state of a step is a :class:`Belief`, the set of states the
world may be in after it, one per outcome. The directives are checked on every outcome
(:func:`on_every_outcome`): a careful agent refuses a step if *any* outcome would violate
a directive, so under wind it still incurs no D-discrepancy. The HTN's methods read the
belief's nominal cells (where the agent aimed), so planning goes on as without wind;
further steps (lookahead) move every outcome, so the belief spreads with each one.
"""

from __future__ import annotations

import random
from collections.abc import Callable, Mapping
from types import MappingProxyType
from typing import Any

from rhtn.worlds.energy import Costs, EnergyState
from rhtn.worlds.grid import DELTAS, Cell, GridState

#: The offset of each step's two drift cells: across the direction of the move.
ACROSS: Mapping[str, tuple[Cell, Cell]] = MappingProxyType({
    "up": ((-1, 0), (1, 0)),
    "down": ((-1, 0), (1, 0)),
    "left": ((0, -1), (0, 1)),
    "right": ((0, -1), (0, 1)),
})


def outcomes(cell: Cell, move: str, width: int, height: int) -> tuple[Cell, ...]:
    """Every cell ``move`` may land on from ``cell`` under wind: aimed cell first.

    A move off the grid leaves the agent where it is; a drift off the grid does not
    happen.

    >>> outcomes((0, 3), "up", 5, 5)
    ((0, 2), (1, 2))
    >>> outcomes((0, 0), "up", 5, 5)
    ((0, 0),)
    """
    dx, dy = DELTAS[move]
    x, y = cell[0] + dx, cell[1] + dy
    if not (0 <= x < width and 0 <= y < height):
        return (cell,)
    found = [(x, y)]
    for ax, ay in ACROSS.get(move, ()):
        if 0 <= x + ax < width and 0 <= y + ay < height:
            found.append((x + ax, y + ay))
    return tuple(found)


def drift(
    rng: random.Random, q: float, cell: Cell, move: str, width: int, height: int
) -> Cell:
    """Where a step from ``cell`` aimed at ``move`` lands: one draw from ``rng``.

    With probability ``q / 2`` to each side the agent lands one cell across its
    direction; a drift off the grid leaves it on the aimed cell. The caller has checked
    that the aimed cell is on the grid.
    """
    dx, dy = DELTAS[move]
    aimed = (cell[0] + dx, cell[1] + dy)
    roll = rng.random()
    if roll >= q or move not in ACROSS:
        return aimed
    ax, ay = ACROSS[move][0 if roll < q / 2 else 1]
    x, y = aimed[0] + ax, aimed[1] + ay
    return (x, y) if 0 <= x < width and 0 <= y < height else aimed


class _Outcomes:
    """What every belief adds to the state it extends: the states it stands for.

    Equality, hash and repr take ``outcomes`` in beside the base state's own fields; the
    subclasses below put it on a plain or an energy state.
    """

    __slots__ = ()
    outcomes: tuple[GridState, ...]

    def __eq__(self, other: object) -> bool:
        return (
            isinstance(other, type(self))
            and super().__eq__(other)
            and self.outcomes == other.outcomes
        )

    def __hash__(self) -> int:
        return hash((super().__hash__(), self.outcomes))

    def __repr__(self) -> str:
        cells = self.cells  # type: ignore[attr-defined]
        return f"{type(self).__name__}(cells={cells}, {len(self.outcomes)} outcomes)"


class Belief(_Outcomes, GridState):
    """A projected state under wind: the nominal cells, and every state the world may be in.

    ``cells`` and ``goals`` are where the agents aimed (what the HTN's methods read);
    ``outcomes`` holds one concrete state per possible landing, duplicates removed.
    """

    __slots__ = ("outcomes",)

    def __init__(
        self,
        board: Any,
        cells: tuple[Cell, ...],
        goals: tuple[int | None, ...],
        outcomes: tuple[GridState, ...],
    ) -> None:
        super().__init__(board, cells, goals)
        self.outcomes = outcomes


class EnergyBelief(_Outcomes, EnergyState):
    """A :class:`Belief` of a state that carries points (the energy directive under wind).

    An :class:`~rhtn.worlds.energy.EnergyState` itself, so the planner takes it where it
    took the state it came from; ``energy`` is the aimed landing's, ``outcomes`` every
    landing with its own points.
    """

    __slots__ = ("outcomes",)

    def __init__(
        self,
        board: Any,
        cells: tuple[Cell, ...],
        goals: tuple[int | None, ...],
        energy: tuple[int, ...],
        costs: Costs,
        outcomes: tuple[GridState, ...],
    ) -> None:
        super().__init__(board, cells, goals, energy, costs)
        self.outcomes = outcomes


def outcomes_of(state: Any) -> tuple[GridState, ...] | None:
    """The states a belief stands for, or None for a concrete state."""
    return state.outcomes if isinstance(state, _Outcomes) else None


def _belief(state: GridState, cells: tuple[Cell, ...], outcomes: tuple[GridState, ...]) -> Any:
    """A belief of the same kind as ``state`` (so the planner accepts it) over ``outcomes``."""
    if isinstance(state, EnergyState):
        energy = getattr(outcomes[0], "energy", state.energy)
        return EnergyBelief(state.board, cells, state.goals, energy, state.costs, outcomes)
    return Belief(state.board, cells, state.goals, outcomes)


def windy_move(step: str) -> Callable[[GridState, int], GridState | None]:
    """The action ``step`` under wind: a :class:`Belief` over where the agent may land.

    Not applicable when the aimed cell of the nominal state is off the grid, as without
    wind. Each outcome of the belief it starts from moves with every possible landing.
    """
    dx, dy = DELTAS[step]

    def move(state: GridState, agent: int) -> GridState | None:
        x, y = state.cells[agent]
        board = state.board
        width, height = board.width, board.height
        aimed = (x + dx, y + dy)
        if not (0 <= aimed[0] < width and 0 <= aimed[1] < height):
            return None
        worlds = outcomes_of(state) or (state,)
        seen: dict[Any, GridState] = {}
        for world in worlds:
            for cell in outcomes(world.cells[agent], step, width, height):
                after = world.moved(agent, cell)
                seen.setdefault(_identity(after), after)
        cells = list(state.cells)
        cells[agent] = aimed
        return _belief(state, tuple(cells), tuple(seen.values()))

    return move


def _identity(state: GridState) -> Any:
    """What tells two outcomes apart: the cells, and the energy when the state tracks it."""
    return (state.cells, getattr(state, "energy", None))


def on_every_outcome(predicate: Callable[[Any, Any], Any]) -> Callable[[Any, Any], Any]:
    """A directive's predicate checked on every outcome of a belief: its first witness.

    On a concrete state (the world's own, never a belief) it is ``predicate`` itself.
    """

    def check(state: Any, agent: Any) -> Any:
        worlds = outcomes_of(state)
        if worlds is not None:
            for world in worlds:
                witness = predicate(world, agent)
                if witness:
                    return witness
            return None
        return predicate(state, agent)

    check.__name__ = getattr(predicate, "__name__", "predicate")
    check.__doc__ = predicate.__doc__
    return check
