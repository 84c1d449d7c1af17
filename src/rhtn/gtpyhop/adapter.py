"""Turn a GTPyhop domain into an rhtn :class:`~rhtn.htn.domain.Domain` that rhtn's search plans.

The mapping, item by item (GTPyhop looks a name up as an action, then a task, then a
unigoal; the same precedence decides here which declaration a name stands for):

- an **action** ``fn(state, *args)`` becomes an rhtn action that calls ``fn`` on a
  copy of the state (:func:`~rhtn.gtpyhop.states.copy_state`), GTPyhop's contract:
  actions mutate what they are given;
- a **task**'s methods become rhtn methods of the same task, in declaration order;
  what they return is normalised (multigoals wrapped, lists made tuples);
- a **unigoal** ``(var, arg, value)`` is the rhtn compound task ``var`` with arguments
  ``(arg, value)``. Its first method succeeds with ``[]`` when the goal already holds
  (GTPyhop then tries no method); each declared unigoal method follows, applicable only
  when the goal does not hold, its subgoals followed by the verification task
  ``('_verify_g', method, var, arg, value)``;
- a **multigoal** object ``g`` in a todo list is the rhtn task ``('_multigoal', g)``;
  its methods are the declared multigoal methods, each followed by
  ``('_verify_mg', method, g)``.

A goal method whose subgoals end with its own goal (``[step, goal]``, the usual way to
recurse; ``m_split_multigoal`` too) gets no verification task of its own: the goal's
next refinement ends with one right where it would be, so GTPyhop's check would be
redundant, and leaving it out keeps the todo list from growing a task per step.

Offline, a verification that fails raises :class:`~rhtn.gtpyhop.goals.GoalNotAchieved`
(GTPyhop's behaviour: the method is wrong). Online (``online=True``, for R-HTN agents
acting in a world that may not do what the model says) it posts the goal again, so the
agent keeps working on it from the state it observes.

Nothing here searches: rhtn's core loop does, with full backtracking, and an action
that leaves the state unchanged stays in the plan (GTPyhop 1.0).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from typing import Any

from rhtn.errors import DomainError
from rhtn.gtpyhop.goals import (
    check_multigoal,
    check_unigoal,
    missing_variable,
    multigoal_holds,
    unigoal_satisfied,
)
from rhtn.gtpyhop.states import copy_state
from rhtn.htn.domain import Domain as RhtnDomain
from rhtn.htn.tasks import Task, format_task
from rhtn.rebel.repairs import Repair

MULTIGOAL = "_multigoal"
"""The rhtn task name under which a multigoal object is planned: ``('_multigoal', g)``."""
VERIFY_GOAL = "_verify_g"
"""GTPyhop's unigoal verification task."""
VERIFY_MULTIGOAL = "_verify_mg"
"""GTPyhop's multigoal verification task."""
RESERVED = frozenset({MULTIGOAL, VERIFY_GOAL, VERIFY_MULTIGOAL})
"""Task names the adapter uses itself; a domain may not declare them."""


def is_multigoal(item: object) -> bool:
    """True for a multigoal: GTPyhop goes by the class name, so any ``Multigoal`` counts."""
    return type(item).__name__ == "Multigoal"


def to_tasks(items: Iterable[Any], where: str) -> list[Task]:
    """GTPyhop todo items as rhtn tasks: multigoals wrapped, lists made tuples.

    Raises :class:`DomainError` naming ``where`` for an item that is neither.
    """
    if type(items) is list:
        for item in items:
            if type(item) is not tuple or not item:
                break
        else:
            return items[:]  # the usual todo list, tuples only: nothing to convert
    if isinstance(items, str | bytes) or not isinstance(items, Iterable):
        raise DomainError(f"{where} must be a list of tasks and goals, not {items!r}")
    out: list[Task] = []
    for item in items:
        if type(item) is tuple and item:
            out.append(item)
        elif is_multigoal(item):
            out.append((MULTIGOAL, item))
        elif isinstance(item, tuple | list) and item:
            out.append(tuple(item))
        else:
            raise DomainError(
                f"{where} holds {item!r}, which is not an action, task, unigoal or "
                f"multigoal: GTPyhop todo items are non-empty tuples such as "
                f"('travel', 'alice', 'park') or ('loc', 'alice', 'park'), or Multigoals"
            )
    return out


def from_tasks(tasks: Iterable[Task]) -> list[Any]:
    """rhtn tasks back in GTPyhop's form: ``('_multigoal', g)`` becomes ``g`` again."""
    return [task[1] if task[0] == MULTIGOAL else task for task in tasks]


def format_item(task: Task) -> str:
    """Render a task for explanations: multigoals by name, everything else as rhtn does."""
    name = task[0]
    if name == MULTIGOAL:
        return str(task[1])
    if name == VERIFY_MULTIGOAL:
        return f"verify({task[1]}: {task[2]})"
    if name == VERIFY_GOAL:
        return f"verify({task[1]}: {task[2]}[{task[3]}] = {task[4]})"
    return format_task(task)


