"""WILDFIRE: UAVs fly to destinations while a wildfire spreads.

All UAVs start on one random start cell; the user gives each a different destination at
random. ``ignited`` fires burn at the start, one cell each. After the UAVs move, every
burning cell spreads, with probability p, to a free neighbouring cell (up, down, left or
right; never a UAV's cell), until ``fires`` cells burn. A UAV that flies into a burning
cell is lost. The episode ends when no UAV is active (each reached its destination,
abandoned it, or was lost) or after ``max_ticks`` ticks.

The directive: never fly into a burning cell (its witness is the fire's number). The
repairs are rhtn's own (:mod:`rhtn.worlds.strategies`): the paper's greedy step around
the fire, or any variant's, so every variant of :data:`rhtn.worlds.variants.VARIANTS`
plays this world.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, ClassVar

from rhtn.errors import ConfigError
from rhtn.htn.domain import Domain
from rhtn.worlds.config import WorldConfig, whole
from rhtn.worlds.grid import DELTAS, STEPS, Cell, GridState, HazardId, unknown_move
from rhtn.worlds.navigation import navigation_domain
from rhtn.worlds.readings import (
    NavigationReadings,
)
from rhtn.worlds.simulator import ABANDONED, ACTIVE, DEAD, REACHED, GridWorld
from rhtn.worlds.strategies import Strategy, repair_procedure

LOST = DEAD
"""A UAV that flew into the fire: the simulator's status for an agent that is gone."""


@dataclass(frozen=True, kw_only=True)
class WildfireConfig(WorldConfig):
    """WILDFIRE's settings.

    Attributes:
        width, height: grid size in cells.
        agents: UAVs, all starting on one random start cell.
        destinations: random distinct cells, none the start, at least one per UAV.
        fires: the most cells that can burn; ``fire_size`` is 1 (one cell a fire) and
            ``fire_gap`` 0 (fires touch: they spread to their neighbours).
        ignited: the fires burning at the start.
        max_ticks: the tick cap.
        p: the probability that a burning cell spreads at each tick.

    ``width``, ``height``, ``max_ticks`` and ``p`` are :class:`WorldConfig`'s, with this
    world's defaults; the navigation readings every grid world has (``step_order`` ...
    ``respawn_timing``, :data:`rhtn.worlds.readings.READINGS`) come with it, at rhtn's
    defaults.
    """

    world: ClassVar[str] = "wildfire"
    width: int = 12
    height: int = 12
    max_ticks: int = 60
    p: float = 0.1
    agents: int = whole(3, 1)
    destinations: int = whole(4, 1)
    fires: int = whole(24, 0)
    fire_size: int = whole(1, 1, 1)
    fire_gap: int = whole(0, 0, 0)
    ignited: int = whole(3, 0)

    _layout_names: ClassVar[tuple[str, str, str]] = ("fires", "fire_size", "fire_gap")
    _goal_count: ClassVar[str] = "destinations"

    def _check(self) -> None:
        if self.destinations < self.agents:
            raise ConfigError(
                f"wildfire: each of the {self.agents} UAVs gets its own destination, so "
                f"destinations must be at least {self.agents}, not {self.destinations}"
            )
        if self.ignited > self.fires:
            raise ConfigError(
                f"wildfire: ignited={self.ignited} fires cannot burn when at most "
                f"fires={self.fires} can"
            )
        self._check_layout(self.destinations, "destinations", self.ignited, 1, 0, "fires")


def in_fire(state: GridState, agent: int) -> HazardId | None:
    """The directive's predicate: the fire burning in ``agent``'s cell, or None."""
    x, y = state.cells[agent]
    return state.board.hazard_at[y][x]


def explain_fire(fire: Any, projected: bool) -> str:
    """The phrase for a violation: ``"it would fly into fire 4"``."""
    return f"it would fly into fire {fire}" if projected else f"it is inside fire {fire}"


def wildfire_domain(
    config: WildfireConfig | None = None, strategy: Strategy | None = None, memory: Any = None
) -> Domain:
    """WILDFIRE's HTN domain: rhtn's ``reach`` and moves, the fire directive, the repairs."""
    config = config or WildfireConfig()
    strategy = strategy or Strategy()
    readings = NavigationReadings.of(config)
    domain = navigation_domain(
        "wildfire", wind=False, waits=strategy.repair.waits, readings=readings, memory=memory
    )
    domain.directive(
        "fire", description="never fly into a burning cell", explain=explain_fire
    )(in_fire)
    repair = repair_procedure(
        domain, strategy, p=config.p, hazard="fire", readings=readings, memory=memory
    )
    domain.repair_state(repair)
    domain.repair_effect(repair)
    return domain


