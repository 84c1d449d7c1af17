"""A GTPyhop domain planned by a search loop of its own: rhtn's loop, specialised.

:func:`rhtn.gtpyhop.find_plan` plans here. The loop is rhtn's (:mod:`rhtn.htn.planner`:
no recursion, an immutable linked todo list, a choice point only while a task has
methods left to try), but it reads the GTPyhop domain's own tables instead of the rhtn
domain that :func:`~rhtn.gtpyhop.adapter.compile_domain` builds, so nothing stands
between the loop and the domain's functions: todo items stay in GTPyhop's form
(multigoals are not wrapped), an item is classified by one dict lookup, a unigoal that
holds costs one comparison, and a method is called directly instead of through the
adapter's wrapper.

It plans exactly what the compiled domain plans, with the same budgets: every action
application and every method tried (the adapter's ``already_achieved`` and the
verification tasks included) is one expansion, and the copy of the state that each
action is given is the same :func:`~rhtn.gtpyhop.states.copy_state`.

Anything unusual that ends in an error in the compiled domain (a todo item that is no
task, an undeclared name, a unigoal without exactly two arguments, an action that
returns something other than a state) raises :class:`Unusual`; the caller then plans
the problem again through the compiled domain, which raises that error with its own
message. Methods run by this search before the error was found are therefore run a
second time: this happens only for a malformed domain or todo list.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from typing import Any

from rhtn.errors import BudgetExceeded
from rhtn.gtpyhop.adapter import from_tasks, is_multigoal, normalised
from rhtn.gtpyhop.goals import check_multigoal, check_unigoal, missing_variable
from rhtn.gtpyhop.states import copy_state
from rhtn.htn.tasks import is_task
from rhtn.limits import check_max_expansions, check_time_limit

ACTION, TASK, UNIGOAL, MULTIGOAL, VERIFY_GOAL, VERIFY_MULTIGOAL = range(6)
"""What a todo item is: the codes of :class:`Tables`."""

_VERIFY_G = object()
"""The name of a unigoal verification item: no domain's todo list can hold it."""
_VERIFY_MG = object()
"""The name of a multigoal verification item."""


class Unusual(Exception):
    """The todo list or a method's result is malformed: plan through the compiled domain."""


def _no_method(state: Any, *args: Any) -> None:
    """The one method of a task declared without any: it never applies (as in the adapter)."""
    return None


class Tables:
    """A GTPyhop domain's declarations as the search reads them.

    ``kinds`` maps a todo item's name to ``(code, function or methods)``, with GTPyhop's
    precedence (an action, then a task, then a unigoal); ``multigoal_methods`` are the
    multigoal methods. :meth:`built_from` tells whether they are still the domain's.
    """

    __slots__ = ("_declared", "kinds", "multigoal_methods", "verify")

    def __init__(self, gdomain: Any, verify: bool) -> None:
        kinds: dict[Any, tuple[int, Any]] = {}
        for name, fn in gdomain._action_dict.items():
            kinds[name] = (ACTION, fn)
        for name, methods in gdomain._task_method_dict.items():
            kinds.setdefault(name, (TASK, tuple(methods) or (_no_method,)))
        for var, methods in gdomain._unigoal_method_dict.items():
            kinds.setdefault(var, (UNIGOAL, tuple(methods)))
        kinds[_VERIFY_G] = (VERIFY_GOAL, None)
        kinds[_VERIFY_MG] = (VERIFY_MULTIGOAL, None)
        self.kinds = kinds
        self.multigoal_methods = tuple(gdomain._multigoal_method_list) or (_no_method,)
        self.verify = verify
        # A snapshot of everything a compiled domain depends on (what
        # adapter.signature lists), compared in C by built_from.
        self._declared = (
            dict(gdomain._action_dict),
            {task: list(methods) for task, methods in gdomain._task_method_dict.items()},
            {var: list(methods) for var, methods in gdomain._unigoal_method_dict.items()},
            list(gdomain._multigoal_method_list),
            list(gdomain._directives),
            gdomain._repair_state,
            gdomain._repair_effect,
        )

    def built_from(self, gdomain: Any) -> bool:
        """True while ``gdomain`` declares exactly what these tables were built from.

        Cheaper than building :func:`~rhtn.gtpyhop.adapter.signature` on every call:
        the dicts and lists are compared as they are, functions by identity.
        """
        actions, tasks, unigoals, multigoals, directives, repair_state, repair_effect = (
            self._declared)
        return (
            gdomain._action_dict == actions
            and gdomain._task_method_dict == tasks
            and gdomain._unigoal_method_dict == unigoals
            and gdomain._multigoal_method_list == multigoals
            and gdomain._directives == directives
            and gdomain._repair_state is repair_state
            and gdomain._repair_effect is repair_effect
        )


