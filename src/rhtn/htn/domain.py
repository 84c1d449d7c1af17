"""The HTN domain: actions (primitive tasks), methods (compound tasks), directives and repairs.

A domain is an explicit object; nothing is registered globally, so two domains never
interfere, whichever threads plan in them.

>>> d = Domain("counter")
>>> @d.action
... def inc(state, by):
...     return state + by
>>> @d.method("count_to")
... def step(state, goal):
...     return [("inc", 1), ("count_to", goal)] if state < goal else None
>>> @d.method("count_to")
... def done(state, goal):
...     return [] if state == goal else None
>>> d.methods_for("count_to")[0].name
'step'
"""

from __future__ import annotations

import copy
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, overload

from rhtn.errors import DomainError
from rhtn.htn.directives import Directive
from rhtn.htn.tasks import Task, TaskFormatter, format_task

ActionFn = Callable[..., Any]
MethodFn = Callable[..., Any]


@dataclass(frozen=True, slots=True)
class Method:
    """One way to decompose a compound task: ``fn(state, *args)``.

    ``fn`` returns a list of subtasks (one decomposition), None when it does not apply, or
    an iterator of subtask lists (a generator, say): several decompositions, which the
    planner pulls one at a time, the next only when backtracking needs it.
    """

    task: str
    name: str
    fn: MethodFn


