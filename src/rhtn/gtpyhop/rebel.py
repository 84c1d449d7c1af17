"""Directives and R-HTN agents on GTPyhop domains.

A GTPyhop domain gets the rebel parts of the paper on top, without changing a line of
it: :func:`declare_directive` adds a directive (a predicate on states that must never
become true), :func:`declare_repairs` the two repair procedures of Algorithm 1
(``repairTaskListState``, line 28, and ``repairTaskListEffect``, line 31), and
:func:`rebel_lookahead` lets an R-HTN agent act through the domain's commands the way
``run_lazy_lookahead`` does: at each step it decomposes its todo list up to the first
action ``a0``, checks every directive on the current state and then on ``a0(s)``, and
either executes ``c_a0`` in the world or (Nonadaptive) abandons, or (Adaptive) repairs
its todo list and decides again.

>>> import rhtn.gtpyhop as gtpyhop
>>> from rhtn import Nonadaptive
>>> d = gtpyhop.Domain("corridor")
>>> def step(s, d):
...     s.at['robot'] += d
...     return s
>>> _ = gtpyhop.declare_actions(step)
>>> def go(s, a, x):
...     return [('step', 1 if x > s.at[a] else -1), ('at', a, x)]
>>> _ = gtpyhop.declare_unigoal_methods('at', go)
>>> _ = gtpyhop.declare_directive('no_pit', lambda s: s.at['robot'] == 3,
...                               description='never enter the pit at 3')
>>> run = gtpyhop.rebel_lookahead(gtpyhop.State('s', at={'robot': 0}),
...                               [('at', 'robot', 5)], policy=Nonadaptive())
>>> run.status, run.state.at, run.actions
('abandoned', {'robot': 2}, [('step', 1), ('step', 1)])
"""

from __future__ import annotations

import inspect
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from rhtn.errors import DomainError
from rhtn.gtpyhop.adapter import format_item, from_tasks, to_tasks
from rhtn.gtpyhop.api import Domain, _require_domain
from rhtn.gtpyhop.commands import execute_command
from rhtn.htn.tasks import Task, format_task
from rhtn.rebel.agent import Agent
from rhtn.rebel.decision import ABANDONED as DECIDED_ABANDON
from rhtn.rebel.decision import FAILED as DECIDED_FAIL
from rhtn.rebel.decision import IDLE, Decision
from rhtn.rebel.directives import Directive
from rhtn.rebel.policies import Policy
from rhtn.rebel.trace import TraceWriter

ACHIEVED = "achieved"
"""The todo list needs nothing more."""
ABANDONED = DECIDED_ABANDON
"""The agent gave up its todo list after a D-discrepancy."""
FAILED = "failed"
"""No decomposition of the todo list led to an applicable action."""
GAVE_UP = "gave_up"
"""Commands failed ``max_tries`` times."""
OUT_OF_STEPS = "out_of_steps"
"""``max_steps`` actions were executed and the todo list still needs more."""


def declare_directive(
    name: str,
    predicate: Callable[..., Any],
    *,
    description: str = "",
    priority: int = 0,
    explain: Callable[[Any, bool], str] | None = None,
    domain: Domain | None = None,
) -> Directive:
    """Add a directive to ``domain`` (by default the current one) and return it.

    ``predicate(state)`` or ``predicate(state, agent)`` returns something falsy when
    the state is fine, and ``True`` or a witness (which red zone, which monster) when
    it violates the directive. Directives are checked in declaration order, higher
    ``priority`` first. ``explain(witness, projected)`` phrases a violation for the
    decisions' sentences.
    """
    domain = _require_domain(domain, "declare_directive")
    if any(d.name == name for d in domain._directives):
        raise DomainError(f"domain {domain.__name__!r} already has a directive {name!r}")
    directive = Directive(name, _two_argument(predicate), description, priority, explain)
    domain._directives.append(directive)
    return directive


def declare_repairs(
    *,
    repair_state: Callable[..., Any] | None = None,
    repair_effect: Callable[..., Any] | None = None,
    domain: Domain | None = None,
) -> None:
    """Set the repair procedures an Adaptive agent uses (Algorithm 1, lines 28 and 31).

    Each is ``fn(discrepancy, state, todo_list)``: the D-discrepancy (its
    ``directive``, ``witness`` and the action ``a0`` it concerns), the current state
    (do not mutate it) and the todo list ``[a0, t1, ..., tn]`` in GTPyhop's form
    (multigoals as Multigoal objects). It returns the new todo list, an
    :class:`rhtn.Repair` (with the replacement and the alternatives considered, for
    explanations), or None / an :class:`rhtn.Abandon` when there is no alternative.
    """
    domain = _require_domain(domain, "declare_repairs")
    if repair_state is not None:
        domain._repair_state = repair_state
    if repair_effect is not None:
        domain._repair_effect = repair_effect


class LookaheadAgent(Agent):
    """An R-HTN :class:`rhtn.Agent` whose tasks are GTPyhop todo items.

    It plans in the GTPyhop domain compiled for acting: a goal that its method's
    actions did not achieve in the world is posted again instead of raising (the world
    need not do what the model says). Declarations made after the agent was created are
    not seen by it.
    """

    def __init__(
        self,
        domain: Domain,
        policy: Policy | None = None,
        *,
        name: Any = None,
        todo_list: Sequence[Any] = (),
        max_repairs: int = 100,
        max_expansions: int | None = None,
    ) -> None:
        self.gtpyhop_domain = domain
        super().__init__(domain.compiled(online=True), policy, name=name, tasks=todo_list,
                         max_repairs=max_repairs, max_expansions=max_expansions)

    def assign(self, tasks: Sequence[Any]) -> None:
        """Give the agent a new todo list (tasks, actions, unigoals, multigoals)."""
        super().assign(to_tasks(tasks, f"the todo list assigned to agent {self.name}"))

    @property
    def todo_list(self) -> list[Any]:
        """The agent's current todo list, in GTPyhop's form."""
        return from_tasks(self.tasks)