def plan(
    tables: Tables,
    state: Any,
    todo: list[Any],
    max_expansions: int | None = None,
    time_limit: float | None = None,
) -> list[tuple[Any, ...]] | None:
    """The plan for ``todo`` (GTPyhop's items: tuples and multigoals) from ``state``, or None.

    Raises :class:`Unusual` on a malformed item, :class:`BudgetExceeded` when a budget
    runs out, and whatever the domain's functions raise (verification failures
    included).
    """
    kinds = tables.kinds
    multigoal_methods = tables.multigoal_methods
    verify = tables.verify
    cells = _cells(todo, None)  # first: a malformed todo list is the compiled domain's error
    if max_expansions is not None:
        max_expansions = check_max_expansions(max_expansions)
    if time_limit is not None:
        time_limit = check_time_limit(time_limit)
    budgeted = max_expansions is not None
    limit = max_expansions if max_expansions is not None else sys.maxsize
    started = time.perf_counter() if budgeted or time_limit is not None else 0.0
    deadline = started + time_limit if time_limit is not None else None
    state_type = type(state)
    copy = copy_state
    actions: list[tuple[Any, ...]] = []
    # Choice point: (code, item, rest, state, plan length, next method index, methods).
    choices: list[tuple[Any, ...]] = []
    expansions = 0

    while True:
        if cells is None:
            return actions
        item, rest = cells
        if type(item) is tuple:
            try:
                code, what = kinds[item[0]]
            except (KeyError, TypeError):  # undeclared, or an unhashable name
                raise Unusual from None
            if code == TASK:
                index, methods = 0, what
            elif code == ACTION:
                expansions += 1
                # Every action is given a copy (GTPyhop's contract): the state it mutates
                # is then seen by no method, choice point or caller that saw the old one.
                state = what(copy(state), *item[1:])
                if deadline is not None and time.perf_counter() > deadline:
                    raise _out_of_time(time_limit, expansions, started)
                if state is not None and state is not False:
                    if state is True or (
                        type(state) is not state_type and not isinstance(state, state_type)
                    ):
                        raise Unusual
                    actions.append(item)
                    cells = rest
                    continue
                if not choices:
                    return None
                code, item, rest, state, plan_len, index, methods = choices.pop()
                del actions[plan_len:]
            elif code == UNIGOAL:
                if len(item) != 3:
                    raise Unusual
                expansions += 1  # the adapter's already_achieved
                if expansions > limit:
                    raise _out_of_expansions(limit, started)
                try:  # unigoal_satisfied, inline: every unigoal starts here
                    holds = state.__dict__[item[0]].get(item[1]) == item[2]
                except (KeyError, AttributeError):
                    raise missing_variable(state, *item) from None
                if holds:
                    if budgeted and what:
                        # The compiled domain would try every method on backtracking
                        # (none applies to a goal that holds): each is an expansion.
                        choices.append((UNIGOAL, item, rest, state, len(actions), 0, what))
                    cells = rest
                    continue
                index, methods = 0, what
            elif code == VERIFY_GOAL:
                expansions += 1
                if expansions > limit:
                    raise _out_of_expansions(limit, started)
                try:  # check_unigoal, inline; called only to raise its error
                    verified = state.__dict__[item[2]].get(item[3]) == item[4]
                except (KeyError, AttributeError):
                    verified = False
                if not verified:
                    check_unigoal(state, *item[1:])
                cells = rest
                continue
            else:
                expansions += 1
                if expansions > limit:
                    raise _out_of_expansions(limit, started)
                check_multigoal(state, *item[1:])
                cells = rest
                continue
        else:  # only multigoals get here: _cells lets nothing else through
            code, index, methods = MULTIGOAL, 0, multigoal_methods

        # Try the methods of a task or goal, from ``index`` on; backtrack when none applies.
        while True:
            count = len(methods)
            while index < count:
                expansions += 1
                if expansions > limit:
                    raise _out_of_expansions(limit, started)
                method = methods[index]
                index += 1
                if code == TASK:
                    result = method(state, *item[1:])
                elif code == UNIGOAL:
                    if state.__dict__[item[0]].get(item[1]) == item[2]:
                        # The goal holds (a method made it so, or it held and the search
                        # backtracked into it): as in the adapter, no method applies.
                        result = None
                    else:
                        result = method(state, item[1], item[2])
                else:
                    result = method(state, item)
                if deadline is not None and time.perf_counter() > deadline:
                    raise _out_of_time(time_limit, expansions, started)
                if result is None or result is False:
                    continue
                if type(result) is not list:
                    result = normalised(result, method, _task_of(code, item))
                    if result is None:
                        continue
                    result = from_tasks(result)
                if index < count:
                    choices.append((code, item, rest, state, len(actions), index, methods))
                if code != TASK and verify and not (result and result[-1] == item):
                    tail = _verification(code, method, item, rest)
                else:
                    tail = rest
                # _cells, inline for the usual result (tasks, and multigoals by name).
                cells = tail
                for sub in reversed(result):
                    if (type(sub) is tuple and sub and type(sub[0]) is str) or (
                        type(sub).__name__ == "Multigoal"
                    ):
                        cells = (sub, cells)
                    else:
                        # Something else (a list, say): normalised as the adapter does;
                        # the verification is decided again on the normalised items.
                        result = _normal_items(result, method, code, item)
                        if code != TASK and verify and not (result and result[-1] == item):
                            tail = _verification(code, method, item, rest)
                        else:
                            tail = rest
                        cells = _cells(result, tail)
                        break
                break
            else:
                if not choices:
                    return None
                code, item, rest, state, plan_len, index, methods = choices.pop()
                del actions[plan_len:]
                continue
            break


