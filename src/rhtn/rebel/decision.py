"""A decision is a value: what one agent did at one step of online planning, and why.

Traces, explanations, metrics and the replay page are all read from :class:`Decision`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from rhtn.htn.tasks import Task, TaskFormatter, format_task

ACTED = "acted"
"""The agent chose an action for the environment to execute."""
IDLE = "idle"
"""The agent had no task: nothing to do."""
ABANDONED = "abandoned"
"""rhtn's one word for giving up: the status of a decision that gave up its task list
after a D-discrepancy, the response of that event, and the status of an agent (in a
world, :mod:`rhtn.worlds.simulator`) that gave up its goal."""
FAILED = "failed"
"""No method sequence led to an applicable action; the task list was dropped."""

REPAIRED = "repaired"
"""The repair changed the task list."""
OVERRIDDEN = "overridden"
"""A user override let the violating action through."""
UNCHANGED = "unchanged"
"""The repair returned the same task list, so the action went ahead."""
IGNORED = "ignored"
"""The policy does not heed directives (Compliant): the action went ahead unchecked."""

RESPONSES = (REPAIRED, ABANDONED, OVERRIDDEN, UNCHANGED, IGNORED)
"""Every event response, in the order the trace format lists them."""

KEPT_VIOLATION = "repair kept the violating step"
"""The mark of a projected D-discrepancy whose repair kept the task list (see
:attr:`DirectiveEvent.kept_violation`)."""


@dataclass(frozen=True, slots=True)
class DirectiveEvent:
    """One D-discrepancy met during a decision and what the agent did about it.

    Attributes:
        kind: ``"immediate"`` or ``"projected"``.
        directive: the violated directive's name.
        witness: what its predicate returned (e.g. the red zone's number).
        violation: the phrase for it: ``"it would enter red zone 7"``.
        action: the action the agent was about to take (``a0``).
        response: ``"repaired"``, ``"abandoned"``, ``"overridden"``, ``"unchanged"``
            (the repair kept the task list, so the action went ahead) or ``"ignored"``
            (the policy does not heed directives: Compliant).
        replacement: the action the repair put in place of ``action``, if any.
        alternatives: what the repair considered, as ``(action, score)`` pairs or actions.
        note: the repair's or abandonment's reason, e.g. ``"9 steps from pink instead of 11"``;
            for ``"ignored"``, the policy that ignored it (``"Compliant"``).
        overridden_by: who overrode the directive, for ``"overridden"``.
        tasks: the task list the repair produced.
        depth: how many actions ahead the violation lies (1 unless the agent looks ahead).
        trigger: with lookahead, the later action whose result breaks the directive.
        stop: for ``"abandoned"``, True when the agent cannot go on at all (boxed in),
            not just with this task.
    """

    kind: str
    directive: str
    witness: Any
    violation: str
    action: Task
    response: str
    replacement: Task | None = None
    alternatives: tuple[Any, ...] = ()
    note: str = ""
    overridden_by: str | None = None
    tasks: tuple[Task, ...] = ()
    depth: int = 1
    trigger: Task | None = None
    stop: bool = False

    @property
    def kept_violation(self) -> bool:
        """True when a repair kept the step that breaks the directive (projected, unchanged).

        Algorithm 1 then lets the violating action through; the sentence says so first.
        """
        return self.response == UNCHANGED and self.kind == "projected"

    def sentence(self, agent: Any, fmt: TaskFormatter = format_task) -> str:
        """This event as one plain sentence."""
        act = fmt(self.action)
        label = f"{self.kind} D-discrepancy"
        if self.depth > 1 and self.trigger is not None:
            label += f", {self.depth} actions ahead at {fmt(self.trigger)}"
        who = _agent_label(agent)
        went_ahead = f"{who} went ahead with {act} although {self.violation} ({label})"
        if self.response == OVERRIDDEN:
            return f"{went_ahead}: {self.directive} was overridden by {self.overridden_by}"
        if self.response == IGNORED:
            return f"{went_ahead}: ignored: {self.note or 'its policy heeds no directive'}"
        if self.kept_violation:
            return f"{went_ahead}: {KEPT_VIOLATION}" + (f": {self.note}" if self.note else "")
        if self.kind == "immediate":
            head = f"{who} stopped before {act}: {self.violation} ({label})"
        else:
            head = f"{who} refused {act}: {self.violation} ({label})"
        if self.response == REPAIRED:
            if self.replacement is not None:
                tail = f"took {fmt(self.replacement)} instead"
            else:
                tail = "repaired its task list to " + ", ".join(fmt(t) for t in self.tasks)
            return f"{head}; {tail}" + (f", {self.note}" if self.note else "")
        if self.response == ABANDONED:
            return f"{head}; abandoned its task" + (f": {self.note}" if self.note else "")
        tail = "; its repair kept the plan, so it went ahead"
        return head + tail + (f": {self.note}" if self.note else "")

    def to_dict(self, fmt: TaskFormatter = format_task) -> dict[str, Any]:
        """A JSON-ready dict of this event."""
        return {
            "kind": self.kind,
            "directive": self.directive,
            "witness": self.witness,
            "violation": self.violation,
            "action": list(self.action),
            "response": self.response,
            "replacement": None if self.replacement is None else list(self.replacement),
            "alternatives": [list(a) if isinstance(a, tuple) else a for a in self.alternatives],
            "note": self.note,
            "overridden_by": self.overridden_by,
            "depth": self.depth,
            "trigger": None if self.trigger is None else list(self.trigger),
            "stop": self.stop,
            "kept_violation": self.kept_violation,
        }


@dataclass(frozen=True, slots=True)
class Decision:
    """What one agent decided at one step, and why.

    Attributes:
        agent: the agent's name.
        status: :data:`ACTED`, :data:`IDLE`, :data:`ABANDONED` or :data:`FAILED`.
        action: the action for the environment to execute, or None.
        chain: the tasks and methods that produced ``action``, from the top task down to
            the action: ``((("reach", 3, "pink"), "navigate_distant"), (("down", 3), None))``.
        events: the D-discrepancies met and how each was handled, in order.
        tick: the environment's tick, when the caller gave one.
        task: the task the agent was working on (the first one on its list).
    """

    agent: Any
    status: str
    action: Task | None
    chain: tuple[tuple[Task, str | None], ...] = ()
    events: tuple[DirectiveEvent, ...] = ()
    tick: int | None = None
    task: Task | None = None

    @property
    def refused(self) -> bool:
        """True when the agent met a D-discrepancy that it did not let through.

        Overridden and ignored (Compliant) D-discrepancies are let through.
        """
        return any(e.response not in _LET_THROUGH for e in self.events)

    @property
    def ignored(self) -> bool:
        """True when the agent's policy ignored a D-discrepancy it met (Compliant)."""
        return any(e.response == IGNORED for e in self.events)

    @property
    def stopped(self) -> bool:
        """True when the agent abandoned because it cannot go on at all (boxed in)."""
        return any(e.stop for e in self.events)

    @property
    def overridden(self) -> bool:
        """True when a user override let a violating action through."""
        return any(e.response == OVERRIDDEN for e in self.events)

    def sentence(self, fmt: TaskFormatter = format_task) -> str:
        """The decision as plain sentences, e.g.

        "agent 3 refused down(3): it would enter red zone 7 (projected D-discrepancy);
        took left(3) instead, 9 steps from pink instead of 11".
        """
        who = _agent_label(self.agent)
        parts = [event.sentence(self.agent, fmt) for event in self.events]
        if self.status == IDLE:
            parts.append(f"{who} has nothing to do")
        elif self.status == FAILED:
            what = fmt(self.task) if self.task else "its tasks"
            parts.append(f"{who} found no applicable decomposition for {what} and dropped it")
        elif self.status == ACTED and not self.events:
            for_what = f" for {fmt(self.chain[0][0])}" if len(self.chain) > 1 else ""
            parts.append(f"{who} did {fmt(self.action)}{for_what}")  # type: ignore[arg-type]
        return "; then ".join(parts)

    def to_dict(self, fmt: TaskFormatter = format_task) -> dict[str, Any]:
        """A JSON-ready dict of this decision, its sentence included."""
        return {
            "type": "decision",
            "tick": self.tick,
            "agent": self.agent,
            "status": self.status,
            "action": None if self.action is None else list(self.action),
            "task": None if self.task is None else list(self.task),
            "chain": [[list(task), method] for task, method in self.chain],
            "events": [e.to_dict(fmt) for e in self.events],
            "sentence": self.sentence(fmt),
        }


_LET_THROUGH = (OVERRIDDEN, IGNORED)


def _agent_label(agent: Any) -> str:
    return "the agent" if agent is None else f"agent {agent}"
