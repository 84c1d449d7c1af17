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
    bindings = vars(state).get(var)
    if bindings is None or not hasattr(bindings, "get"):
        what = "does not exist" if bindings is None else f"is a {type(bindings).__name__}"
        raise RhtnError(
            f"goal ({var!r}, {arg!r}, {value!r}) is about state variable {var!r}, which "
            f"{what} in state {getattr(state, '__name__', state)!r}; GTPyhop state "
            f"variables are dicts keyed by the goal's argument (state.{var} = {{}} is enough)"
        )
    return bindings.get(arg) == value


def goals_not_achieved(state: Any, multigoal: Any) -> dict[str, dict[Any, Any]]:
    """The bindings of ``multigoal`` that are false in ``state``: ``{var: {arg: value}}``."""
    missing: dict[str, dict[Any, Any]] = {}
    for var, wanted in vars(multigoal).items():
        if var == "__name__":
            continue
        for arg, value in wanted.items():
            if not unigoal_satisfied(state, var, arg, value):
                missing.setdefault(var, {})[arg] = value
    return missing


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
    if vars(state)[var].get(arg) != value:
        raise GoalNotAchieved(
            f"method {method} did not achieve goal {var}[{arg!r}] = {value!r}"
        )
    return []


def check_multigoal(state: Any, method: str, multigoal: Any) -> list[Any]:
    """GTPyhop's multigoal verification: ``[]`` if every binding holds, else raise."""
    missing = goals_not_achieved(state, multigoal)
    if missing:
        raise GoalNotAchieved(
            f"method {method} did not achieve {multigoal}: still false: {missing}"
        )
    return []
