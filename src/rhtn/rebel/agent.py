"""The R-HTN online agent: plan while acting, check directives, repair or refuse (Algorithm 1).

Each call to :meth:`Agent.decide` is one trip through RSeekPlan up to the execution of
``a0`` (line 14): it decomposes the task list until its first applicable action,
runs RepairTasksIfNeeded (lines 25-33), restarts with the same state whenever the task
list was changed (lines 12-13), and finally hands ``a0`` back for the environment to
execute. The next decision starts from whatever state the environment then reports.
Executed actions are never backtracked over.
"""

from __future__ import annotations

import sys
from collections.abc import Collection, Iterator, Sequence
from typing import Any

from rhtn.errors import ConfigError, DomainError, KeptViolationError, RepairLoopError
from rhtn.htn.domain import Domain
from rhtn.htn.planner import first_action, from_cells, seek_first_action, to_cells
from rhtn.htn.tasks import Task, check_task, is_task
from rhtn.limits import DEFAULT_DECISION_EXPANSIONS, check_max_expansions
from rhtn.rebel.decision import (
    ABANDONED,
    ACTED,
    FAILED,
    IDLE,
    IGNORED,
    KEPT_VIOLATION,
    OVERRIDDEN,
    REPAIRED,
    UNCHANGED,
    Decision,
    DirectiveEvent,
)
from rhtn.rebel.directives import IMMEDIATE, PROJECTED, Discrepancy
from rhtn.rebel.policies import PolicyLike, as_policy
from rhtn.rebel.repairs import Abandon, Repair, Response, as_response


