"""One episode of a world, played by R-HTN agents: :class:`Episode`, and its shortcuts.

``run_episode(world, agent, p, seed, ...)`` is ``Episode(world, agent, p, seed, ...).run()``;
``run_episodes(world, agent, p, seeds, ...)`` is the same for each seed, on one world;
``play(world, agent, ...)`` is ``Episode.on(world, agent, ...).run()`` for a world already
reset or set up (a hand-drawn map). One path plays every episode:

- each tick is the simulator's own (:meth:`rhtn.worlds.GridWorld.play_tick`, the loop
  ``GridWorld.step`` and ``rhtn.envs``' driver run too): every active agent takes its
  turn in id order, on the state the agents before it left, then the hazards respawn;
- an agent's turn is one R-HTN decision (:meth:`rhtn.rebel.Agent.decide`), which the
  simulator executes (the chosen move, or the abandonment); whenever the simulated user
  gives the agent a new goal (MONSTER's second gold cell), it is assigned
  ``reach(agent, goal)``;
- what the episode writes goes to one sink, :class:`Outputs`: the JSON Lines trace, the
  records kept for the caller, the decisions kept.

Beyond the paper: the agent variants of :mod:`rhtn.worlds.variants` by name, an agent's
``lookahead`` (how many actions ahead it checks for projected D-discrepancies) and
``patience`` (``adaptive-wait``'s bound), the world-neutral ``gap`` between hazards,
and ``timed=True`` to measure the time the agents spend deciding.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Any

from rhtn.errors import ConfigError
from rhtn.htn.tasks import Task
from rhtn.rebel.agent import Agent
from rhtn.rebel.decision import ABANDONED, ACTED, Decision
from rhtn.rebel.policies import PolicyLike
from rhtn.rebel.trace import TraceWriter
from rhtn.worlds.registry import gap_setting, make_config, world_named
from rhtn.worlds.simulator import ACTIVE, GridWorld
from rhtn.worlds.streams import check_seed
from rhtn.worlds.variants import DEFAULT_VARIANT, Chosen, choose

OnTick = Callable[[GridWorld], None]
"""``on_tick(world)``: called after the start and after every tick (pictures, text)."""


def reach_tasks(agent: int, goal: int | None) -> list[Task]:
    """The task list the user gives ``agent`` for ``goal``: ``[("reach", agent, goal)]``."""
    return [] if goal is None else [("reach", agent, goal)]


def world_settings(world: str, gap: int | None, config: dict[str, Any]) -> dict[str, Any]:
    """``config`` with the world-neutral ``gap`` turned into the world's own gap setting."""
    if gap is None:
        return config
    (name, value), = gap_setting(world, gap).items()
    if name in config:
        raise ConfigError(f"give the gap once: gap={gap} and {name}={config[name]}")
    return {**config, name: value}


def _check_trace(trace: object) -> str | Path | TraceWriter | None:
    if trace is not None and not isinstance(trace, str | Path | TraceWriter):
        raise ConfigError(f"trace must be a path or a TraceWriter, not {trace!r}")
    return trace


class Outputs:
    """The episode's sink: its trace records to a writer and to a list, its decisions kept.

    With neither a writer nor a list no record is built at all, so a sweep's episodes
    pay nothing for traces they do not keep.

    Attributes:
        records: the records kept for the caller, or None.
        decisions: the decisions kept for the caller, or None.
        wanted: True when trace records go anywhere.
        reads_decisions: True when anything reads the decisions (their chains included).
    """

    def __init__(
        self, writer: TraceWriter | None = None, *, record: bool = False, decisions: bool = False
    ) -> None:
        self._writer = writer
        self.records: list[dict[str, Any]] | None = [] if record else None
        self.decisions: list[Decision] | None = [] if decisions else None
        self.wanted = writer is not None or record
        # Nobody reads a decision's chain unless it is written, recorded or kept.
        self.reads_decisions = self.wanted or decisions

    def emit(self, record: dict[str, Any]) -> None:
        """Write one trace record wherever records go."""
        if self._writer is not None:
            self._writer.write_record(record)
        if self.records is not None:
            self.records.append(record)

    def decision(self, decision: Decision, formatter: Callable[[Task], str]) -> None:
        """Keep ``decision`` if asked, and write its record if records go anywhere."""
        if self.decisions is not None:
            self.decisions.append(decision)
        if self.wanted:
            self.emit(decision.to_dict(formatter))