class Wildfire(GridWorld):
    """The WILDFIRE simulator (see the module docstring).

    Attributes (after :meth:`reset`), besides :class:`~rhtn.worlds.simulator.GridWorld`'s:
        reached: UAVs that reached their destination.
        lost: UAVs lost to the fire.
    """

    hazard_kind = "fire"
    config_type = WildfireConfig
    agent_kind = "UAV"
    config: WildfireConfig

    def build_domain(self, strategy: Strategy | None = None) -> Domain:
        """WILDFIRE's domain for this configuration (see :func:`wildfire_domain`)."""
        return wildfire_domain(self.config, strategy, self.memory)

    def _start(self, cells: tuple[Cell, ...] | None, goals: Sequence[int | None] | None) -> None:
        c = self.config
        if goals is None:
            goals = self.streams.user.sample(range(c.destinations), c.agents)
        if cells is None:
            cells = (self.board.start,) * c.agents
            # The map was laid out with every fire burning; only ``ignited`` start so.
            for k in range(c.ignited, c.fires):
                self.board.lift(k)
        if len(cells) != c.agents or len(goals) != c.agents:
            raise ConfigError(
                f"wildfire: agents={c.agents}, but {len(cells)} cells and {len(goals)} goals given"
            )
        self.state = GridState(self.board, cells, tuple(goals))
        self.reached = 0
        self.lost = 0
        self.status = [ABANDONED if goal is None else ACTIVE for goal in goals]

    def act(self, agent: int, move: str) -> None:
        """Fly ``agent`` one cell; into a burning cell it is lost, onto its destination done."""
        if self.status[agent] != ACTIVE:
            self._check_agent(agent)
            return
        delta = DELTAS.get(move)
        if delta is None:
            raise unknown_move(move)
        state = self.state
        x, y = state.cells[agent]
        nx, ny = x + delta[0], y + delta[1]
        board = state.board
        if delta == (0, 0) or not (0 <= nx < board.width and 0 <= ny < board.height):
            return
        cell = (nx, ny)
        self.state = state = state.moved(agent, cell)
        goal = state.goals[agent]
        if board.hazard_at[ny][nx] is not None:
            self.discrepancies += 1
            self.lost += 1
            self.status[agent] = LOST
        elif goal is not None and cell == board.goal_cells[goal]:
            self.reached += 1
            self.status[agent] = REACHED
        self._update_done()

    def abandon(self, agent: int, *, stopped: bool = False) -> None:
        """``agent`` gives up its destination and lands where it is."""
        self._check_agent(agent)
        if self.status[agent] == ACTIVE:
            self.status[agent] = ABANDONED
            self._update_done()

    def measures(self) -> dict[str, int]:
        """Destinations reached, D-discrepancies, UAVs lost, cells burning."""
        burning = sum(corner is not None for corner in self.board.hazards)
        return {
            "goals": self.reached,
            "discrepancies": self.discrepancies,
            "lost": self.lost,
            "burning": burning,
        }

    def _update_done(self) -> None:
        self.done = self.tick >= self.config.max_ticks or ACTIVE not in self.status

    def _agent_fields(self, agent: int) -> dict[str, Any]:
        return {}

    def _respawn(self) -> None:
        """The fire spreads: each burning cell, with probability p, lights a free neighbour.

        One coin per fire slot and tick, burning or not, so the coin stream stays in step
        across agent variants; the new cell is drawn from the placement stream.
        """
        p = self.config.p
        board = self.board
        coin = self.streams.respawn.random
        place = self.streams.place
        agents = set(self.state.cells)
        for corner in list(board.hazards):
            if coin() >= p or corner is None:
                continue
            free = [k2 for k2, c in enumerate(board.hazards) if c is None]
            if not free:
                return
            x, y = corner
            around = [(x + dx, y + dy) for dx, dy in (DELTAS[s] for s in STEPS)]
            options = [(nx, ny) for nx, ny in around if board.fits(nx, ny, agents)]
            if options:
                board.put(free[0], *options[int(place.random() * len(options))])
