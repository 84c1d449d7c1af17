"""GTPyhop's goal semantics: unigoals ``(var, arg, value)``, multigoals, and their checks.

A unigoal ``('loc', 'alice', 'park')`` asks for ``state.loc['alice'] == 'park'``; a
:class:`~rhtn.gtpyhop.states.Multigoal` asks for several such bindings at once. The
adapter turns both into rhtn compound tasks; this module holds what those tasks test.
"""

from __future__ import annotations

from typing import Any

from rhtn.errors import RhtnError


class GoalNotAchieved(RhtnError):
    """A goal method's subgoals were planned but the goal is still false (verification).

    GTPyhop raises when a unigoal or multigoal method does not achieve what it was
    chosen for: the method is wrong, and backtracking would only hide it.
    """


def unigoal_satisfied(state: Any, var: str, arg: Any, value: Any) -> bool:
    """True when ``state.<var>[arg] == value``; a readable error if ``var`` is missing."""
    try:
        return state.__dict__[var].get(arg) == value
    except (KeyError, AttributeError):
        raise missing_variable(state, var, arg, value) from None


def multigoal_holds(state: Any, multigoal: Any) -> bool:
    """True when every binding of ``multigoal`` holds in ``state`` (checked in C, per variable)."""
    variables = state.__dict__
    for var, wanted in multigoal.__dict__.items():
        if var == "__name__":
            continue
        bindings = variables.get(var)
        if type(bindings) is dict:
            # dict_items <= dict_items: every (arg, value) wanted is bound, compared in C.
            if not wanted.items() <= bindings.items():
                return False
        elif goals_not_achieved(state, _only(multigoal, var)):
            return False
    return True


def goals_not_achieved(state: Any, multigoal: Any) -> dict[str, dict[Any, Any]]:
    """The bindings of ``multigoal`` that are false in ``state``: ``{var: {arg: value}}``."""
    missing: dict[str, dict[Any, Any]] = {}
    variables = state.__dict__
    for var, wanted in multigoal.__dict__.items():
        if var == "__name__":
            continue
        bindings = variables.get(var)
        if bindings is None or not hasattr(bindings, "get"):
            arg, value = next(iter(wanted.items()), (None, None))
            raise missing_variable(state, var, arg, value)
        get = bindings.get
        false = {arg: value for arg, value in wanted.items() if get(arg) != value}
        if false:
            missing[var] = false
    return missing


def _only(multigoal: Any, var: str) -> Any:
    part = object.__new__(type(multigoal))
    part.__dict__.update({"__name__": multigoal.__name__, var: multigoal.__dict__[var]})
    return part


def missing_variable(state: Any, var: str, arg: Any, value: Any) -> RhtnError:
    """The error for a goal on a state variable that ``state`` lacks or that is no dict."""
    bindings = vars(state).get(var)
    what = "does not exist" if bindings is None else f"is a {type(bindings).__name__}"
    return RhtnError(
        f"goal ({var!r}, {arg!r}, {value!r}) is about state variable {var!r}, which "
        f"{what} in state {getattr(state, '__name__', state)!r}; GTPyhop state "
        f"variables are dicts keyed by the goal's argument (state.{var} = {{}} is enough)"
    )


def m_split_multigoal(state: Any, multigoal: Any) -> list[Any]:
    """GTPyhop's built-in multigoal method: achieve the false unigoals one by one.

    Returns ``[]`` when ``multigoal`` already holds, else the unigoals that are false
    in ``state`` (in the multigoal's order) followed by ``multigoal`` itself, so that
    goals undone on the way are achieved again. Declare it with
    ``declare_multigoal_methods(m_split_multigoal)``.
    """
    goals: list[Any] = [
        (var, arg, value)
        for var, wanted in goals_not_achieved(state, multigoal).items()
        for arg, value in wanted.items()
    ]
    if goals:
        goals.append(multigoal)
    return goals


def check_unigoal(state: Any, method: str, var: str, arg: Any, value: Any) -> list[Any]:
    """GTPyhop's goal verification: ``[]`` if the unigoal holds, else raise."""
    if not unigoal_satisfied(state, var, arg, value):
        raise GoalNotAchieved(
            f"method {method} did not achieve goal {var}[{arg!r}] = {value!r}"
        )
    return []


def check_multigoal(state: Any, method: str, multigoal: Any) -> list[Any]:
    """GTPyhop's multigoal verification: ``[]`` if every binding holds, else raise."""
    if not multigoal_holds(state, multigoal):
        raise GoalNotAchieved(
            f"method {method} did not achieve {multigoal}: still false: "
            f"{goals_not_achieved(state, multigoal)}"
        )
    return []