def rebel_agent(
    todo_list: Sequence[Any] = (),
    policy: Policy | None = None,
    *,
    name: Any = None,
    domain: Domain | None = None,
    max_repairs: int = 100,
    max_expansions: int | None = None,
) -> LookaheadAgent:
    """An R-HTN agent for ``todo_list`` on ``domain`` (default: the current domain).

    Call ``agent.decide(state, tick)`` for each decision; execute the action it returns
    (e.g. with :func:`rhtn.gtpyhop.commands.execute_command`) and pass the observed
    state to the next call. ``policy`` defaults to :class:`rhtn.Adaptive`.
    """
    return LookaheadAgent(_require_domain(domain, "rebel_agent"), policy, name=name,
                          todo_list=todo_list, max_repairs=max_repairs,
                          max_expansions=max_expansions)


@dataclass(frozen=True, slots=True)
class LookaheadRun:
    """What an R-HTN agent did on a GTPyhop domain, and why.

    Attributes:
        state: the final state.
        decisions: every decision, in order (their sentences explain the run).
        status: :data:`ACHIEVED`, :data:`ABANDONED`, :data:`FAILED`, :data:`GAVE_UP`
            or :data:`OUT_OF_STEPS`.
        tries: how many times the agent (re)started on the todo list.
        failed_commands: ``(tick, action)`` for each command that failed in the world.
    """

    state: Any
    decisions: tuple[Decision, ...]
    status: str
    tries: int
    failed_commands: tuple[tuple[int, Task], ...] = ()

    @property
    def actions(self) -> list[Task]:
        """The actions whose commands succeeded, in execution order."""
        failed = {tick for tick, _ in self.failed_commands}
        return [d.action for d in self.decisions
                if d.action is not None and d.tick not in failed]

    def explain(self) -> str:
        """One line per decision, in the paper's words."""
        return "\n".join(d.sentence(format_item) for d in self.decisions)


def rebel_lookahead(
    state: Any,
    todo_list: Sequence[Any],
    *,
    policy: Policy | None = None,
    max_tries: int = 10,
    max_steps: int = 10_000,
    name: Any = None,
    domain: Domain | None = None,
    dynamics: Callable[[Any], Any] | None = None,
    trace: TraceWriter | None = None,
    max_expansions: int | None = None,
) -> LookaheadRun:
    """Let an R-HTN agent achieve ``todo_list`` by acting through the domain's commands.

    Each step is one :meth:`rhtn.Agent.decide` (Algorithm 1 up to line 14); the chosen
    action's command ``c_a0`` then runs on a copy of the state, and what it returns is
    the observed state, passed through ``dynamics(state) -> state`` if given (the world
    moving on its own: a red zone drifting). A command that fails sends the agent back
    to the whole todo list from the state it is in, as GTPyhop's lazy lookahead
    re-plans, at most ``max_tries`` times in all. Decisions go to ``trace`` if given.
    """
    domain = _require_domain(domain, "rebel_lookahead")
    agent = LookaheadAgent(domain, policy, name=name, todo_list=todo_list,
                           max_expansions=max_expansions)
    decisions: list[Decision] = []
    failed: list[tuple[int, Task]] = []
    # Multigoals read as their names in the trace unless the writer has its own format.
    fmt = trace.fmt if trace is not None and trace.fmt is not format_task else format_item
    tries = 1
    status = OUT_OF_STEPS
    for tick in range(max_steps):
        decision = agent.decide(state, tick)
        decisions.append(decision)
        if trace is not None:
            trace.write_record(decision.to_dict(fmt))
        if decision.status in _ENDINGS:
            status = _ENDINGS[decision.status]
            break
        action: Task = decision.action  # type: ignore[assignment]
        new_state = execute_command(domain, state, action)
        if new_state is None:
            failed.append((tick, action))
            if tries == max_tries:
                status = GAVE_UP
                break
            tries += 1
            agent.assign(todo_list)
            continue
        state = new_state if dynamics is None else dynamics(new_state)
    return LookaheadRun(state, tuple(decisions), status, tries, tuple(failed))


_ENDINGS = {IDLE: ACHIEVED, DECIDED_ABANDON: ABANDONED, DECIDED_FAIL: FAILED}


def _two_argument(predicate: Callable[..., Any]) -> Callable[[Any, Any], Any]:
    """Let a directive be written ``fn(state)``; rhtn calls ``fn(state, agent)``."""
    if not callable(predicate):
        raise DomainError(f"a directive is a predicate on states, not {predicate!r}")
    try:
        params = inspect.signature(predicate).parameters.values()
    except (TypeError, ValueError):
        return predicate
    positional = [p for p in params if p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD)]
    if any(p.kind == p.VAR_POSITIONAL for p in params) or len(positional) >= 2:
        return predicate

    def on_state(state: Any, agent: Any) -> Any:
        return predicate(state)

    on_state.__name__ = getattr(predicate, "__name__", "directive")
    return on_state
