"""The bindings of a formula's free variables that make it true in a state.

Directives and events name ground facts through variables: ``(and (at ?v ?l) (flooded
?l))`` is violated by every binding of ``?v`` and ``?l`` that makes it true. This module
finds those bindings, in a fixed order, over any state that can answer two questions
(:class:`Facts`): does a ground atom hold, and which argument tuples of a predicate hold.

The positive atoms of a conjunction are joined against the facts first (so only bindings
that can hold are tried); variables they leave unbound range over the objects of their
type; the whole formula is then checked for each candidate binding.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Mapping
from typing import Protocol

from rhtn.hddl.model import (
    And,
    Atom,
    DomainModel,
    Equal,
    Forall,
    Formula,
    Imply,
    Not,
    Or,
    Parameter,
    is_variable,
)

Binding = dict[str, str]


class Facts(Protocol):
    """What the search needs from a state: the ground atoms that hold in it."""

    def holds(self, predicate: str, args: tuple[str, ...]) -> bool:
        """True when ``(predicate *args)`` holds."""
        ...

    def matching(self, predicate: str) -> Iterable[tuple[str, ...]]:
        """Every argument tuple of ``predicate`` that holds."""
        ...


class Objects:
    """A problem's objects by type, with the domain's type hierarchy.

    Args:
        domain: the domain (for its type hierarchy).
        objects: object name -> its declared type (a problem's ``objects``).
    """

    def __init__(self, domain: DomainModel, objects: Mapping[str, str]) -> None:
        self.types: dict[str, frozenset[str]] = {
            name: domain.supertypes(type_name) for name, type_name in objects.items()
        }
        self._of: dict[tuple[str, ...], tuple[str, ...]] = {}

    def of(self, types: tuple[str, ...]) -> tuple[str, ...]:
        """The objects of any of ``types`` (an ``either``), in declaration order."""
        found = self._of.get(types)
        if found is None:
            found = tuple(o for o, sup in self.types.items() if not sup.isdisjoint(types))
            self._of[types] = found
        return found

    def fits(self, obj: str, types: tuple[str, ...]) -> bool:
        """True when ``obj`` is of one of ``types``."""
        sup = self.types.get(obj)
        return sup is not None and not sup.isdisjoint(types)


def satisfying(
    formula: Formula,
    parameters: tuple[Parameter, ...],
    facts: Facts,
    objects: Objects,
    bound: Mapping[str, str] | None = None,
) -> Iterator[tuple[str, ...]]:
    """Every binding of ``parameters`` (as a tuple in their order) making ``formula`` true.

    ``bound`` fixes some of the parameters already (a method's task arguments, say).
    """
    names = [p.name for p in parameters]
    types = {p.name: p.types for p in parameters}
    joins = [a for a in _conjuncts(formula) if isinstance(a, Atom)]
    seen: set[tuple[str, ...]] = set()
    for binding in _join(joins, dict(bound or {}), facts, types, objects):
        free = [n for n in names if n not in binding]
        for full in _ranges(free, binding, types, objects):
            key = tuple(full[n] for n in names)
            if key not in seen and holds(formula, full, facts, objects):
                seen.add(key)
                yield key


def holds(formula: Formula, binding: Mapping[str, str], facts: Facts, objects: Objects) -> bool:
    """True when ``formula`` holds in ``facts`` under ``binding`` (every free variable bound)."""
    if isinstance(formula, Atom):
        return facts.holds(formula.predicate, tuple(binding.get(a, a) for a in formula.args))
    if isinstance(formula, Not):
        return not holds(formula.formula, binding, facts, objects)
    if isinstance(formula, And):
        return all(holds(p, binding, facts, objects) for p in formula.parts)
    if isinstance(formula, Or):
        return any(holds(p, binding, facts, objects) for p in formula.parts)
    if isinstance(formula, Equal):
        return binding.get(formula.left, formula.left) == binding.get(formula.right,
                                                                      formula.right)
    if isinstance(formula, Imply):
        return (not holds(formula.condition, binding, facts, objects)
                or holds(formula.consequence, binding, facts, objects))
    names = [v.name for v in formula.variables]
    types = {v.name: v.types for v in formula.variables}
    combos = (holds(formula.body, full, facts, objects)
              for full in _ranges(names, dict(binding), types, objects))
    return all(combos) if isinstance(formula, Forall) else any(combos)


def _conjuncts(formula: Formula) -> list[Formula]:
    if isinstance(formula, And):
        return [c for part in formula.parts for c in _conjuncts(part)]
    return [formula]


def _join(
    atoms: list[Atom], binding: Binding, facts: Facts,
    types: Mapping[str, tuple[str, ...]], objects: Objects,
) -> Iterator[Binding]:
    """Bindings of the variables of ``atoms`` under which every atom is a fact."""
    if not atoms:
        yield binding
        return
    atom, rest = atoms[0], atoms[1:]
    for args in facts.matching(atom.predicate):
        extended = _unify(atom.args, args, binding, types, objects)
        if extended is not None:
            yield from _join(rest, extended, facts, types, objects)


def _unify(
    pattern: tuple[str, ...], args: tuple[str, ...], binding: Binding,
    types: Mapping[str, tuple[str, ...]], objects: Objects,
) -> Binding | None:
    out = binding
    for term, value in zip(pattern, args, strict=True):
        if not is_variable(term):
            if term != value:
                return None
            continue
        bound = out.get(term)
        if bound is None:
            wanted = types.get(term)
            if wanted is not None and not objects.fits(value, wanted):
                return None
            if out is binding:
                out = dict(binding)
            out[term] = value
        elif bound != value:
            return None
    return out


def _ranges(
    free: list[str], binding: Binding, types: Mapping[str, tuple[str, ...]], objects: Objects
) -> Iterator[Binding]:
    """Every extension of ``binding`` giving each name in ``free`` an object of its type."""
    if not free:
        yield binding
        return
    name, rest = free[0], free[1:]
    for obj in objects.of(types[name]):
        extended = dict(binding)
        extended[name] = obj
        yield from _ranges(rest, extended, types, objects)
