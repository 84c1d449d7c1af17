"""GTPyhop's states and multigoals, and the fast deep copy that actions are given.

A GTPyhop :class:`State` is a bag of state variables, each usually a dict from
arguments to values (``s.pos['a'] = 'table'``). Actions mutate the state they are
given and return it; the planner therefore hands every action a *copy* (GTPyhop's
contract), so the state a method saw, and the state saved at a choice point, stay
untouched.

GTPyhop copies with :func:`copy.deepcopy`, which dominates its planning time.
:func:`copy_state` gives the same guarantee (no mutable object is shared between
the copy and the original; aliasing between the state's own containers is kept)
far faster, because the usual state variable, a dict of strings, numbers and
booleans, is copied by one C-level ``dict.copy`` after one C-level type check.

>>> s = State('s0', pos={'a': 'table'}, holding={'hand': False})
>>> t = copy_state(s)
>>> t.pos['a'] = 'hand'
>>> s.pos['a'], t == s
('table', False)
"""

from __future__ import annotations

import copy
import itertools
from typing import Any

_ATOMS = frozenset({str, int, float, bool, type(None), bytes, complex})
"""Immutable types whose values a copy may share with the original."""
_ATOMS_OR_TUPLE = _ATOMS | {tuple}
_TUPLES = frozenset({tuple})
_chain = itertools.chain.from_iterable
_all_atoms = _ATOMS.issuperset
_all_tuples = _TUPLES.issuperset
_new = object.__new__


def copy_state(state: Any) -> Any:
    """A deep copy of a GTPyhop state (or multigoal) that keeps its name.

    Dicts, lists, sets and tuples are copied here; any other object in a state
    variable goes through :func:`copy.deepcopy` with the same memo, so aliasing and
    cycles survive as they would with ``copy.deepcopy(state)``.
    """
    try:
        source = state.__dict__
    except AttributeError:
        return copy.deepcopy(state)
    new = _new(type(state))
    target = new.__dict__
    memo: dict[int, Any] | None = None
    for name, value in source.items():
        kind = type(value)
        if kind is dict:
            values = value.values()
            if _all_atoms(map(type, values)) or (
                _all_tuples(map(type, values)) and _all_atoms(map(type, _chain(values)))
            ):
                # The usual state variable, a dict of atoms or of tuples of atoms (cells),
                # inline: every action pays for this copy. Each check is one C-level pass.
                if memo is None:
                    memo = {}
                done = memo.get(id(value))
                if done is None:
                    done = memo[id(value)] = value.copy()
                target[name] = done
                continue
        elif kind in _ATOMS:
            target[name] = value
            continue
        if memo is None:
            memo = {}
        target[name] = _copy(value, memo)
    return new


def _copy(value: Any, memo: dict[int, Any]) -> Any:
    kind = type(value)
    if kind in _ATOMS:
        return value
    done = memo.get(id(value))
    if done is not None:
        return done
    if kind is dict:
        # One C-level pass decides whether a shallow copy is already a deep one; values
        # that are tuples of atoms (cells, coordinates) are immutable too.
        kinds = set(map(type, value.values()))
        if kinds <= _ATOMS or (kinds <= _ATOMS_OR_TUPLE and all(
            _ATOMS.issuperset(map(type, item)) for item in value.values() if type(item) is tuple
        )):
            out: Any = value.copy()
            memo[id(value)] = out
            return out
        out = {}
        memo[id(value)] = out
        for key, item in value.items():
            out[key] = item if type(item) in _ATOMS else _copy(item, memo)
        return out
    if kind is list:
        if _ATOMS.issuperset(map(type, value)):
            out = value.copy()
            memo[id(value)] = out
            return out
        out = []
        memo[id(value)] = out
        out.extend(item if type(item) in _ATOMS else _copy(item, memo) for item in value)
        return out
    if kind is set and _ATOMS.issuperset(map(type, value)):
        # Rebuilt from a list, as copy.deepcopy does, not with set.copy(): the two can
        # lay the hash table out differently, and domains that iterate over a set (the
        # IPC Childsnack translation does) would then plan differently from GTPyhop.
        out = set(list(value))
        memo[id(value)] = out
        return out
    if kind is tuple:
        if _ATOMS.issuperset(map(type, value)):
            return value
        items = tuple(item if type(item) in _ATOMS else _copy(item, memo) for item in value)
        # A tuple whose items all copy to themselves is immutable: share it.
        out = value if all(a is b for a, b in zip(items, value, strict=True)) else items
        memo[id(value)] = out
        return out
    return copy.deepcopy(value, memo)


class _Bindings:
    """What State and Multigoal share: a name and state variables as attributes."""

    __name__: str
    _kind = "Bindings"

    def __init__(self, name: str, **variables: Any) -> None:
        self.__name__ = name
        vars(self).update(variables)

    def __str__(self) -> str:
        return f"<{self._kind} {self.__name__}>"

    def __repr__(self) -> str:
        fields = ", ".join(f"{k}={v}" for k, v in vars(self).items() if k != "__name__")
        return f"{self._kind}({self.__name__!r}, {fields})"

    def copy(self, new_name: str | None = None) -> Any:
        """A deep copy, named ``new_name`` or the old name with ``_copy`` appended."""
        the_copy = copy_state(self)
        if new_name:
            the_copy.__name__ = new_name
        elif not self.__name__.endswith("_copy"):
            # GTPyhop numbers its copies with a process-wide counter; one suffix is
            # enough to tell a copy from its original without any global state.
            the_copy.__name__ = f"{self.__name__}_copy"
        return the_copy

    def display(self, heading: str | None = None) -> None:
        """Print the state variables and their values, under ``heading``."""
        print_object(self, heading)

    def state_vars(self) -> list[str]:
        """The names of the state variables."""
        return [v for v in vars(self) if v != "__name__"]


class State(_Bindings):
    """A state of the world: ``State('s0', loc={'alice': 'home'})`` or set attributes.

    Two states are equal when their state variables are (their names do not count).
    Actions receive a copy of the current state, mutate it and return it, or return
    ``False``/``None`` when they do not apply.
    """

    _kind = "State"

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, State):
            return False
        mine = {k: v for k, v in vars(self).items() if k != "__name__"}
        theirs = {k: v for k, v in vars(other).items() if k != "__name__"}
        return mine == theirs

    def __ne__(self, other: object) -> bool:
        return not self.__eq__(other)

    __hash__ = None  # type: ignore[assignment]  # mutable, like GTPyhop's


class Multigoal(_Bindings):
    """A conjunctive goal: desired values of some state variables.

    ``Multigoal('g', pos={'a': 'b'})`` is achieved in a state ``s`` when
    ``s.pos['a'] == 'b'``. Give multigoals to :func:`rhtn.gtpyhop.find_plan` directly or
    as task arguments; the declared multigoal methods achieve them.
    """

    _kind = "Multigoal"


def print_object(obj: Any, heading: str | None = None) -> None:
    """Print a state's or multigoal's variables, as GTPyhop's ``display`` does."""
    if heading is None:
        heading = type(obj).__name__
    if obj is False or obj is None:
        print(f"{heading} = {obj}\n")
        return
    title = f"{heading} {obj.__name__}:"
    print(title)
    print("-" * len(title))
    for name, value in vars(obj).items():
        if name != "__name__":
            print(f"  - {name} = {value}")
    print("")
