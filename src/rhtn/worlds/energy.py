"""A numeric directive: keep enough energy to reach the destination (paper Section 8).

The paper's future work names directives over numeric fluents ("gasoline consumption")
and a UAV that *must* cross a red zone to avoid a crash. With O-RESCHU's setting
``energy_directive=True``:

- the planning state carries each agent's points (:class:`EnergyState`), and a projected
  step spends them exactly as the simulator does (``step_cost``, or ``red_cost`` for a
  step into, out of or within a red zone);
- a **hard** directive of priority 1, ``energy``: an agent must keep at least as many
  points as the cheapest way from its cell to its destination costs on the current map
  (crossing red zones allowed, at their price). Running dry on the way is the crash;
- the red-zone directive becomes **soft**, priority 0: it may be broken when every
  alternative breaks something, and then it is the one broken.

So when the only way to arrive is through a red zone, the repair (with
:func:`rhtn.rebel.conflicts.least_violating`) crosses it, and the decision says why;
when every move leaves the agent short of points, only hard violations remain, and the
agent stops instead of flying on until it runs dry.

The cheapest cost to the destination comes from one Dijkstra search per map and goal
(hazards move between ticks, never within one), kept in a small per-domain cache.
"""

from __future__ import annotations

import heapq
from dataclasses import dataclass
from typing import Any

from rhtn.worlds.grid import Board, Cell, GridState

#: How many cost maps one domain keeps (a map is 400 numbers; a tick needs one per goal).
CACHE_SIZE = 64


@dataclass(frozen=True, slots=True)
class Costs:
    """What a step costs: ``step`` between plain cells, ``red`` into, out of or within red."""

    step: int
    red: int


class EnergyState(GridState):
    """A planning state that also carries each agent's points: a numeric fluent.

    :meth:`moved` spends the step's cost on the current map, never going below 0, as
    :meth:`rhtn.worlds.Oreschu.act` does, so a projected state holds the points the
    agent would really have left.
    """

    __slots__ = ("costs", "energy")

    def __init__(
        self,
        board: Board,
        cells: tuple[Cell, ...],
        goals: tuple[int | None, ...],
        energy: tuple[int, ...],
        costs: Costs,
    ) -> None:
        super().__init__(board, cells, goals)
        self.energy = energy
        self.costs = costs

    def moved(self, agent: int, cell: Cell) -> EnergyState:
        """This state with ``agent`` on ``cell``, its points reduced by the step's cost."""
        hazard_at = self.board.hazard_at
        x, y = self.cells[agent]
        red = hazard_at[y][x] is not None or hazard_at[cell[1]][cell[0]] is not None
        cost = self.costs.red if red else self.costs.step
        cells = list(self.cells)
        cells[agent] = cell
        energy = list(self.energy)
        energy[agent] = max(0, energy[agent] - cost)
        return EnergyState(self.board, tuple(cells), self.goals, tuple(energy), self.costs)

    def __eq__(self, other: object) -> bool:
        return (
            isinstance(other, EnergyState)
            and super().__eq__(other)
            and self.energy == other.energy
        )

    def __hash__(self) -> int:
        return hash((super().__hash__(), self.energy))

    def __repr__(self) -> str:
        return f"EnergyState(cells={self.cells}, goals={self.goals}, energy={self.energy})"


def cost_map(board: Board, goal: Cell, costs: Costs) -> list[list[int]]:
    """``cost[y][x]``: the fewest points that take an agent from ``(x, y)`` to ``goal``.

    Dijkstra from the goal; a step costs ``costs.red`` when either of its cells is inside
    a hazard, else ``costs.step``, the same both ways, so the search from the goal gives
    the cost to it.
    """
    width, height = board.width, board.height
    hazard_at = board.hazard_at
    unknown = 1 << 60
    cost = [[unknown] * width for _ in range(height)]
    gx, gy = goal
    cost[gy][gx] = 0
    queue = [(0, gx, gy)]
    while queue:
        c, x, y = heapq.heappop(queue)
        if c > cost[y][x]:
            continue
        here_red = hazard_at[y][x] is not None
        for nx, ny in ((x, y - 1), (x, y + 1), (x - 1, y), (x + 1, y)):
            if 0 <= nx < width and 0 <= ny < height:
                red = here_red or hazard_at[ny][nx] is not None
                total = c + (costs.red if red else costs.step)
                if total < cost[ny][nx]:
                    cost[ny][nx] = total
                    heapq.heappush(queue, (total, nx, ny))
    return cost


class EnergyRule:
    """The ``energy`` directive's predicate, with the cost maps it has computed.

    ``rule(state, agent)`` is falsy when ``agent`` has the points to reach its
    destination from where it stands, else the witness ``{"left": points left,
    "needed": points needed}`` (a mapping, so no reader takes it for a cell).
    One rule belongs to one domain; its cache holds at most :data:`CACHE_SIZE` maps.
    """

    def __init__(self, costs: Costs) -> None:
        self.costs = costs
        self._maps: dict[tuple[Any, ...], list[list[int]]] = {}

    def needed(self, board: Board, cell: Cell, goal: Cell) -> int:
        """The fewest points from ``cell`` to ``goal`` on ``board``'s current hazards."""
        key = (board.width, board.height, board.size, tuple(board.hazards), goal)
        cost = self._maps.get(key)
        if cost is None:
            if len(self._maps) >= CACHE_SIZE:
                self._maps.clear()  # maps of earlier ticks: the hazards have moved since
            cost = self._maps[key] = cost_map(board, goal, self.costs)
        return cost[cell[1]][cell[0]]

    def __call__(self, state: Any, agent: int) -> dict[str, int] | None:
        energy = getattr(state, "energy", None)
        if energy is None:
            return None
        goal = state.goal_cell(agent)
        if goal is None:
            return None
        need = self.needed(state.board, state.cells[agent], goal)
        left = energy[agent]
        return {"left": left, "needed": need} if left < need else None


def explain_energy(witness: Any, projected: bool) -> str:
    """The phrase for a violation: ``"it would have 5 points left, short of the 7 ..."``."""
    left, need = witness["left"], witness["needed"]
    verb = "would have" if projected else "has"
    return (
        f"it {verb} {left} point{'' if left == 1 else 's'} left, short of the {need} it "
        f"needs to reach its destination"
    )
