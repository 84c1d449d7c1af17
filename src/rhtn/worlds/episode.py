"""One episode of a world, played by R-HTN agents: :func:`run_episode` and :class:`Episode`.

Each tick, every active agent takes one R-HTN decision (:meth:`rhtn.rebel.Agent.decide`)
on the state the agents before it left, in id order, and the simulator executes it: the
chosen move, or the abandonment. Then the hazards respawn. Whenever the simulated user
gives an agent a new goal (MONSTER's second gold cell), the agent is assigned
``reach(agent, goal)``.

Beyond the paper: the agent variants of :mod:`rhtn.worlds.variants` by name, an agent's
``lookahead`` (how many actions ahead it checks for projected D-discrepancies) and
``patience`` (``adaptive-wait``'s bound), the world-neutral ``gap`` between hazards,
and ``timed=True`` to measure the time the agents spend deciding.
"""

from __future__ import annotations

import time
from collections.abc import Callable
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
from rhtn.worlds.variants import Chosen, choose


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


class Episode:
    """One episode: a world, an agent variant, p and a seed; :meth:`run` plays it.

    Args mirror :func:`run_episode`. The world is built (and the configuration checked)
    at once; :meth:`run` resets it with the seed and plays to the end. ``episode.world``
    is the simulator, for pictures of the state after every tick (``on_tick``).
    """

    def __init__(
        self,
        world: str,
        agent: PolicyLike = "adaptive",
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
        self.agent = choose(agent, patience=patience, lookahead=lookahead)
        self.seed = check_seed(seed)
        settings = world_settings(info.name, gap, config)
        self.world: GridWorld = info.simulator(make_config(info.name, p=p, **settings))
        if trace is not None and not isinstance(trace, str | Path | TraceWriter):
            raise ConfigError(f"trace must be a path or a TraceWriter, not {trace!r}")
        self.trace: str | Path | TraceWriter | None = trace
        self.record = record
        self.keep_decisions = decisions
        self.timed = timed

    def run(self, on_tick: Callable[[GridWorld], None] | None = None) -> dict[str, Any]:
        """Reset the world with the seed and play the episode; return its measures.

        ``on_tick(world)`` is called after the start and after every tick.
        """
        self.world.reset(self.seed)
        return _played(self.world, self.agent, self.trace, self.record, self.keep_decisions,
                       self.timed, on_tick)


def play(
    world: GridWorld,
    agent: PolicyLike = "adaptive",
    *,
    lookahead: int = 1,
    patience: int | None = None,
    trace: str | Path | TraceWriter | None = None,
    record: bool = False,
    decisions: bool = False,
    timed: bool = False,
    on_tick: Callable[[GridWorld], None] | None = None,
) -> dict[str, Any]:
    """Play ``world``, already reset or set up, to the end of its episode with R-HTN agents.

    Each agent is an :class:`~rhtn.rebel.agent.Agent` of the world's domain for the
    variant's repair (:meth:`~rhtn.worlds.GridWorld.domain_for`) under the ``agent``
    policy, looking ``lookahead`` actions ahead, given ``reach(agent, goal)`` for its
    goal. Arguments and result are those of :func:`run_episode`; ``on_tick(world)`` is
    called after the start and after every tick.
    """
    return _played(world, choose(agent, patience=patience, lookahead=lookahead), trace, record,
                   decisions, timed, on_tick)


def _played(
    world: GridWorld,
    agent: Chosen,
    trace: str | Path | TraceWriter | None,
    record: bool,
    decisions: bool,
    timed: bool,
    on_tick: Callable[[GridWorld], None] | None,
) -> dict[str, Any]:
    if trace is not None and not isinstance(trace, str | Path | TraceWriter):
        raise ConfigError(f"trace must be a path or a TraceWriter, not {trace!r}")
    writer = TraceWriter(trace) if isinstance(trace, str | Path) else trace
    try:
        return _play(world, agent, writer, record, decisions, timed, on_tick)
    finally:
        if writer is not None and writer is not trace:
            writer.close()


def _play(
    world: GridWorld,
    chosen: Chosen,
    writer: TraceWriter | None,
    record: bool,
    decisions: bool,
    timed: bool,
    on_tick: Callable[[GridWorld], None] | None,
) -> dict[str, Any]:
    policy, strategy = chosen.policy, chosen.strategy
    domain = world.domain_for(strategy)
    fmt = domain.format_task
    lookahead = strategy.lookahead
    agents = [
        Agent(domain, policy, name=i, tasks=reach_tasks(i, goal), lookahead=lookahead)
        for i, goal in enumerate(world.state.goals)
    ]
    clock = time.perf_counter
    deciding = 0.0
    decided = 0
    assigned = list(world.state.goals)
    records: list[dict[str, Any]] | None = [] if record else None
    kept: list[Decision] | None = [] if decisions else None
    outputs = writer is not None or records is not None
    # Nobody reads a decision's chain unless it is written, recorded or kept.
    record = outputs or kept is not None

    def emit(line: dict[str, Any]) -> None:
        if writer is not None:
            writer.write_record(line)
        if records is not None:
            records.append(line)

    if outputs:
        head = world.episode_record(chosen.name)
        options = strategy.agent_options()
        if options:
            head["agent_options"] = options
        emit(head)
        emit(world.tick_record())
    if on_tick is not None:
        on_tick(world)
    status = world.status
    while not world.done:
        tick = world.tick + 1
        for i, agent in enumerate(agents):
            if status[i] != ACTIVE:
                continue
            if timed:
                started = clock()
                decision = agent.decide(world.state, tick, record=record)
                deciding += clock() - started
                decided += 1
            else:
                decision = agent.decide(world.state, tick, record=record)
            if kept is not None:
                kept.append(decision)
            if outputs:
                emit(decision.to_dict(fmt))
            if decision.status == ACTED:
                world.act(i, decision.action[0])  # type: ignore[index]
            elif decision.status == ABANDONED:
                world.abandon(i, stopped=_stops(decision))
            else:  # idle or failed: nothing left to pursue
                world.abandon(i)
            goal = world.state.goals[i]
            if goal != assigned[i]:
                assigned[i] = goal
                agent.assign(reach_tasks(i, goal))
            if world.done:
                break
        world.end_tick()
        if outputs:
            emit(world.tick_record())
        if on_tick is not None:
            on_tick(world)
    result: dict[str, Any] = {
        "domain": world.name,
        "agent": chosen.name,
        "p": world.config.p,
        "seed": world.seed,
        "ticks": world.tick,
        **world.measures(),
    }
    if outputs:
        emit({"type": "measures", **result})
    if timed:
        result["decision_seconds"] = deciding
        result["decision_count"] = decided
    if records is not None:
        result["records"] = records
    if kept is not None:
        result["decisions"] = kept
    return result


def _stops(decision: Decision) -> bool:
    """True when the abandonment stops the agent for good (boxed in, only hard breaks left)."""
    return bool(decision.events) and decision.events[-1].stop


def run_episode(
    world: str,
    agent: PolicyLike = "adaptive",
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
) -> dict[str, Any]:
    """Play one episode of ``world`` and return its measures.

    Args:
        world: ``"oreschu"`` or ``"monster"``.
        agent: a variant's name (``"compliant"``, ``"nonadaptive"``, ``"adaptive"``,
            ``"adaptive-plan"``, ``"adaptive-wait"``; see :mod:`rhtn.worlds.variants`) or
            a Policy object.
        p: the probability that each hazard respawns at each tick.
        seed: the episode's seed (a non-negative integer); the same world, settings and
            seed give the same map for every agent.
        lookahead: how many actions ahead the agents check for projected
            D-discrepancies (1: the paper's agents).
        patience: ``adaptive-wait``'s bound, the most ticks it waits per goal (default
            :data:`rhtn.worlds.patience.DEFAULT_PATIENCE`).
        gap: the least number of free cells between two hazards, in either world (it
            sets ``zone_gap`` or ``monster_gap``; 0 lets hazards touch).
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

    Returns:
        ``{"domain", "agent", "p", "seed", "ticks", "goals", "discrepancies"}`` plus
        ``"penalty"`` (O-RESCHU) or ``"gold"`` and ``"deaths"`` (MONSTER): the object
        ``rhtn run --json`` prints and the trace's last line holds.

    >>> result = run_episode("oreschu", agent="adaptive", p=0.2, seed=7)
    >>> sorted(result)
    ['agent', 'discrepancies', 'domain', 'goals', 'p', 'penalty', 'seed', 'ticks']
    >>> result["discrepancies"]
    0
    """
    episode = Episode(
        world, agent, p, seed, lookahead=lookahead, patience=patience, gap=gap, trace=trace,
        record=record, decisions=decisions, timed=timed, **config,
    )
    return episode.run()
