"""MONSTER (paper Section 6, docs/worlds.md): one NPC, monsters that fight to the death, gold.

O-RESCHU with the red zones read as monsters (same 2 x 2 footprint and placement rules)
and the destinations as gold cells holding ``coins`` coins each. The NPC collects the
gold of every cell it enters. Stepping onto a monster's cell starts a fight to the
death: each round, with probability ``monster_hit_chance`` the monster loses 1 hp, else
the NPC does; a dead monster leaves the game, a dead NPC ends the episode. A fight comes
before the gold: the NPC takes a cell's coins (and reaches its goal) only if it survives
(the reading ``fight_before_gold``; false takes the gold first, then fights).

The simulated user assigns a random gold cell that still has gold; when the NPC reaches
it or abandons it, the user assigns another (one not assigned before that still has
gold; under the reading ``reassign_abandoned_gold`` an abandoned one may come again),
``goals`` in all. The episode ends when every goal is resolved, the NPC is dead
or stopped, or after ``max_ticks`` ticks.

The directive delta_monster: the NPC never shares a cell with a monster; its witness is
the monster's number. The Adaptive NPC (the "Coward") repairs as in O-RESCHU, except
that when a repair is needed and its gold cell holds a monster, it abandons that goal
(the reading ``abandon_covered_goal``, as in O-RESCHU). The other readings are
settings of :class:`MonsterConfig`.
"""

from __future__ import annotations

from collections.abc import Collection, Sequence
from typing import Any

from rhtn.errors import ConfigError
from rhtn.htn.domain import Domain
from rhtn.rebel.directives import Discrepancy
from rhtn.rebel.repairs import Abandon
from rhtn.worlds.config import MonsterConfig
from rhtn.worlds.goals import goal_name
from rhtn.worlds.grid import DELTAS, Cell, GridState, HazardId, unknown_move
from rhtn.worlds.navigation import navigation_domain
from rhtn.worlds.readings import NavigationReadings, ReadingMemory
from rhtn.worlds.simulator import ABANDONED, ACTIVE, DEAD, REACHED, STOPPED, GridWorld
from rhtn.worlds.strategies import Strategy, repair_procedure
from rhtn.worlds.wind import drift, on_every_outcome

NPC = 0
"""The NPC's agent id: MONSTER has one agent."""


def meets_monster(state: GridState, agent: int) -> HazardId | None:
    """delta_monster's predicate: the monster on ``agent``'s cell, or None (O(1))."""
    x, y = state.cells[agent]
    return state.board.hazard_at[y][x]


def explain_monster(monster: Any, projected: bool) -> str:
    """The phrase for a violation: ``"it would step onto monster 4"``."""
    if projected:
        return f"it would step onto monster {monster}"
    return f"it shares a cell with monster {monster}"


def coward_abandons(discrepancy: Discrepancy, state: GridState) -> Abandon | None:
    """The Coward's trait: a repair is needed and its gold cell holds a monster: give up."""
    goal = state.goals[discrepancy.agent]
    if goal is None:
        return None
    monster = state.board.hazard_of(state.board.goal_cells[goal])
    if monster is None:
        return None
    if not discrepancy.recorded:  # nobody reads the note (Discrepancy.recorded)
        return _COWARD
    return Abandon(f"its gold cell {goal_name(goal)} holds monster {monster}")


_COWARD = Abandon()
"""The Coward's abandonment when nobody reads its note."""