class Agent:
    """One online R-HTN agent acting in a domain under a policy.

    Args:
        domain: the HTN domain with its directives and repairs.
        policy: :class:`~rhtn.rebel.policies.Compliant`, ``Nonadaptive``, ``Adaptive``
            (the default) or a policy of your own: a name (``"adaptive"``), a
            :class:`~rhtn.rebel.policies.Policy` subclass or an instance.
        name: the agent's name, passed to directive predicates and used in sentences.
        tasks: the initial task list.
        max_repairs: how many times one decision may change the task list before
            :class:`~rhtn.errors.RepairLoopError` is raised (a repair that never settles).
        max_expansions: the planning budget of one decision, in task expansions
            (default :data:`rhtn.limits.DEFAULT_DECISION_EXPANSIONS`, so a domain that
            recurses forever raises :class:`~rhtn.errors.BudgetExceeded` instead of
            hanging); None for no bound.
        lookahead: how many actions ahead to check for projected D-discrepancies: the
            agent decomposes its task list ``lookahead`` actions ahead without executing
            them and checks every projected state ``pi_k(s)``, ``k = 1..lookahead``
            (paper Table 1, row 2). 1 is the paper's agent.
        strict: raise :class:`~rhtn.errors.KeptViolationError` when a repair returns the
            same task list for a projected D-discrepancy, instead of letting the violating
            action through as Algorithm 1 does (the event is then marked
            "repair kept the violating step").

    >>> from rhtn.htn import Domain
    >>> d = Domain("line")
    >>> d.add_action(lambda x: x + 1, name="right")
    >>> d.add_method("go", lambda x, g: [("right",), ("go", g)] if x < g else None)
    >>> d.add_method("go", lambda x, g: [] if x == g else None)
    >>> agent = Agent(d, tasks=[("go", 2)])
    >>> agent.decide(0).action, agent.decide(1).action, agent.decide(2).status
    (('right',), ('right',), 'idle')
    """

    def __init__(
        self,
        domain: Domain,
        policy: PolicyLike | None = None,
        *,
        name: Any = None,
        tasks: Sequence[Task] = (),
        max_repairs: int = 100,
        max_expansions: int | None = DEFAULT_DECISION_EXPANSIONS,
        lookahead: int = 1,
        strict: bool = False,
    ) -> None:
        if not isinstance(lookahead, int) or lookahead < 1:
            raise ConfigError(f"lookahead must be a whole number >= 1, not {lookahead!r}")
        self.domain = domain
        self.policy = as_policy("adaptive" if policy is None else policy)
        self.policy.check(domain)
        self.name = name
        self.max_repairs = max_repairs
        self.max_expansions = check_max_expansions(max_expansions)
        self.lookahead = lookahead
        self.strict = strict
        self._cells: Any = None
        self._serial = 0
        self._overrides: dict[str, list[tuple[Task | None, str]]] = {}
        self.assign(tasks)

    def __repr__(self) -> str:
        return f"Agent({self.name!r}, {self.policy!r}, tasks={self.tasks!r})"

    @property
    def tasks(self) -> list[Task]:
        """The agent's current task list (a copy)."""
        return from_cells(self._cells)

    @property
    def idle(self) -> bool:
        """True when the agent has no task left."""
        return self._cells is None

    def assign(self, tasks: Sequence[Task]) -> None:
        """Replace the agent's task list: the user gives it a new command."""
        self._cells = to_cells(check_task(t, f"the tasks assigned to agent {self.name}")
                               for t in tasks)

    def override(self, directive: str, task: Task | None = None, *, by: str = "user") -> None:
        """Let ``directive`` be violated while this agent works on ``task`` (any task if None).

        The agent then proceeds where it would have refused, and its decision records the
        override and ``by`` whom (the paper's *controllable* rebel, Section 8).
        """
        if not any(d.name == directive for d in self.domain.directives):
            raise DomainError(
                f"domain {self.domain.name!r} has no directive {directive!r} to override"
            )
        self._overrides.setdefault(directive, []).append((task, by))

    def clear_overrides(self) -> None:
        """Withdraw every override given to this agent."""
        self._overrides.clear()

    def decide(self, state: Any, tick: int | None = None, *, record: bool = True) -> Decision:
        """Take one online decision in ``state``: the next action to execute, and why.

        ``record=False`` is for a caller that keeps no record of the decision (no trace,
        no replay, no list of decisions): the decision is the same, but its ``chain``
        (the tasks and methods down to the action, for explanations) is left empty
        instead of being collected.
        """
        # The task the agent was working on when the decision began, whatever repairs do.
        task = self._cells[0] if self._cells is not None else None
        status, action, node, events = self._take(state)
        chain = _chain(node) if record and node is not None else ()
        return Decision(self.name, status, action, chain, events, tick, task)

    def decide_action(self, state: Any) -> tuple[str, Task | None, bool]:
        """The decision :meth:`decide` takes in ``state``, as ``(status, action, stop)``.

        For a caller that keeps nothing of the decision but what to execute (a sweep's
        episodes): no :class:`~rhtn.rebel.decision.Decision` is built. ``stop`` is True
        when the agent abandons because it cannot go on at all (boxed in), as
        :attr:`Decision.stopped <rhtn.rebel.decision.Decision.stopped>` of the last event
        says.
        """
        status, action, _, events = self._take(state, ignored=False)
        return status, action, bool(events) and events[-1].stop

    def _take(
        self, state: Any, *, ignored: bool = True
    ) -> tuple[str, Task | None, Any, tuple[DirectiveEvent, ...]]:
        """One trip through RSeekPlan: ``(status, action, node of the action, events)``.

        The agent's task list is left as the decision leaves it. Most decisions meet no
        D-discrepancy: their first action is found and checked here directly, and only a
        decision with something to answer (or to look further ahead for) goes through
        :meth:`_checked`, which checks again from the same found action (directive
        predicates are functions of the state). ``ignored=False`` is for a caller that
        keeps no events: a policy that heeds no directive then checks none, since what it
        would record (``ignored`` events) changes nothing it does, and :meth:`_checked`
        builds no event (its ``record``).
        """
        self._serial += 1
        cells = self._cells
        if cells is None:
            return IDLE, None, None, ()
        domain = self.domain
        limit = self.max_expansions
        found = first_action(domain, state, cells, self._serial,
                             sys.maxsize if limit is None else limit)
        if found is None:
            self._cells = None
            return FAILED, None, None, ()
        action = found[0]
        if action is None:
            self._cells = None
            return IDLE, None, None, ()
        directives = domain.directives
        if directives:
            heeds = self.policy.heeds_directives
            if heeds and self.lookahead != 1:
                return self._checked(state, found, record=ignored)
            if heeds or ignored:
                name = self.name
                projected = found[1]
                for directive in directives:
                    if directive.predicate(state, name) or directive.predicate(projected, name):
                        return self._checked(state, found, record=ignored)
        self._cells = found[2]
        return ACTED, action, found[3], ()

    def _checked(
        self, state: Any, found: Found | None, *, record: bool = True
    ) -> tuple[str, Task | None, Any, tuple[DirectiveEvent, ...]]:
        """RSeekPlan from a found first action with RepairTasksIfNeeded (lines 12-33).

        ``found`` is :func:`~rhtn.htn.planner.first_action`'s tuple (:data:`Found`).
        Restarts with the same state whenever a repair changed the task list, seeking the
        first action of the new one (``found`` None), up to ``max_repairs`` times.

        ``record=False`` is for a caller that keeps no event (:meth:`decide_action`): the
        decision is the same, but no event is built, no violation phrase written, and the
        repairs are told that nobody reads their notes (``Discrepancy.recorded``). Of the
        events, only an abandonment that stops the agent comes back, since its ``stop`` is
        all such a caller reads.
        """
        met: list[_Met] = []
        heeds = self.policy.heeds_directives
        for _ in range(self.max_repairs + 1):
            if found is None:
                if self._cells is None:
                    return IDLE, None, None, _events(met, record)
                sought = self._r_seek_plan(state)
                if sought is None:
                    self._cells = None
                    return FAILED, None, None, _events(met, record)
                if sought[0] is None:
                    self._cells = None
                    return IDLE, None, None, _events(met, record)
                if self.lookahead == 1 and self._meets_no_directive(state, sought[1]):
                    # The repaired list's first action goes ahead: nothing left to answer.
                    self._cells = sought[2]
                    return ACTED, sought[0], sought[3], _events(met, record)
                found = sought
            if not heeds:
                self._record_ignored(state, found, met)
            elif self.domain.directives:
                outcome = self._repair_tasks_if_needed(state, found, met, record)
                if outcome == ABANDONED:
                    self._cells = None
                    return ABANDONED, None, found[3], _events(met, record)
                if isinstance(outcome, list):
                    self._cells = to_cells(outcome)
                    found = None
                    continue
            self._cells = found[2]
            return ACTED, found[0], found[3], _events(met, record)
        raise RepairLoopError(
            f"agent {self.name}: the repairs changed the task list {self.max_repairs} times in "
            f"one decision without settling; last events: "
            + "; ".join(_event(*m).sentence(self.name, self.domain.format_task)
                        for m in met[-3:])
        )

    def _r_seek_plan(self, state: Any) -> Any:
        """RSeekPlan up to line 10 of Algorithm 1: decompose the task list in ``state`` to its
        first applicable action ``a0``, as :func:`~rhtn.htn.planner.first_action`'s tuple
        (None when no decomposition reaches one)."""
        limit = self.max_expansions
        return first_action(self.domain, state, self._cells, self._serial,
                            sys.maxsize if limit is None else limit)

    def _meets_no_directive(self, state: Any, projected: Any) -> bool:
        """True when no directive holds on ``state`` (s) nor on ``projected`` (a0(s)).

        :meth:`_take` makes the same check inline, on every decision.
        """
        name = self.name
        for directive in self.domain.directives:
            if directive.predicate(state, name) or directive.predicate(projected, name):
                return False
        return True

    def _response(self, discrepancy: Discrepancy, state: Any, tasks: list[Task]) -> Response:
        """The policy's answer to ``discrepancy`` for ``tasks``, checked once.

        What the policy returned is normalised (:func:`~rhtn.rebel.repairs.as_response`)
        and each task of a repair checked in one pass: that it is a task, then that the
        domain declares it (:meth:`_check_declared`). The policy's name is formatted only
        into an error message.
        """
        value = self.policy.respond(self.domain, discrepancy, state, tasks)
        if isinstance(value, Abandon):
            return value
        if not isinstance(value, Repair):
            value = as_response(value, self._policy_named)
            if isinstance(value, Abandon):
                return value
        declares = self.domain.declares
        undeclared = False
        for task in value.tasks:
            if not is_task(task):  # as_response's error for it, before any undeclared one
                check_task(task, f"the task list returned by {self._policy_named()}")
            if not declares(task[0]):
                undeclared = True
        if undeclared:
            self._check_declared(value.tasks, discrepancy)
        return value

    def _policy_named(self) -> str:
        """The policy as error messages name it: ``"the policy Adaptive()"``."""
        return f"the policy {self.policy!r}"

    def _check_declared(self, tasks: Sequence[Task], discrepancy: Discrepancy) -> None:
        """Refuse a repaired task list naming a task the domain does not declare.

        The planner would find it later and could only blame "the initial task list".
        """
        for task in tasks:
            if not self.domain.declares(task[0]):
                repair = "repairTaskListState" if discrepancy.kind == IMMEDIATE else (
                    "repairTaskListEffect")
                raise DomainError(
                    f"domain {self.domain.name!r}: the repair ({repair}, policy "
                    f"{self.policy!r}) of the {discrepancy.kind} D-discrepancy on "
                    f"{discrepancy.action!r} returned the task {task!r}, which is neither an "
                    f"action nor a compound task with methods"
                )

    def explain(self, decision: Decision) -> str:
        """The decision as a sentence, with this agent's domain's task names."""
        return decision.sentence(self.domain.format_task)

    def _repair_tasks_if_needed(
        self, state: Any, found: Found, met: list[_Met], record: bool = True
    ) -> list[Task] | str | None:
        """RepairTasksIfNeeded (lines 25-33) on ``a0``: the new task list, or what else.

        Returns the repaired task list when a repair changed it, :data:`ABANDONED` when the
        policy abandoned, or None when ``a0`` goes ahead. A repair that keeps the task
        list answers only its own D-discrepancy: the checks go on with the next one, so
        an immediate repair that keeps the list still leaves the projected check to run.
        Each D-discrepancy met is added to ``met`` with its answer (see :func:`_event`).
        """
        action = found[0]
        assert action is not None  # decide() returns IDLE before checking when there is none
        tasks: list[Task] | None = None  # built at the first D-discrepancy: most have none
        answered: set[tuple[str, str, int]] = set()
        while True:
            discrepancy = self._discrepancy(state, found, met, answered, record)
            if discrepancy is None:
                return None
            if tasks is None:
                tasks = [action, *from_cells(found[2])]
            response = self._response(discrepancy, state, tasks)
            if isinstance(response, Abandon):
                met.append((discrepancy, ABANDONED, response))
                return ABANDONED
            new_tasks = list(response.tasks)
            if new_tasks != tasks:
                met.append((discrepancy, REPAIRED, response))
                return new_tasks
            met.append((discrepancy, UNCHANGED, response))
            if self.strict:
                event = _event(discrepancy, UNCHANGED, response)
                if event.kept_violation:
                    raise KeptViolationError(
                        f"agent {self.name}: {KEPT_VIOLATION} "
                        f"({event.sentence(self.name, self.domain.format_task)}); "
                        f"strict=True refuses to let it through"
                    )
            answered.add(_key(discrepancy))

    def _record_ignored(self, state: Any, found: Found, met: list[_Met]) -> None:
        """Record every D-discrepancy a policy that heeds no directive walks into.

        The same checks as RepairTasksIfNeeded's (lines 26-31), on s and on a0(s), but
        nothing is answered: the events only make Compliant's violations visible.
        """
        ignored_by = type(self.policy).__name__
        for discrepancy in self._violations(state, found, 1, frozenset()):
            met.append((discrepancy, IGNORED, ignored_by))

    def _discrepancy(
        self, state: Any, found: Found, met: list[_Met],
        answered: set[tuple[str, str, int]], record: bool = True,
    ) -> Discrepancy | None:
        """RepairTasksIfNeeded's checks (lines 26-31): the first D-discrepancy to answer.

        D-discrepancies in ``answered`` (already answered, or overridden, in this trip)
        are passed over; an overridden one is recorded once and added to ``answered``.
        ``record`` becomes the discrepancy's ``recorded``.
        """
        for discrepancy in self._violations(state, found, self.lookahead, answered, record):
            by = self._overridden_by(discrepancy.directive.name, found[3])
            if by is None:
                return discrepancy
            met.append((discrepancy, OVERRIDDEN, by))
            answered.add(_key(discrepancy))
        return None

    def _violations(
        self, state: Any, found: Found, lookahead: int,
        skip: Collection[tuple[str, str, int]], recorded: bool = True,
    ) -> Iterator[Discrepancy]:
        """Every D-discrepancy of ``a0``, in the order RepairTasksIfNeeded checks them.

        Each directive on s (immediate), then on a0(s) (projected), then, ``lookahead``
        actions ahead, on pi_k(s) for k = 2..lookahead, decomposing ahead and executing
        nothing (paper Table 1, row 2). Lazy: the look-ahead decomposes only as far as the
        caller reads. Keys in ``skip`` (:func:`_key`) are not checked. ``recorded`` is
        each discrepancy's (:class:`~rhtn.rebel.directives.Discrepancy`).
        """
        action = found[0]
        assert action is not None  # decide() returns IDLE before checking when there is none
        directives = self.domain.directives
        for kind, checked in ((IMMEDIATE, state), (PROJECTED, found[1])):
            for directive in directives:
                if (kind, directive.name, 1) in skip:
                    continue
                witness = directive.predicate(checked, self.name)
                if witness:
                    yield Discrepancy(kind, directive, witness, self.name, action,
                                      pending=self._cells, lookahead=self.lookahead,
                                      recorded=recorded)
        projected, cells = found[1], found[2]
        for depth in range(2, lookahead + 1):
            if cells is None:
                return
            # A negative serial keeps these projected nodes apart from the decision's own.
            ahead = seek_first_action(self.domain, projected, cells, serial=-self._serial,
                                      max_expansions=self.max_expansions)
            if ahead is None or ahead.action is None:
                return
            for directive in directives:
                if (PROJECTED, directive.name, depth) in skip:
                    continue
                witness = directive.predicate(ahead.projected, self.name)
                if witness:
                    yield Discrepancy(PROJECTED, directive, witness, self.name, action, depth,
                                      ahead.action, pending=self._cells,
                                      lookahead=self.lookahead, recorded=recorded)
            projected, cells = ahead.projected, ahead.rest

    def _overridden_by(self, directive: str, node: Any) -> str | None:
        """Who overrode ``directive`` for the task being worked on (``node``'s chain), or None.

        The chain is collected only when some override of ``directive`` exists.
        """
        grants = self._overrides.get(directive)
        if not grants:
            return None
        chain = _chain(node)
        current = self.tasks
        for task, by in grants:
            if task is None or task in current or any(task == t for t, _ in chain):
                return by
        return None