class Domain:
    """An HTN planning model: actions, methods in declaration order, and the rebel parts.

    Args:
        name: the domain's name, used in error messages.
        task_formatter: renders a task for explanations; defaults to ``name(args)``.

    Actions are registered with :meth:`action`, methods with :meth:`method`; directives
    with :meth:`directive` and the repair procedures of Algorithm 1 (lines 28 and 31)
    with :meth:`repair_state` and :meth:`repair_effect`.
    """

    def __init__(self, name: str, *, task_formatter: TaskFormatter | None = None) -> None:
        if not isinstance(name, str) or not name:
            raise DomainError(f"a domain's name must be a non-empty string, not {name!r}")
        self.name = name
        self.actions: dict[str, ActionFn] = {}
        self.methods: dict[str, tuple[Method, ...]] = {}
        self.directives: list[Directive] = []
        self.repair_state_fn: Callable[..., Any] | None = None
        self.repair_effect_fn: Callable[..., Any] | None = None
        self.format_task: TaskFormatter = task_formatter or format_task
        # Recursive tasks the planner does not decompose again on their own branch in an
        # equal state (see rhtn.htn.planner.find_plan); empty: no such pruning.
        self.revisit_tasks: frozenset[str] = frozenset()
        # Also prune such a task where the search already met the same task-list cell in
        # an equal state, on any branch (see find_plan).
        self.remember_visits: bool = False
        # Also prune such a task where its search from an equal state failed before, never
        # getting past the task, under guarded ancestors that are on the branch again (the
        # failure memo, see find_plan).
        self.remember_failures: bool = False

    def copy(self) -> Domain:
        """A copy to extend on its own: the same action, method and repair functions, the
        same Directive objects, in containers of its own (adding to one leaves the other)."""
        twin = copy.copy(self)
        twin.actions = dict(self.actions)
        twin.methods = dict(self.methods)
        twin.directives = list(self.directives)
        return twin

    def __repr__(self) -> str:
        return (
            f"Domain({self.name!r}: {len(self.actions)} actions, "
            f"{sum(map(len, self.methods.values()))} methods, {len(self.directives)} directives)"
        )

    # -- actions -----------------------------------------------------------------------

    @overload
    def action(self, fn: ActionFn, /) -> ActionFn: ...
    @overload
    def action(self, name: str | None = None, /) -> Callable[[ActionFn], ActionFn]: ...

    def action(self, arg: ActionFn | str | None = None, /) -> Any:
        """Register an action ``fn(state, *args) -> new state | None`` under its name.

        Use as ``@d.action`` (the function's name) or ``@d.action("move-up")``.
        """
        if callable(arg):
            self.add_action(arg)
            return arg

        def register(fn: ActionFn) -> ActionFn:
            self.add_action(fn, name=arg)
            return fn

        return register

    def add_action(self, fn: ActionFn, name: str | None = None) -> None:
        """Register ``fn`` as the action ``name`` (default: the function's name).

        Raises :class:`~rhtn.errors.DomainError` for an ``fn`` that is not callable, a
        name already given to an action or a compound task.
        """
        _check_callable(fn, "action", name)
        name = _checked_name(name if name is not None else fn.__name__, "action")
        if name in self.actions:
            raise DomainError(f"domain {self.name!r} already has an action {name!r}")
        if name in self.methods:
            raise DomainError(
                f"domain {self.name!r}: {name!r} is already a compound task; it cannot also be "
                f"an action"
            )
        self.actions[name] = fn

    # -- methods -----------------------------------------------------------------------

    def method(self, task: str, name: str | None = None) -> Callable[[MethodFn], MethodFn]:
        """Register a method for ``task``: ``fn(state, *args) -> list of tasks | None``.

        Methods of one task are tried in the order they are registered. A method may
        also return an iterator of task lists (e.g. be a generator) to offer several
        decompositions; they are tried lazily, in the order yielded, before the next
        method:

        >>> d = Domain("pick")
        >>> d.add_action(lambda s, x: s + [x], name="take")
        >>> @d.method("pick_even")
        ... def each(state, items):
        ...     for x in items:
        ...         yield [("take", x)]
        >>> from rhtn.htn.planner import find_plan
        >>> d.add_method("check", lambda s: [] if s[-1] % 2 == 0 else None)
        >>> find_plan(d, [], [("pick_even", (1, 3, 4, 6)), ("check",)])
        [('take', 4)]
        """

        def register(fn: MethodFn) -> MethodFn:
            self.add_method(task, fn, name=name)
            return fn

        return register

    def add_method(self, task: str, fn: MethodFn, name: str | None = None) -> None:
        """Append ``fn`` to the methods of ``task`` (it is tried after those already there).

        Raises :class:`~rhtn.errors.DomainError` for an ``fn`` that is not callable or a
        ``task`` that is already an action.
        """
        task = _checked_name(task, "task")
        _check_callable(fn, f"method of {task!r}", name)
        if task in self.actions:
            raise DomainError(
                f"domain {self.name!r}: {task!r} is already an action; it cannot also have methods"
            )
        method = Method(task, _checked_name(name or fn.__name__, "method"), fn)
        self.methods[task] = (*self.methods.get(task, ()), method)

    def methods_for(self, task: str) -> Sequence[Method]:
        """The methods of ``task`` in the order they are tried (empty if none)."""
        return self.methods.get(task, ())

    def is_action(self, name: str) -> bool:
        """True when ``name`` is a primitive task (an action) of this domain."""
        return name in self.actions

    def declares(self, name: str) -> bool:
        """True when ``name`` is an action or a compound task of this domain."""
        return name in self.actions or name in self.methods

    def apply(self, state: Any, action: Task) -> Any:
        """Project ``action`` on ``state`` (``a(s)`` in the paper): the new state or None."""
        fn = self.actions.get(action[0])
        if fn is None:
            raise DomainError(f"domain {self.name!r} has no action {action[0]!r}")
        return fn(state, *action[1:])

    # -- rebel parts: directives and repairs --------------------------------------------

    def directive(
        self,
        name: str,
        *,
        description: str = "",
        priority: int = 0,
        explain: Callable[[Any, bool], str] | None = None,
        hard: bool = True,
    ) -> Callable[[Callable[..., Any]], Callable[..., Any]]:
        """Register a directive: a predicate ``fn(state, agent)`` true (or a witness) on violation.

        The predicate returns something falsy when the state is fine, and ``True`` or a
        witness (say, the number of the red zone entered) when it is a D-discrepancy.
        Directives are checked in declaration order, higher ``priority`` first; the first
        violated one wins. ``explain(witness, projected)`` phrases a violation for the
        decision's sentence, e.g. ``"it would enter red zone 7"``. A soft directive
        (``hard=False``) may be broken when every alternative breaks some directive.
        """
        def register(fn: Callable[..., Any]) -> Callable[..., Any]:
            self.add_directive(Directive(name, fn, description, priority, explain, hard))
            return fn

        return register

    def add_directive(self, directive: Directive) -> None:
        """Add a :class:`~rhtn.htn.directives.Directive` object to this domain."""
        if any(d.name == directive.name for d in self.directives):
            raise DomainError(f"domain {self.name!r} already has a directive {directive.name!r}")
        self.directives.append(directive)
        # Stable sort: equal priorities keep declaration order (docs/worlds.md).
        self.directives.sort(key=lambda d: -d.priority)

    def repair_state(self, fn: Callable[..., Any]) -> Callable[..., Any]:
        """Register ``repairTaskListState`` (Algorithm 1, line 28).

        ``fn(discrepancy, state, tasks)`` gets the immediate D-discrepancy, the current
        state and the task list ``(a0, t1, ..., tn)``, and returns a new task list, a
        :class:`~rhtn.rebel.policies.Repair`, or None when there is no alternative.
        """
        self.repair_state_fn = fn
        return fn

    def repair_effect(self, fn: Callable[..., Any]) -> Callable[..., Any]:
        """Register ``repairTaskListEffect`` (Algorithm 1, line 31); same contract as above.

        The discrepancy passed in carries ``a0`` as ``discrepancy.action``.
        """
        self.repair_effect_fn = fn
        return fn


def _check_callable(fn: object, what: str, name: str | None) -> None:
    if not callable(fn):
        label = f" {name!r}" if name is not None else ""
        raise DomainError(f"the {what}{label} must be a function, not {fn!r}")


def _checked_name(name: object, what: str) -> str:
    if not isinstance(name, str) or not name:
        raise DomainError(f"an {what}'s name must be a non-empty string, not {name!r}")
    return name
