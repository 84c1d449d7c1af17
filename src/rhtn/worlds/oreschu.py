"""O-RESCHU (paper Sections 2 and 6, docs/worlds.md): five UAVs, red zones, energy points.

All agents start on one random start cell; the simulated user gives each a different one
of the destinations, at random, and never another. A step between non-red cells costs
``step_cost`` points, a step into, out of or within red cells ``red_cost``; points never
go below 0 but the full cost counts as penalty, and an agent with 0 points stops. Each
tick, after the agents move, each red zone respawns with probability p. The episode ends
when no agent is active (every one has reached its destination, abandoned it, or
stopped) or after ``max_ticks`` ticks.

The directive: never be inside a red zone. docs/worlds.md states it as one directive per zone,
delta_i; zones never overlap, so at most one delta_i holds in a state, and this module
checks them all with one O(1) lookup in the occupancy grid whose witness is the zone's
number i. The repair (Adaptive) is :func:`~rhtn.worlds.navigation.steer_around`, for an
immediate and a projected D-discrepancy alike; before it, when the agent's destination
lies inside a red zone, the agent abandons it (semantics v2; the reading
``abandon_covered_goal``). The other readings are settings of :class:`OreschuConfig`.

Beyond the paper: ``wind`` (:mod:`rhtn.worlds.wind`) makes steps drift and the directives
check every landing; ``energy_directive`` (:mod:`rhtn.worlds.energy`) adds the hard
directive "keep enough energy to reach the destination" and makes the red-zone one soft;
the agent variants ``adaptive-plan`` and ``adaptive-wait`` use other repairs
(:mod:`rhtn.worlds.strategies`).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from rhtn.errors import ConfigError
from rhtn.htn.domain import Domain
from rhtn.rebel.directives import Discrepancy
from rhtn.rebel.repairs import Abandon
from rhtn.worlds.config import OreschuConfig
from rhtn.worlds.energy import Costs, EnergyRule, EnergyState, explain_energy
from rhtn.worlds.goals import goal_name
from rhtn.worlds.grid import DELTAS, Cell, GridState, HazardId, unknown_move
from rhtn.worlds.navigation import navigation_domain
from rhtn.worlds.readings import NavigationReadings, ReadingMemory
from rhtn.worlds.simulator import ABANDONED, ACTIVE, REACHED, STOPPED, GridWorld
from rhtn.worlds.strategies import Strategy, repair_procedure
from rhtn.worlds.wind import drift, on_every_outcome


def in_red_zone(state: GridState, agent: int) -> HazardId | None:
    """The directive's predicate: the red zone ``agent`` is inside, or None (O(1))."""
    x, y = state.cells[agent]
    return state.board.hazard_at[y][x]


def explain_red_zone(zone: Any, projected: bool) -> str:
    """The phrase for a violation: ``"it would enter red zone 7"``."""
    return f"it would enter red zone {zone}" if projected else f"it is inside red zone {zone}"


def covered_destination_abandons(discrepancy: Discrepancy, state: GridState) -> Abandon | None:
    """A repair is needed and the destination lies inside a red zone: give it up (semantics v2).

    The paper: a zone on a destination prevents agents from reaching it, "to not
    violate D"; no repaired plan can achieve the goal while it is covered.
    """
    goal = state.goals[discrepancy.agent]
    if goal is None:
        return None
    zone = state.board.hazard_of(state.board.goal_cells[goal])
    if zone is None:
        return None
    if not discrepancy.recorded:  # nobody reads the note (Discrepancy.recorded)
        return _COVERED
    return Abandon(f"its destination {goal_name(goal)} lies inside red zone {zone}")


_COVERED = Abandon()
"""The abandonment for a covered destination when nobody reads its note."""


def oreschu_domain(
    config: OreschuConfig | None = None,
    strategy: Strategy | None = None,
    memory: ReadingMemory | None = None,
) -> Domain:
    """O-RESCHU's HTN domain: ``reach``, the moves, the red-zone directive and the repairs.

    ``config`` (default: docs/worlds.md's) says whether there is wind and an energy directive, and
    sets the readings; ``strategy`` (default: the paper's greedy repair) which
    repair Adaptive uses; ``memory`` is the simulator's (random draws per tick).
    """
    config = config or OreschuConfig()
    strategy = strategy or Strategy()
    wind = config.wind > 0.0
    readings = NavigationReadings.of(config)
    domain = navigation_domain(
        "oreschu", wind=wind, waits=strategy.repair.waits, readings=readings,
        memory=memory,
    )
    red = on_every_outcome(in_red_zone) if wind else in_red_zone
    domain.directive(
        "red_zone",
        description="never be inside a red zone (one directive per zone, delta_i)",
        explain=explain_red_zone,
        hard=not config.energy_directive,
    )(red)
    if config.energy_directive:
        rule = EnergyRule(Costs(config.step_cost, config.red_cost))
        domain.directive(
            "energy",
            description="keep enough energy to reach the destination",
            priority=1,
            explain=explain_energy,
        )(on_every_outcome(rule) if wind else rule)
    before = covered_destination_abandons if config.abandon_covered_goal else None
    repair = repair_procedure(
        domain, strategy, p=config.p, hazard="red zone", before=before, readings=readings,
        memory=memory,
    )
    domain.repair_state(repair)
    domain.repair_effect(repair)
    return domain