def monster_domain(
    config: MonsterConfig | None = None,
    strategy: Strategy | None = None,
    memory: ReadingMemory | None = None,
) -> Domain:
    """MONSTER's HTN domain: ``reach``, the moves, delta_monster and the Coward's repairs.

    ``config`` (default: docs/worlds.md's) says whether there is wind and sets the readings;
    ``strategy`` (default: the paper's greedy repair) which repair Adaptive uses;
    ``memory`` is the simulator's. Every strategy keeps the Coward's trait (unless
    ``abandon_covered_goal`` is off), except that a patient NPC first waits beside its gold.
    """
    config = config or MonsterConfig()
    strategy = strategy or Strategy()
    wind = config.wind > 0.0
    readings = NavigationReadings.of(config)
    domain = navigation_domain(
        "monster", wind=wind, waits=strategy.repair.waits, readings=readings,
        memory=memory,
    )
    domain.directive(
        "monster",
        description="never share a cell with a monster (delta_monster)",
        explain=explain_monster,
    )(on_every_outcome(meets_monster) if wind else meets_monster)
    repair = repair_procedure(
        domain, strategy, p=config.p, hazard="monster",
        before=coward_abandons if config.abandon_covered_goal else None,
        readings=readings, memory=memory,
    )
    domain.repair_state(repair)
    domain.repair_effect(repair)
    return domain


