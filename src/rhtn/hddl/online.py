"""Algorithm 1 online, in an HDDL world that changes while the agent acts.

An :class:`OnlineEpisode` runs one :class:`rhtn.Agent` on a problem's top-level tasks,
one at a time, in a world whose facts an events file changes between ticks:

1. before the decision of tick ``t`` the events of ``t`` change the state;
2. the agent decides (RSeekPlan to its first action, RepairTasksIfNeeded on it); a
   decision that acts ends the tick, and the action is executed;
3. a decision that does not act resolves the top-level task it was on: *achieved* (it
   decomposed to nothing: all its actions are done), *abandoned* (after a
   D-discrepancy) or *failed* (no applicable decomposition is left); the agent then
   takes the next top-level task in the same tick.

The episode ends when every top-level task is resolved or after ``max_ticks`` ticks.
The world behind it is anything that satisfies :class:`World`, normally
:class:`rhtn.hddl.world.HDDLWorld` (a compiled HDDL problem with its directives and
events).
"""

from __future__ import annotations

import random
from collections import deque
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

from rhtn.hddl.events import Change
from rhtn.htn.domain import Domain
from rhtn.htn.tasks import Task
from rhtn.rebel.agent import Agent
from rhtn.rebel.decision import ABANDONED, ACTED, FAILED, IDLE, Decision
from rhtn.rebel.plan_repair import caused, violations
from rhtn.rebel.policies import Policy

MEASURES: tuple[tuple[str, str], ...] = (
    ("achieved", "top-level tasks achieved"),
    ("abandoned", "top-level tasks abandoned"),
    ("failed", "top-level tasks failed (no applicable decomposition left)"),
    ("discrepancies", "D-discrepancies (actions ending in a violating state)"),
    ("actions", "actions executed"),
    ("ticks", "ticks"),
)
"""Every measure of an online HDDL episode, ``(key, label)``, in the order shown."""

TRACE_VERSION = 1
"""The version of the trace format an online HDDL episode writes (its episode record)."""

_RESOLUTION = {IDLE: "achieved", ABANDONED: "abandoned", FAILED: "failed"}


class World(Protocol):
    """What an online episode needs from an HDDL problem with directives and events."""

    name: str
    domain: Domain

    def initial_state(self) -> Any:
        """The problem's initial state."""
        ...

    def top_tasks(self) -> list[Task]:
        """The problem's top-level tasks, in order."""
        ...

    def events(self, rng: random.Random) -> Callable[[int], list[Change]]:
        """``changes(tick)``: the event changes before the decision of ``tick``."""
        ...

    def change(self, state: Any, changes: Sequence[Change]) -> tuple[Any, list[Change]]:
        """``state`` with ``changes`` made, and those of them that changed a fact."""
        ...


@dataclass(frozen=True, slots=True)
class Tick:
    """What happened in one tick: the facts the world changed, the decisions, the action.

    ``caused`` names the directive the action newly violated (None when it violated
    nothing that was not already violated before it); ``violating`` is True when the
    state after the action violates some directive (a D-discrepancy of the measures).
    """

    tick: int
    changed: tuple[Change, ...]
    decisions: tuple[Decision, ...]
    action: Task | None
    violating: bool = False
    caused: str | None = None
    resolved: tuple[tuple[Task | None, str], ...] = field(default=())

    def to_dict(self) -> dict[str, Any]:
        """The tick as a JSON-ready ``tick`` trace record (its decisions are separate)."""
        return {
            "type": "tick",
            "tick": self.tick,
            "changed": [str(c) for c in self.changed],
            "action": None if self.action is None else list(self.action),
            "violating": self.violating,
            "caused": self.caused,
            "resolved": [[None if task is None else list(task), how]
                         for task, how in self.resolved],
        }


class OnlineEpisode:
    """One online run of an agent variant on an HDDL world.

    Args:
        world: the problem, its directives and its events.
        policy: ``rhtn.Compliant()``, ``Nonadaptive()`` or ``Adaptive()``.
        lookahead: how many actions ahead the agent checks (and its repair looks).
        seed: seeds the events' random stream (the only chance in an episode).
        max_ticks: the most ticks the episode lasts.
        agent_name: the agent's name in decisions and sentences (default: the
            policy's name, so a sentence reads "agent adaptive refused ...").
    """

    def __init__(
        self,
        world: World,
        policy: Policy,
        *,
        lookahead: int = 1,
        seed: int = 0,
        max_ticks: int = 1000,
        agent_name: str | None = None,
    ) -> None:
        self.world = world
        self.policy = policy
        self.lookahead = lookahead
        self.seed = seed
        self.max_ticks = max_ticks
        self.agent = Agent(world.domain, policy, name=agent_name or policy.name,
                           lookahead=lookahead)
        self.counts = {key: 0 for key, _ in MEASURES}
        self.state: Any = None

    def run(self) -> Iterator[Tick]:
        """Play the episode, yielding every tick; :meth:`measures` holds the totals."""
        world, agent, counts = self.world, self.agent, self.counts
        domain = world.domain
        directives = domain.directives
        events = world.events(random.Random(self.seed))
        state = world.initial_state()
        todo = deque(world.top_tasks())
        current: Task | None = None
        for tick in range(self.max_ticks):
            if agent.idle and not todo:
                break
            state, changed = world.change(state, events(tick))
            decisions: list[Decision] = []
            resolved: list[tuple[Task | None, str]] = []
            action = None
            while True:
                if agent.idle:
                    if not todo:
                        break
                    current = todo.popleft()
                    agent.assign([current])
                decision = agent.decide(state, tick)
                decisions.append(decision)
                if decision.status == ACTED:
                    action = decision.action
                    break
                how = _RESOLUTION[decision.status]
                counts[how] += 1
                resolved.append((current, how))
            violating, newly = False, None
            if action is not None:
                before = violations(directives, state, agent.name)
                state = domain.apply(state, action)
                after = violations(directives, state, agent.name)
                violating, newly = bool(after), caused(before, after)
                counts["actions"] += 1
                counts["discrepancies"] += violating
                if agent.idle:  # that was the last action of its top-level task
                    counts["achieved"] += 1
                    resolved.append((current, "achieved"))
            counts["ticks"] = tick + 1
            self.state = state
            yield Tick(tick, tuple(changed), tuple(decisions), action, violating, newly,
                       tuple(resolved))
        self.state = state

    def episode_record(self) -> dict[str, Any]:
        """The trace's first record: the world, the agent and what it was asked to do."""
        fmt = self.world.domain.format_task
        return {
            "type": "episode",
            "version": TRACE_VERSION,
            "world": "hddl",
            "domain": self.world.domain.name,
            "problem": self.world.name,
            "agent": self.policy.name,
            "seed": self.seed,
            "lookahead": self.lookahead,
            "agents": [{"id": self.agent.name, "name": self.agent.name}],
            "directives": [d.name for d in self.world.domain.directives],
            "tasks": [fmt(t) for t in self.world.top_tasks()],
        }

    def measures(self) -> dict[str, int]:
        """The measures so far, keyed as :data:`MEASURES`."""
        return dict(self.counts)