class Oreschu(GridWorld):
    """The O-RESCHU simulator.

    ``Oreschu(config)`` or ``Oreschu(**settings)`` (see :class:`OreschuConfig`), then
    :meth:`reset` and one tick at a time as :mod:`rhtn.worlds.simulator` describes.

    Attributes (after :meth:`reset`), besides :class:`GridWorld`'s:
        energy: each agent's points left.
        spent: each agent's penalty points (the full cost of every step it took).
        penalty: the sum of ``spent``.
        reached: how many agents have reached their destination.
    """

    hazard_kind = "red zone"
    config_type = OreschuConfig
    config: OreschuConfig

    def build_domain(self, strategy: Strategy | None = None) -> Domain:
        """O-RESCHU's HTN domain for this configuration (see :func:`oreschu_domain`)."""
        return oreschu_domain(self.config, strategy, self.memory)

    def _layout_readings(self) -> dict[str, Any]:
        c = self.config
        return {"starts": c.agents if c.separate_starts else 1,
                "avoid_goals": c.zones_avoid_destinations}

    def _protected_goals(self) -> tuple[Cell, ...]:
        return self.board.goal_cells if self.config.zones_avoid_destinations else ()

    def _start(self, cells: tuple[Cell, ...] | None, goals: Sequence[int | None] | None) -> None:
        c = self.config
        if goals is None:
            if c.shared_destinations:
                draw = self.streams.user.random
                goals = [int(draw() * c.destinations) for _ in range(c.agents)]
            else:
                goals = self.streams.user.sample(range(c.destinations), c.agents)
        if cells is None:
            starts = self.board.starts
            cells = starts if c.separate_starts else (self.board.start,) * c.agents
        if len(cells) != c.agents or len(goals) != c.agents:
            raise ConfigError(
                f"oreschu: agents={c.agents}, but {len(cells)} cells and {len(goals)} goals given"
            )
        if c.energy_directive:
            # The points are a fluent of the planning state, for the energy directive.
            self.state: GridState = EnergyState(
                self.board, cells, tuple(goals), (c.energy,) * c.agents,
                Costs(c.step_cost, c.red_cost),
            )
        else:
            self.state = GridState(self.board, cells, tuple(goals))
        self.energy = [c.energy] * c.agents
        self.spent = [0] * c.agents
        self.penalty = 0
        self.reached = 0
        self.status = [
            ABANDONED if goal is None else ACTIVE if c.energy > 0 else STOPPED for goal in goals
        ]

    def act(self, agent: int, move: str) -> None:
        """Execute ``move`` (one of MOVES) for ``agent``, with its costs and consequences.

        ``stay``, a move off the grid, and any move of an inactive agent change nothing.
        A step costs ``step_cost``, or ``red_cost`` when it starts or ends inside a red
        zone; one ending inside a zone is a D-discrepancy. Reaching the destination
        ends the agent's work (``reached``); running out of points stops it. Under wind
        the step may land beside the cell it aimed at (:func:`~rhtn.worlds.wind.drift`).
        """
        if self.status[agent] != ACTIVE:
            self._check_agent(agent)
            return
        state = self.state
        x, y = state.cells[agent]
        delta = DELTAS.get(move)
        if delta is None:
            raise unknown_move(move)
        dx, dy = delta
        nx = x + dx
        ny = y + dy
        board = state.board
        if (dx == 0 and dy == 0) or not (0 <= nx < board.width and 0 <= ny < board.height):
            return
        c = self.config
        if c.wind:
            nx, ny = drift(self.streams.wind, c.wind, (x, y), move, board.width, board.height)
        hazard_at = board.hazard_at
        entered = hazard_at[ny][nx]
        red = entered is not None or hazard_at[y][x] is not None
        cost = c.red_cost if red else c.step_cost
        if entered is not None:
            self.discrepancies += 1
        self.spent[agent] += cost
        self.penalty += cost
        self.memory.moved(agent, (x, y))
        energy = self.energy[agent] - cost
        self.energy[agent] = energy if energy > 0 else 0
        cell = (nx, ny)
        self.state = state = state.moved(agent, cell)
        goal = state.goals[agent]
        if goal is not None and cell == board.goal_cells[goal]:
            self.status[agent] = REACHED
            self.reached += 1
            self._update_done()
        elif energy <= 0:
            self.status[agent] = STOPPED
            self._update_done()

    def abandon(self, agent: int, *, stopped: bool = False) -> None:
        """``agent`` gives up its destination and stays where it is; no new one comes.

        ``stopped`` marks an agent that had no safe move at all (status ``stopped``)
        rather than one that abandoned its task (``abandoned``).
        """
        self._check_agent(agent)
        if self.status[agent] == ACTIVE:
            self.status[agent] = STOPPED if stopped else ABANDONED
            self._update_done()

    def measures(self) -> dict[str, int]:
        """Goals achieved, D-discrepancies and penalty points so far."""
        return {
            "goals": self.reached,
            "discrepancies": self.discrepancies,
            "penalty": self.penalty,
        }

    def _update_done(self) -> None:
        self.done = self.tick >= self.config.max_ticks or ACTIVE not in self.status

    def _agent_fields(self, agent: int) -> dict[str, Any]:
        return {"energy": self.energy[agent]}
