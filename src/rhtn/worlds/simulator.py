"""What O-RESCHU's and MONSTER's simulators share: the tick protocol, respawn, and records.

A simulator is driven one tick at a time, by a planner or by any other policy::

    world = Oreschu()                      # or Monster(), with settings as keywords
    state = world.reset(seed=7)            # a GridState; world.done is False
    while not world.done:
        for agent in world.active_agents():
            world.act(agent, "down")       # one of MOVES; each sees the moves before it
        world.end_tick()                   # hazards respawn, the tick count advances

:meth:`GridWorld.step` does the inner loop for a list of moves at once. Agents act in id
order and each sees the state the ones before it left (docs/worlds.md); :meth:`GridWorld.abandon`
records that an agent gave up its goal instead of moving. ``world.state`` is always the
current planning state, ``world.measures()`` the measures so far, and
:meth:`GridWorld.episode_record` / :meth:`GridWorld.tick_record` the trace records of
``docs/trace-format.md``.
"""

from __future__ import annotations

from collections.abc import Callable, Collection, Sequence
from typing import Any, ClassVar

from rhtn.errors import ConfigError
from rhtn.htn.domain import Domain
from rhtn.rebel.decision import ABANDONED as _ABANDONED
from rhtn.worlds.config import WorldConfig, check_names
from rhtn.worlds.goals import goal_color, goal_name
from rhtn.worlds.grid import Board, Cell, GridState, lay_out, occupied
from rhtn.worlds.readings import BEFORE, RANDOM, ReadingMemory
from rhtn.worlds.strategies import Strategy
from rhtn.worlds.streams import Streams, check_seed

ACTIVE = "active"
"""The agent is still pursuing its goal."""
REACHED = "reached"
"""The agent reached its (last) goal."""
ABANDONED = _ABANDONED
"""The agent gave up its goal after a D-discrepancy and awaits a new one that never comes
(the word of :data:`rhtn.rebel.decision.ABANDONED`)."""
STOPPED = "stopped"
"""The agent stopped: out of points, or boxed in with no safe move."""
DEAD = "dead"
"""MONSTER: the NPC lost a fight."""