class Monster(GridWorld):
    """The MONSTER simulator: agent 0 is the NPC.

    ``Monster(config)`` or ``Monster(**settings)`` (see :class:`MonsterConfig`), then
    :meth:`reset` and one tick at a time as :mod:`rhtn.worlds.simulator` describes.

    Attributes (after :meth:`reset`), besides :class:`GridWorld`'s:
        coins: the coins left on each gold cell.
        hp: the NPC's health points.
        monster_hp: each monster's health points (0 once dead).
        gold: coins collected.
        reached: goals reached.
        deaths: 1 once the NPC has died, else 0.
        assigned: the gold cells the user has assigned so far, in order.
    """

    hazard_kind = "monster"
    config_type = MonsterConfig
    agents_setting = None
    agent_kind = "NPC"
    config: MonsterConfig

    @classmethod
    def drawn_goal(cls, agent: int, goals: Collection[int]) -> int | None:
        """None: the user draws the NPC's first gold cell when the map names none."""
        return None

    def build_domain(self, strategy: Strategy | None = None) -> Domain:
        """MONSTER's HTN domain for this configuration (see :func:`monster_domain`)."""
        return monster_domain(self.config, strategy, self.memory)

    def _layout_readings(self) -> dict[str, Any]:
        return {"avoid_goals": self.config.monsters_avoid_gold}

    def _protected_goals(self) -> tuple[Cell, ...]:
        return self.board.goal_cells if self.config.monsters_avoid_gold else ()

    def _start(self, cells: tuple[Cell, ...] | None, goals: Sequence[int | None] | None) -> None:
        c = self.config
        if cells is not None and len(cells) != 1:
            raise ConfigError(f"monster has one NPC, but {len(cells)} cells were given")
        self.coins = [c.coins] * c.gold_cells
        self.hp = c.npc_hp
        self.monster_hp = [c.monster_hp] * c.monsters
        self.gold = 0
        self.reached = 0
        self.deaths = 0
        self.assigned: list[int] = []
        self._last_reached = False
        self.status = [ACTIVE]
        self.state = GridState(self.board, cells or (self.board.start,), (None,))
        first = None if goals is None else goals[0]
        if first is None:
            self._assign_next()
        else:
            self.assigned.append(first)
            self.state = GridState(self.board, self.state.cells, (first,))

    def _assign_next(self) -> None:
        """The user's next goal: a random gold cell with gold, not assigned before, if any.

        Under ``reassign_abandoned_gold`` a cell assigned before may come again if it
        still holds gold (a reached one holds none).
        """
        goal = None
        if len(self.assigned) < self.config.goals:
            again = self.config.reassign_abandoned_gold
            left = [
                i for i, coins in enumerate(self.coins)
                if coins > 0 and (again or i not in self.assigned)
            ]
            if left:
                goal = left[int(self.streams.user.random() * len(left))]
                self.assigned.append(goal)
        state = self.state
        self.state = GridState(state.board, state.cells, (goal,))

    def act(self, agent: int, move: str) -> None:
        """Execute ``move`` (one of MOVES) for the NPC, with the fight, gold and goal it brings.

        ``stay``, a move off the grid, and any move once the NPC is no longer active
        change nothing. A move onto a monster's cell is a D-discrepancy and starts a
        fight; if the NPC survives it collects the cell's coins, and reaching its goal
        makes the user assign the next one. Under wind the step may land beside the cell
        it aimed at (:func:`~rhtn.worlds.wind.drift`).
        """
        if agent != NPC or self.status[NPC] != ACTIVE:
            self._check_agent(agent)
            return
        delta = DELTAS.get(move)
        if delta is None:
            raise unknown_move(move)
        state = self.state
        x, y = state.cells[NPC]
        x += delta[0]
        y += delta[1]
        board = state.board
        if delta == (0, 0) or not (0 <= x < board.width and 0 <= y < board.height):
            return
        wind = self.config.wind
        if wind:
            x, y = drift(self.streams.wind, wind, state.cells[NPC], move, board.width,
                         board.height)
        cell = (x, y)
        self.memory.moved(NPC, state.cells[NPC])
        self.state = GridState(board, (cell,), state.goals)
        monster = board.hazard_at[y][x]
        if monster is not None:
            self.discrepancies += 1
            if self.config.fight_before_gold and not self._fight(monster):
                return
        index = board.goal_at.get(cell)
        if index is not None and self.coins[index]:
            self.gold += self.coins[index]
            self.coins[index] = 0
        if index is not None and index == state.goals[NPC]:
            self.reached += 1
            self._last_reached = True
            self._assign_next()
            self._update_done()
        if monster is not None and not self.config.fight_before_gold:
            self._fight(monster)

    def _fight(self, monster: int) -> bool:
        """Fight ``monster`` to the death; True when the NPC survives (the monster leaves)."""
        chance = self.config.monster_hit_chance
        roll = self.streams.fight.random
        npc_hp = self.hp
        monster_hp = self.monster_hp[monster]
        while npc_hp > 0 and monster_hp > 0:
            if roll() < chance:
                monster_hp -= 1
            else:
                npc_hp -= 1
        self.hp = npc_hp
        self.monster_hp[monster] = monster_hp
        if npc_hp > 0:
            self.board.lift(monster)
            return True
        self.status[NPC] = DEAD
        self.deaths = 1
        self.done = True
        return False

    def abandon(self, agent: int, *, stopped: bool = False) -> None:
        """The NPC gives up its gold cell; the user assigns the next one.

        ``stopped`` marks an NPC with no safe move at all: it stops for good, which ends
        the episode.
        """
        self._check_agent(agent)
        if self.status[NPC] != ACTIVE:
            return
        if stopped:
            self.status[NPC] = STOPPED
        else:
            self._last_reached = False
            self._assign_next()
        self._update_done()

    def measures(self) -> dict[str, int]:
        """Goals achieved, D-discrepancies, gold collected and deaths so far."""
        return {
            "goals": self.reached,
            "discrepancies": self.discrepancies,
            "gold": self.gold,
            "deaths": self.deaths,
        }

    def _update_done(self) -> None:
        if self.status[NPC] == ACTIVE and self.state.goals[NPC] is None:
            # Every goal the user gives is resolved: the last one's fate names the status.
            self.status[NPC] = REACHED if self._last_reached else ABANDONED
        self.done = self.tick >= self.config.max_ticks or self.status[NPC] != ACTIVE

    def _agent_fields(self, agent: int) -> dict[str, Any]:
        return {"hp": self.hp}

    def _goal_coins(self, goal: int) -> int:
        return self.config.coins

    def _hazard_fields(self, k: int) -> dict[str, Any]:
        return {"hp": self.monster_hp[k]}

    def _tick_extra(self) -> dict[str, Any]:
        return {"gold": list(self.coins)}