def _verification(code: int, method: Callable[..., Any], item: Any, rest: Any) -> Any:
    """``rest`` with the check that ``method`` achieved goal ``item`` in front (GTPyhop's)."""
    name = getattr(method, "__name__", "method")
    if code == UNIGOAL:
        return ((_VERIFY_G, name, *item), rest)
    return ((_VERIFY_MG, name, item), rest)


def _cells(items: list[Any], rest: Any) -> Any:
    """``items`` (GTPyhop's todo items) linked in front of ``rest``, each one checked.

    Raises :class:`Unusual` for an item that is neither a task nor a multigoal, where
    the compiled domain raises an error.
    """
    cells = rest
    for sub in reversed(items):
        if type(sub) is tuple:
            if not sub or type(sub[0]) is not str:
                raise Unusual
        elif not is_multigoal(sub):
            raise Unusual
        cells = (sub, cells)
    return cells


def _normal_items(
    result: list[Any], method: Callable[..., Any], code: int, item: Any
) -> list[Any]:
    """A method's list holding more than tasks and multigoals, normalised as the adapter
    does (lists made tuples; its errors raised), in GTPyhop's form; :class:`Unusual`
    when an item still is no task, which the compiled domain's planner refuses."""
    tasks = normalised(result, method, _task_of(code, item))
    if tasks is None or not all(map(is_task, tasks)):
        raise Unusual
    return from_tasks(tasks)


def _task_of(code: int, item: Any) -> str:
    """What the adapter names the task of a method in its error messages."""
    if code == MULTIGOAL:
        return "a multigoal"
    return str(item[0])


def _out_of_expansions(limit: int, started: float) -> BudgetExceeded:
    return BudgetExceeded("max_expansions", limit, limit, time.perf_counter() - started)


def _out_of_time(time_limit: float | None, expansions: int, started: float) -> BudgetExceeded:
    assert time_limit is not None  # a deadline is set only from a time_limit
    return BudgetExceeded("time_limit", time_limit, expansions, time.perf_counter() - started)