Found = tuple[Any, ...]
"""What :func:`~rhtn.htn.planner.first_action` found: ``(action, projected, rest, node,
expansions)``, the fields of :class:`~rhtn.htn.planner.FirstAction` without building one
(the repair path reads it by position)."""

_Met = tuple[Discrepancy, str, Any]
"""A D-discrepancy met in a decision, the agent's response and what answered it, from
which :func:`_event` builds its event only when somebody keeps it."""


def _key(discrepancy: Discrepancy) -> tuple[str, str, int]:
    """What identifies a D-discrepancy within one decision: kind, directive, depth."""
    return discrepancy.kind, discrepancy.directive.name, discrepancy.depth


def _chain(node: Any) -> tuple[tuple[Task, str | None], ...]:
    """The tasks and methods from the top task of this decision down to ``node``."""
    serial = node[3]
    chain = [(node[0], node[1])]
    parent = node[2]
    while parent is not None and parent[3] == serial:
        chain.append((parent[0], parent[1]))
        parent = parent[2]
    chain.reverse()
    return tuple(chain)


def _event(discrepancy: Discrepancy, response: str, answer: Any) -> DirectiveEvent:
    """The event of a D-discrepancy met, with its violation's phrase.

    ``answer`` is the policy's :class:`~rhtn.rebel.repairs.Repair` (repaired,
    unchanged) or :class:`~rhtn.rebel.repairs.Abandon` (abandoned), who overrode the
    directive (overridden), or the name of the policy that ignored it (ignored).
    """
    details: dict[str, Any]
    if response == REPAIRED:
        details = {"replacement": answer.replacement, "alternatives": answer.alternatives,
                   "note": answer.note, "tasks": tuple(answer.tasks)}
    elif response == ABANDONED:
        details = {"note": answer.note, "alternatives": answer.alternatives,
                   "stop": answer.stop}
    elif response == UNCHANGED:
        details = {"note": answer.note}
    elif response == OVERRIDDEN:
        details = {"overridden_by": answer}
    else:
        details = {"note": answer}
    return DirectiveEvent(
        kind=discrepancy.kind,
        directive=discrepancy.directive.name,
        witness=discrepancy.witness,
        violation=discrepancy.violation(),
        action=discrepancy.action,
        response=response,
        depth=discrepancy.depth,
        trigger=discrepancy.trigger,
        **details,
    )


def _events(met: list[_Met], record: bool) -> tuple[DirectiveEvent, ...]:
    """The events of the D-discrepancies ``met``, when the caller keeps them (``record``).

    Otherwise only a last abandonment that stops the agent (boxed in) is built, as the
    one event: its ``stop`` is all :meth:`Agent.decide_action` reads.
    """
    if record:
        return tuple([_event(*m) for m in met])
    if met:
        discrepancy, response, answer = met[-1]
        if response == ABANDONED and answer.stop:
            return (_event(discrepancy, response, answer),)
    return ()