class GridWorld:
    """The shared part of a grid simulator; see the module docstring for the protocol.

    Attributes (valid after :meth:`reset`):
        config: the validated configuration.
        domain: the world's HTN domain, with its directive and repairs.
        board: the map (:class:`~rhtn.worlds.grid.Board`).
        state: the current :class:`~rhtn.worlds.grid.GridState`.
        status: each agent's status (``active``, ``reached``, ``abandoned``, ``stopped``,
            ``dead``).
        tick: ticks completed so far.
        done: True once the episode has ended (docs/worlds.md's episode end).
        discrepancies: moves so far that ended inside a hazard.
        memory: what the readings remember per agent (:class:`~rhtn.worlds.readings.
            ReadingMemory`): this tick's random draws, the cell each agent came from.
    """

    #: The world's name: its configuration class's ``world``, set for each subclass, so
    #: it is written once.
    name: ClassVar[str]
    hazard_kind: ClassVar[str]
    config_type: ClassVar[type[WorldConfig]]
    #: The setting that counts the agents, or None for a world of one agent.
    agents_setting: ClassVar[str | None] = "agents"
    #: What an agent is, for messages (``"NPC"``).
    agent_kind: ClassVar[str] = "agent"
    # Set by each world's _start (through reset or set_up), not by __init__.
    state: GridState
    status: list[str]

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        if "config_type" in cls.__dict__:
            cls.name = cls.config_type.world

    def __init__(self, config: Any = None, **overrides: Any) -> None:
        if config is None:
            check_names(self.name, self.config_type, overrides)
            config = self.config_type(**overrides)
        elif not isinstance(config, self.config_type):
            raise ConfigError(
                f"{self.name} needs a {self.config_type.__name__}, not {type(config).__name__}"
            )
        elif overrides:
            config = config.replace(**overrides)
        self.config = config
        # Before the domains: their repairs read it.
        self.memory = ReadingMemory()
        self.domain: Domain = self.build_domain()
        # One domain per repair strategy, built when an agent first needs it.
        self._domains: dict[Strategy, Domain] = {Strategy(): self.domain}
        self.seed: int | None = None
        self.done = True

    def __repr__(self) -> str:
        where = "not reset" if self.seed is None else f"seed {self.seed}, tick {self.tick}"
        return f"{type(self).__name__}({where})"

    # -- what each world defines --------------------------------------------------------

    def build_domain(self, strategy: Strategy | None = None) -> Domain:
        """The world's HTN domain with its directive and the repairs of ``strategy``."""
        raise NotImplementedError

    def domain_for(self, strategy: Strategy) -> Domain:
        """The domain whose repairs follow ``strategy`` (``world.domain`` for the paper's).

        Built once per world and strategy; it reads the board of the current episode.
        """
        domain = self._domains.get(strategy)
        if domain is None:
            domain = self._domains[strategy] = self.build_domain(strategy)
        return domain

    def _lay_out(self) -> Board:
        """A random map of the configuration's goal cells and hazards (docs/worlds.md's layout)."""
        c = self.config
        goals, hazards, size, gap = c.layout()
        return lay_out(
            self.streams.map, width=c.width, height=c.height, goals=goals, hazards=hazards,
            size=size, gap=gap, what=f"{self.hazard_kind}s", settings=c.layout_settings(),
            **self._layout_readings(),
        )

    def _layout_readings(self) -> dict[str, Any]:
        """The readings of docs/worlds.md that change how the map is laid out (``lay_out``'s
        ``starts``, ``avoid_goals``); none by default."""
        return {}

    def _start(self, cells: tuple[Cell, ...] | None, goals: Sequence[int | None] | None) -> None:
        """Set the world's own fields once the board is there: agents, goals, points, hp.

        ``cells`` and ``goals`` are None for a random episode (every agent on the start
        cell, goals from the user); :meth:`set_up` passes a drawn map's.
        """
        raise NotImplementedError

    @classmethod
    def drawn_goal(cls, agent: int, goals: Collection[int]) -> int | None:
        """The goal of ``agent`` on a drawn map that names none: goal number ``agent`` if
        the map has it (O-RESCHU), else None; a world whose user draws goals says None."""
        return agent if agent in goals else None

    def act(self, agent: int, move: str) -> None:
        """Execute ``move`` for ``agent`` (see the world's own docstring)."""
        raise NotImplementedError

    def abandon(self, agent: int, *, stopped: bool = False) -> None:
        """``agent`` gives up its goal (or, with ``stopped``, stops for good) instead of moving."""
        raise NotImplementedError

    def measures(self) -> dict[str, int]:
        """The episode's measures so far, keyed as in ``rhtn run --json``."""
        raise NotImplementedError

    def _update_done(self) -> None:
        raise NotImplementedError

    def _agent_fields(self, agent: int) -> dict[str, Any]:
        raise NotImplementedError

    def _goal_coins(self, goal: int) -> int:
        return 0

    def _hazard_fields(self, k: int) -> dict[str, Any]:
        return {}

    def _tick_extra(self) -> dict[str, Any]:
        return {}

    # -- the shared protocol ----------------------------------------------------------

    def reset(self, seed: int = 0) -> GridState:
        """Start a new episode from ``seed``: lay out the map, place the agents, assign goals."""
        self.seed = check_seed(seed)
        self.streams = Streams.from_seed(seed)
        self.board = self._lay_out()
        return self._begin(None, None)

    def set_up(
        self,
        board: Board,
        cells: Sequence[Cell],
        goals: Sequence[int | None] | None = None,
        *,
        seed: int = 0,
    ) -> GridState:
        """Start an episode on a given map instead of a random one (a test's, a drawn one).

        ``cells[i]`` is agent ``i``'s cell; ``goals[i]`` its goal index (O-RESCHU: None
        for an agent with nothing to do, which starts ``abandoned``; MONSTER: the NPC's
        first goal, None to let the user draw it). Without ``goals`` the user draws them
        as in :meth:`reset`. ``seed`` seeds the user, respawns and fights.
        """
        config = self.config
        goal_count, hazard_count, _, _ = config.layout()
        drawn = (board.width, board.height, len(board.goal_cells), len(board.hazards))
        wanted = (config.width, config.height, goal_count, hazard_count)
        if drawn != wanted:
            raise ConfigError(
                f"{self.name}: the board (width, height, goals, hazards) is {drawn}, "
                f"but the configuration says {wanted}"
            )
        self.seed = check_seed(seed)
        self.streams = Streams.from_seed(seed)
        self.board = board
        return self._begin(tuple(cells), goals)

    def _begin(self, cells: tuple[Cell, ...] | None, goals: Any) -> GridState:
        self.tick = 0
        self.discrepancies = 0
        self.done = False
        self._start(cells, goals)
        self.memory.start(len(self.state.cells))
        self._update_done()
        if not self.done:
            self._draw_readings()
            if self.config.respawn_timing == BEFORE:
                self._respawn()
        return self.state

    @property
    def agents(self) -> int:
        """How many agents act in this world."""
        return len(self.state.cells)

    def active_agents(self) -> list[int]:
        """The ids of the agents still acting, in the order they decide."""
        return [i for i, s in enumerate(self.status) if s == ACTIVE]

    def play_tick(self, turn: Callable[[int], None]) -> bool:
        """One whole tick: ``turn(agent)`` for each active agent in id order, then :meth:`end_tick`.

        Each turn sees the state the ones before it left, and the tick ends early once
        the episode is over (MONSTER's NPC died). rhtn's one tick loop: :meth:`step`,
        :class:`~rhtn.worlds.episode.Episode` and the environments' driver all play their
        ticks through it. Returns :attr:`done`.
        """
        for agent in range(len(self.status)):
            if self.done:
                break
            if self.status[agent] == ACTIVE:
                turn(agent)
        return self.end_tick()

    def step(self, moves: Sequence[str]) -> bool:
        """One whole tick of moves: ``moves[i]`` is agent ``i``'s (an inactive agent's is
        ignored); see :meth:`play_tick`. Returns :attr:`done`."""
        if len(moves) != len(self.status):
            raise ConfigError(
                f"{self.name}: step needs one move for each of the {len(self.status)} "
                f"agents, got {len(moves)}"
            )
        return self.play_tick(lambda agent: self.act(agent, moves[agent]))

    def end_tick(self) -> bool:
        """Close the tick: hazards respawn (each with probability p), the count advances.

        Under ``respawn_timing=before`` the respawn is the coming tick's, so it comes
        only when the episode goes on (and :meth:`reset` did the first tick's). Returns
        :attr:`done`.
        """
        self.tick += 1
        if self.config.respawn_timing == BEFORE:
            self._update_done()
            if not self.done:
                self._respawn()
        else:
            if not self.done:
                self._respawn()
            self._update_done()
        if not self.done:
            self._draw_readings()
        return self.done

    def _draw_readings(self) -> None:
        """The coming tick's draws of the random readings (docs/worlds.md), each from its stream."""
        c = self.config
        order = self.streams.order if c.step_order == RANDOM else None
        ties = self.streams.ties if c.repair_ties == RANDOM else None
        if order is not None or ties is not None:
            self.memory.new_tick(order, ties)

    def _protected_goals(self) -> tuple[Cell, ...]:
        """The goal cells hazards must keep off (the reading that hazards avoid goals)."""
        return ()

    def _respawn(self) -> None:
        """docs/worlds.md: each hazard, with probability p, moves to a new random valid place.

        One coin is drawn for every hazard at every tick, dead ones included, so the coin
        stream stays in step across agent variants. A hazard that finds no valid place
        (a crowded map) stays where it is.
        """
        p = self.config.p
        if p <= 0.0:
            return
        coin = self.streams.respawn.random
        board = self.board
        protected: frozenset[Cell] | None = None
        for k, corner in enumerate(board.hazards):
            if coin() >= p or corner is None:
                continue
            if protected is None:  # built once a tick, so a placement try is O(1) in agents
                protected = occupied((*self.state.cells, *self._protected_goals()))
            board.respawn(k, self.streams.place, protected)

    def _check_agent(self, agent: int) -> None:
        if type(agent) is not int or not 0 <= agent < len(self.status):
            raise ConfigError(
                f"{self.name}: no agent {agent!r}; agents are 0 to {len(self.status) - 1}"
            )

    # -- trace records (docs/trace-format.md) -------------------------------------------

    def episode_record(self, agent: str) -> dict[str, Any]:
        """The trace's ``episode`` record: the map, the goals, the agents' first goals.

        ``agent`` is the agent variant's name (``"adaptive"``).
        """
        board = self.board
        config = self.config
        return {
            "type": "episode",
            "version": 1,
            "domain": self.name,
            "agent": agent,
            "p": config.p,
            "seed": self.seed,
            "config": config.to_dict(),
            "config_hash": config.config_hash(),
            "width": board.width,
            "height": board.height,
            "start": list(board.start),
            "hazard_kind": self.hazard_kind,
            "goals": [
                {
                    "id": i,
                    "cell": list(cell),
                    "name": goal_name(i),
                    "color": goal_color(i),
                    "coins": self._goal_coins(i),
                }
                for i, cell in enumerate(board.goal_cells)
            ],
            "agents": [
                {"id": i, "name": str(i), "goal": goal}
                for i, goal in enumerate(self.state.goals)
            ],
        }

    def tick_record(self) -> dict[str, Any]:
        """The trace's ``tick`` record of the current state."""
        board = self.board
        state = self.state
        record: dict[str, Any] = {
            "type": "tick",
            "tick": self.tick,
            "hazards": [
                {"id": k, "cell": list(corner), "size": board.size, **self._hazard_fields(k)}
                for k, corner in enumerate(board.hazards)
                if corner is not None
            ],
            "agents": [
                {
                    "id": i,
                    "cell": list(cell),
                    "status": self.status[i],
                    "goal": state.goals[i],
                    **self._agent_fields(i),
                }
                for i, cell in enumerate(state.cells)
            ],
        }
        record.update(self._tick_extra())
        record["measures"] = self.measures()
        return record