class Episode:
    """One episode: a world, an agent variant, p and a seed; :meth:`run` plays it.

    Args:
        world: a world's name (``"oreschu"``, ``"monster"``, a plugin's: see
            :data:`rhtn.worlds.registry.WORLDS`).
        agent: a variant's name (``"compliant"``, ``"nonadaptive"``, ``"adaptive"``,
            ``"adaptive-plan"``, ``"adaptive-wait"``, a plugin's; see
            :mod:`rhtn.worlds.variants`), a Policy class or a Policy object.
        p: the probability that each hazard respawns at each tick.
        seed: the episode's seed (a non-negative integer); the same world, settings and
            seed give the same map for every agent.
        lookahead: how many actions ahead the agents check for projected
            D-discrepancies (1: the paper's agents).
        patience: ``adaptive-wait``'s bound, the most ticks it waits per goal (default
            :data:`rhtn.worlds.patience.DEFAULT_PATIENCE`).
        gap: the least number of free cells between two hazards, in any world (it sets
            ``zone_gap``, ``monster_gap``, ...; 0 lets hazards touch).
        trace: a path or a :class:`~rhtn.rebel.trace.TraceWriter` to write the JSON Lines
            trace to (``docs/trace-format.md``).
        record: also return the trace records as a list under ``"records"``.
        decisions: also return every :class:`~rhtn.rebel.decision.Decision` under
            ``"decisions"``.
        timed: also return ``"decision_seconds"``, the wall-clock seconds spent in the
            agents' decisions, and ``"decision_count"``, how many there were (not a
            measure: it varies from run to run).
        **config: settings of the world's configuration (``energy=50``, ``zones=5``);
            an unknown one raises :class:`~rhtn.errors.ConfigError` naming the valid ones.

    Everything is checked here, once: the world is built, the configuration validated.
    ``episode.world`` is the simulator, for pictures of the state after every tick.
    """

    def __init__(
        self,
        world: str,
        agent: PolicyLike = DEFAULT_VARIANT,
        p: float = 0.0,
        seed: int = 0,
        *,
        lookahead: int = 1,
        patience: int | None = None,
        gap: int | None = None,
        trace: str | Path | TraceWriter | None = None,
        record: bool = False,
        decisions: bool = False,
        timed: bool = False,
        **config: Any,
    ) -> None:
        info = world_named(world)
        self.agent: Chosen = choose(agent, patience=patience, lookahead=lookahead)
        self.seed: int | None = check_seed(seed)
        settings = world_settings(info.name, gap, config)
        self.world: GridWorld = info.simulator(make_config(info.name, p=p, **settings))
        self.trace = _check_trace(trace)
        self.record = record
        self.keep_decisions = decisions
        self.timed = timed

    @classmethod
    def on(
        cls,
        world: GridWorld,
        agent: PolicyLike = DEFAULT_VARIANT,
        *,
        lookahead: int = 1,
        patience: int | None = None,
        trace: str | Path | TraceWriter | None = None,
        record: bool = False,
        decisions: bool = False,
        timed: bool = False,
    ) -> Episode:
        """The episode of ``world`` as it stands (reset, or set up on a drawn map): :meth:`run`
        plays it from there, without resetting it. Arguments as :class:`Episode`'s."""
        episode = cls.__new__(cls)
        episode.agent = choose(agent, patience=patience, lookahead=lookahead)
        episode.seed = None  # the world is played as it stands
        episode.world = world
        episode.trace = _check_trace(trace)
        episode.record = record
        episode.keep_decisions = decisions
        episode.timed = timed
        return episode

    def run(self, on_tick: OnTick | None = None, *, seed: int | None = None) -> dict[str, Any]:
        """Play the episode (after resetting the world with the seed) and return its measures.

        The result is ``{"domain", "agent", "p", "seed", "ticks", ...}`` with the world's
        measures (:attr:`rhtn.worlds.registry.WorldInfo.measures`): the object
        ``rhtn run --json`` prints and the trace's last line holds. ``on_tick(world)``
        is called after the start and after every tick. ``seed`` plays from that seed
        instead of the episode's own, resetting the world with it: one Episode plays
        many seeds on one world (:func:`run_episodes`).
        """
        seed = self.seed if seed is None else check_seed(seed)
        if seed is not None:
            self.world.reset(seed)
        trace = self.trace
        writer = TraceWriter(trace) if isinstance(trace, str | Path) else trace
        try:
            outputs = Outputs(writer, record=self.record, decisions=self.keep_decisions)
            return _Play(self.world, self.agent, outputs, self.timed).run(on_tick)
        finally:
            if writer is not None and writer is not trace:
                writer.close()