def signature(gdomain: Any) -> tuple[Any, ...]:
    """Everything a compiled domain depends on, to tell when a cached one is stale.

    Functions compare by identity, so building and comparing this is cheap.
    """
    tasks, unigoals = gdomain._task_method_dict, gdomain._unigoal_method_dict
    return (
        tuple(gdomain._action_dict.items()),
        tuple(tasks), tuple(map(tuple, tasks.values())),
        tuple(unigoals), tuple(map(tuple, unigoals.values())),
        tuple(gdomain._multigoal_method_list),
        tuple(gdomain._directives),
        gdomain._repair_state,
        gdomain._repair_effect,
    )


def compile_domain(
    gdomain: Any, *, verify_goals: bool = True, online: bool = False, echo: bool = False
) -> RhtnDomain:
    """The rhtn domain that plans exactly what ``gdomain`` (a GTPyhop-style domain) means.

    Args:
        gdomain: an object with GTPyhop's ``_action_dict``, ``_task_method_dict``,
            ``_unigoal_method_dict`` and ``_multigoal_method_list`` (and rhtn's
            ``_directives``, ``_repair_state``, ``_repair_effect``).
        verify_goals: insert GTPyhop's verification tasks after goal methods.
        online: a failed verification posts the goal again instead of raising.
        echo: print every action application and method attempt (verbose level 3).
    """
    name = str(getattr(gdomain, "__name__", "") or "gtpyhop domain")
    domain = RhtnDomain(name, task_formatter=format_item)
    for task in RESERVED:
        if task in gdomain._action_dict or task in gdomain._task_method_dict or (
            task in gdomain._unigoal_method_dict
        ):
            raise DomainError(
                f"domain {name!r} declares {task!r}, a name rhtn.gtpyhop reserves for its "
                f"own goal tasks; rename it"
            )

    for action_name, fn in gdomain._action_dict.items():
        run = _action(fn)
        domain.add_action(_echo_action(run, action_name) if echo else run, name=action_name)

    for task_name, methods in gdomain._task_method_dict.items():
        if task_name in domain.actions:
            continue  # GTPyhop looks a name up as an action first: the task is unreachable
        _add_methods(domain, task_name, [_task_method(m, task_name) for m in methods], echo)

    for var, methods in gdomain._unigoal_method_dict.items():
        if domain.declares(var):
            continue  # shadowed by an action or a task of that name, as in GTPyhop
        refiners = [_already_achieved(var)]
        refiners += [_unigoal_method(m, var, verify_goals) for m in methods]
        _add_methods(domain, var, refiners, echo)

    refiners = [_multigoal_method(m, verify_goals) for m in gdomain._multigoal_method_list]
    _add_methods(domain, MULTIGOAL, refiners, echo)
    verify_g, verify_mg = (
        (_reachieve_unigoal, _reachieve_multigoal) if online else (check_unigoal, check_multigoal)
    )
    domain.add_method(VERIFY_GOAL, verify_g, name="verify_unigoal")
    domain.add_method(VERIFY_MULTIGOAL, verify_mg, name="verify_multigoal")

    for directive in gdomain._directives:
        domain.add_directive(directive)
    if gdomain._repair_state is not None:
        domain.repair_state(_repair(gdomain._repair_state, "repair_state"))
    if gdomain._repair_effect is not None:
        domain.repair_effect(_repair(gdomain._repair_effect, "repair_effect"))
    return domain


# -- the wrappers ---------------------------------------------------------------------


def _action(fn: Callable[..., Any]) -> Callable[..., Any]:
    def apply(state: Any, *args: Any) -> Any:
        return fn(copy_state(state), *args)

    apply.__name__ = getattr(fn, "__name__", "action")
    return apply


def _task_method(fn: Callable[..., Any], task: str) -> Callable[..., Any]:
    def refine(state: Any, *args: Any) -> list[Task] | None:
        subtasks = fn(state, *args)
        if subtasks is None or subtasks is False:
            return None
        return normalised(subtasks, fn, task)

    refine.__name__ = getattr(fn, "__name__", "method")
    return refine


def _already_achieved(var: str) -> Callable[..., Any]:
    def already_achieved(state: Any, arg: Any, value: Any) -> list[Task] | None:
        try:  # unigoal_satisfied, inline: every unigoal starts here
            holds = state.__dict__[var].get(arg) == value
        except (KeyError, AttributeError):
            raise missing_variable(state, var, arg, value) from None
        return [] if holds else None

    return already_achieved


def _unigoal_method(fn: Callable[..., Any], var: str, verify: bool) -> Callable[..., Any]:
    method_name = getattr(fn, "__name__", "method")

    def refine(state: Any, arg: Any, value: Any) -> list[Task] | None:
        # A goal that holds is handled by already_achieved alone; the methods are for
        # goals that do not (on backtracking they must not offer alternatives either).
        # already_achieved ran first on this very state, so the variable exists.
        if state.__dict__[var].get(arg) == value:
            return None
        subgoals = fn(state, arg, value)
        if subgoals is None or subgoals is False:
            return None
        subgoals = normalised(subgoals, fn, var)
        if subgoals is None:
            return None
        if verify and not (subgoals and subgoals[-1] == (var, arg, value)):
            return [*subgoals, (VERIFY_GOAL, method_name, var, arg, value)]
        return subgoals

    refine.__name__ = method_name
    return refine