class _Play:
    """An episode in play: the agents, their goals, the decision clock, the sink."""

    def __init__(self, world: GridWorld, chosen: Chosen, outputs: Outputs, timed: bool) -> None:
        self.world = world
        self.chosen = chosen
        self.outputs = outputs
        self.domain = world.domain_for(chosen.strategy)
        lookahead = chosen.strategy.lookahead
        self.assigned = list(world.state.goals)
        self.agents = [
            Agent(self.domain, chosen.policy, name=i, tasks=reach_tasks(i, goal),
                  lookahead=lookahead)
            for i, goal in enumerate(self.assigned)
        ]
        self.timed = timed
        self.deciding = 0.0
        self.decided = 0

    def run(self, on_tick: OnTick | None) -> dict[str, Any]:
        world, outputs = self.world, self.outputs
        if outputs.wanted:
            head = world.episode_record(self.chosen.name)
            options = self.chosen.strategy.agent_options()
            if options:
                head["agent_options"] = options
            outputs.emit(head)
            outputs.emit(world.tick_record())
        if on_tick is not None:
            on_tick(world)
        if not (outputs.reads_decisions or self.timed or on_tick is not None):
            self._play_quickly()
            return self._result()
        turn = (self._turn if outputs.reads_decisions
                else self._timed_quick_turn if self.timed else self._quick_turn)
        while not world.done:
            world.play_tick(turn)
            if outputs.wanted:
                outputs.emit(world.tick_record())
            if on_tick is not None:
                on_tick(world)
        return self._result()

    def _turn(self, i: int) -> None:
        """Agent ``i``'s turn: one decision, recorded where asked, and executed."""
        decision = self._decide(i, self.world.tick + 1)
        self.outputs.decision(decision, self.domain.format_task)
        self._carry_out(i, decision.status, decision.action, _stops(decision))

    def _play_quickly(self) -> None:
        """Play the episode to its end when nothing reads a decision, a record or a tick.

        The sweep's path: :meth:`GridWorld.play_tick <rhtn.worlds.GridWorld.play_tick>`'s
        tick (every active agent in id order, on the state the ones before it left; the
        tick ends early once the episode is over; then ``end_tick``) with
        :meth:`_quick_turn` and :meth:`_carry_out` written out inside it. A sweep of the
        paper's grid takes about 250,000 decisions, and those three calls per decision
        cost about 3% of its CPU. The tests pin this path to the recorded one, episode by
        episode.
        """
        world, agents, assigned = self.world, self.agents, self.assigned
        status = world.status
        while not world.done:
            for i in range(len(status)):
                if world.done:
                    break
                if status[i] != ACTIVE:
                    continue
                agent = agents[i]
                decided, action, stop = agent.decide_action(world.state)
                if decided == ACTED:
                    world.act(i, action[0])  # type: ignore[index]
                elif decided == ABANDONED:
                    world.abandon(i, stopped=stop)
                else:  # idle or failed: nothing left to pursue
                    world.abandon(i)
                goal = world.state.goals[i]
                if goal != assigned[i]:
                    assigned[i] = goal
                    agent.assign(reach_tasks(i, goal))
            world.end_tick()

    def _quick_turn(self, i: int) -> None:
        """Agent ``i``'s turn when nothing reads its decision: no Decision is built."""
        status, action, stop = self.agents[i].decide_action(self.world.state)
        self._carry_out(i, status, action, stop)

    def _timed_quick_turn(self, i: int) -> None:
        """:meth:`_quick_turn`, with the decision's time added to the episode's clock."""
        state = self.world.state
        started = time.perf_counter()
        status, action, stop = self.agents[i].decide_action(state)
        self.deciding += time.perf_counter() - started
        self.decided += 1
        self._carry_out(i, status, action, stop)

    def _carry_out(self, i: int, status: str, action: Task | None, stop: bool) -> None:
        """Execute agent ``i``'s decision (the move, or the abandonment); follow a new goal
        the user gives it."""
        world = self.world
        if status == ACTED:
            world.act(i, action[0])  # type: ignore[index]
        elif status == ABANDONED:
            world.abandon(i, stopped=stop)
        else:  # idle or failed: nothing left to pursue
            world.abandon(i)
        goal = world.state.goals[i]
        if goal != self.assigned[i]:
            self.assigned[i] = goal
            self.agents[i].assign(reach_tasks(i, goal))

    def _decide(self, i: int, tick: int) -> Decision:
        record = self.outputs.reads_decisions
        if not self.timed:
            return self.agents[i].decide(self.world.state, tick, record=record)
        started = time.perf_counter()
        decision = self.agents[i].decide(self.world.state, tick, record=record)
        self.deciding += time.perf_counter() - started
        self.decided += 1
        return decision

    def _result(self) -> dict[str, Any]:
        world, outputs = self.world, self.outputs
        result: dict[str, Any] = {
            "domain": world.name,
            "agent": self.chosen.name,
            "p": world.config.p,
            "seed": world.seed,
            "ticks": world.tick,
            **world.measures(),
        }
        if outputs.wanted:
            outputs.emit({"type": "measures", **result})
        if self.timed:
            result["decision_seconds"] = self.deciding
            result["decision_count"] = self.decided
        if outputs.records is not None:
            result["records"] = outputs.records
        if outputs.decisions is not None:
            result["decisions"] = outputs.decisions
        return result