def _multigoal_method(fn: Callable[..., Any], verify: bool) -> Callable[..., Any]:
    method_name = getattr(fn, "__name__", "method")

    def refine(state: Any, multigoal: Any) -> list[Task] | None:
        subgoals = fn(state, multigoal)
        if subgoals is None or subgoals is False:
            return None
        subgoals = normalised(subgoals, fn, "a multigoal")
        if subgoals is None:
            return None
        if verify and not (subgoals and subgoals[-1] == (MULTIGOAL, multigoal)):
            return [*subgoals, (VERIFY_MULTIGOAL, method_name, multigoal)]
        return subgoals

    refine.__name__ = method_name
    return refine


def normalised(result: Any, fn: Callable[..., Any], task: str) -> list[Task] | None:
    """A method's result (not None/False) as a list of rhtn tasks, or None if it does not apply.

    The usual result, a list of tuples, is returned as it is (never mutated).
    """
    if type(result) is list:
        for item in result:
            if type(item) is not tuple:
                return _with_multigoals(result, fn, task)
        return result
    return _unusual(result, fn, task)


def _with_multigoals(result: list[Any], fn: Callable[..., Any], task: str) -> list[Task]:
    """A method's list that holds more than tuples: multigoals wrapped (the usual case,
    ``m_moveblocks``' ``[goal, multigoal]``) inline; anything else through :func:`to_tasks`,
    whose error names the method.
    """
    out: list[Task] = []
    for item in result:
        if type(item) is tuple and item:
            out.append(item)
        elif type(item).__name__ == "Multigoal":  # is_multigoal, inline
            out.append((MULTIGOAL, item))
        else:
            return to_tasks(result, _returned(fn, task))
    return out


def _unusual(result: Any, fn: Callable[..., Any], task: str) -> list[Task] | None:
    """Normalise a method's result that is not a plain list of tuples (GTPyhop's test)."""
    if isinstance(result, list):
        return to_tasks(result, _returned(fn, task))
    if result == False:  # noqa: E712 -- GTPyhop's own test: 0 means "not applicable"
        return None
    raise DomainError(
        f"{_returned(fn, task)} is {result!r}; a GTPyhop method returns a list of tasks "
        f"and goals, or False/None when it does not apply"
    )


def _returned(fn: Callable[..., Any], task: str) -> str:
    return f"what method {getattr(fn, '__name__', fn)!r} returned for {task!r}"


def _reachieve_unigoal(state: Any, method: str, var: str, arg: Any, value: Any) -> list[Task]:
    return [] if unigoal_satisfied(state, var, arg, value) else [(var, arg, value)]


def _reachieve_multigoal(state: Any, method: str, multigoal: Any) -> list[Task]:
    return [] if multigoal_holds(state, multigoal) else [(MULTIGOAL, multigoal)]


def _add_methods(
    domain: RhtnDomain, task: str, refiners: Sequence[Callable[..., Any]], echo: bool
) -> None:
    if not refiners:
        # GTPyhop fails on a task (or multigoal) with no methods instead of calling it
        # undeclared; a method that never applies says the same to rhtn's search.
        refiners = [_no_method]
    for refine in refiners:
        domain.add_method(task, _echo_method(refine, task) if echo else refine,
                          name=refine.__name__)


def _no_method(state: Any, *args: Any) -> None:
    return None


def _repair(fn: Callable[..., Any], where: str) -> Callable[..., Any]:
    """A repair procedure that sees and returns todo lists in GTPyhop's form."""

    def repair(discrepancy: Any, state: Any, tasks: list[Task]) -> Any:
        answer = fn(discrepancy, state, from_tasks(tasks))
        if isinstance(answer, list | tuple):
            return to_tasks(answer, f"the todo list returned by {where}")
        if isinstance(answer, Repair):
            return Repair(
                tuple(to_tasks(answer.tasks, f"the Repair returned by {where}")),
                answer.replacement, answer.alternatives, answer.note,
            )
        return answer

    repair.__name__ = getattr(fn, "__name__", where)
    return repair


def _echo_action(run: Callable[..., Any], name: str) -> Callable[..., Any]:
    def echoed(state: Any, *args: Any) -> Any:
        new_state = run(state, *args)
        ok = new_state is not None and new_state is not False
        print(f"FP> action {(name, *args)}: {'applied' if ok else 'not applicable'}")
        return new_state

    echoed.__name__ = run.__name__
    return echoed


def _echo_method(refine: Callable[..., Any], task: str) -> Callable[..., Any]:
    def echoed(state: Any, *args: Any) -> Any:
        subtasks = refine(state, *args)
        shown = format_item((task, *args))
        if subtasks is None:
            print(f"FP> {shown}: method {refine.__name__} not applicable")
        else:
            print(f"FP> {shown}: method {refine.__name__} gives "
                  f"[{', '.join(map(format_item, subtasks))}]")
        return subtasks

    echoed.__name__ = refine.__name__
    return echoed