def _stops(decision: Decision) -> bool:
    """True when the abandonment stops the agent for good (boxed in, only hard breaks left)."""
    return bool(decision.events) and decision.events[-1].stop


def play(world: GridWorld, agent: PolicyLike = DEFAULT_VARIANT, *, on_tick: OnTick | None = None,
         **options: Any) -> dict[str, Any]:
    """Play ``world``, already reset or set up, to the end of its episode with R-HTN agents.

    ``Episode.on(world, agent, **options).run(on_tick)``: ``options`` are
    :class:`Episode`'s ``lookahead``, ``patience``, ``trace``, ``record``, ``decisions``
    and ``timed``, and the result is :meth:`Episode.run`'s.
    """
    return Episode.on(world, agent, **options).run(on_tick)


def run_episode(
    world: str, agent: PolicyLike = DEFAULT_VARIANT, p: float = 0.0, seed: int = 0, **options: Any
) -> dict[str, Any]:
    """Play one episode of ``world`` and return its measures: ``Episode(...).run()``.

    The arguments are :class:`Episode`'s (``lookahead``, ``patience``, ``gap``, ``trace``,
    ``record``, ``decisions``, ``timed`` and the world's settings), the result is
    :meth:`Episode.run`'s.

    >>> result = run_episode("oreschu", agent="adaptive", p=0.2, seed=7)
    >>> sorted(result)
    ['agent', 'discrepancies', 'domain', 'goals', 'p', 'penalty', 'seed', 'ticks']
    >>> result["discrepancies"]
    0
    """
    return Episode(world, agent, p, seed, **options).run()


def run_episodes(
    world: str,
    agent: PolicyLike = DEFAULT_VARIANT,
    p: float = 0.0,
    seeds: Iterable[int] = (0,),
    **options: Any,
) -> list[dict[str, Any]]:
    """``[run_episode(world, agent, p, seed, **options) for seed in seeds]``, on one world.

    The world is built and its configuration checked once, then reset from each seed in
    turn (what :meth:`rhtn.worlds.GridWorld.reset` is for), so the results are
    run_episode's, seed for seed, in any order. A sweep plays each cell's episodes this
    way: building the world, its domain and its checked configuration for every episode
    cost about a tenth of a sweep's CPU (BENCHMARKS.md). Every seed is checked before
    the first episode starts. ``trace`` is refused, since each episode would overwrite
    the one before: give it to :func:`run_episode`, one seed at a time.
    """
    if options.get("trace") is not None:
        raise ConfigError(
            "run_episodes writes no trace (each episode would overwrite the one before); "
            "give trace to run_episode, one seed at a time"
        )
    if isinstance(seeds, int | str | bytes):
        raise ConfigError(f"seeds must be a sequence of seeds, not {seeds!r}")
    checked = [check_seed(seed) for seed in seeds]
    episode = Episode(world, agent, p, checked[0] if checked else 0, **options)
    return [episode.run(seed=seed) for seed in checked]
