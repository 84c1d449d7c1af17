"""The verifier's own evaluator of the model's formulas and effects, over typed objects.

:mod:`rhtn.hddl.verify` must decide a plan without the planner's compiled matching code
(as pandaPIparser's verifier is a program apart from any planner). This module reads the
parsed model's formulas (:mod:`rhtn.hddl.model`) directly, with no compilation and no
precomputation beyond the objects of each type, so that it stays small enough to trust:
a :class:`Universe` of typed objects, a :class:`State` of facts, and :func:`solutions`,
which finds the values of the variables a binding leaves open (a method's parameters
that only its precondition mentions) by matching atoms against the state's facts.

A *binding* maps variables (``?x``) to objects; terms that are not variables are
objects or constants and stand for themselves.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass
from functools import lru_cache

from rhtn.hddl.model import (
    ROOT_TYPE,
    And,
    Atom,
    Equal,
    Exists,
    Forall,
    Formula,
    Imply,
    Literal,
    Not,
    Or,
    Parameter,
    is_variable,
)

Binding = dict[str, str]
Fact = tuple[str, tuple[str, ...]]
"""A ground fact: ``(predicate, arguments)``."""


class Universe:
    """The problem's objects (the domain's constants among them) and the type hierarchy."""

    def __init__(self, objects: Mapping[str, str], supertypes: Mapping[str, Iterable[str]]) -> None:
        """``objects``: object -> its type; ``supertypes``: type -> its parent types."""
        self.objects = dict(objects)
        self._parents = {name: tuple(parents) for name, parents in supertypes.items()}
        self._ancestors: dict[str, frozenset[str]] = {}
        self._of_type: dict[tuple[str, ...], tuple[str, ...]] = {}

    def ancestors(self, type_name: str) -> frozenset[str]:
        """``type_name`` with every type above it, ``object`` included."""
        found = self._ancestors.get(type_name)
        if found is None:
            seen = {type_name, ROOT_TYPE}
            todo = [type_name]
            while todo:
                for parent in self._parents.get(todo.pop(), ()):
                    if parent not in seen:
                        seen.add(parent)
                        todo.append(parent)
            found = self._ancestors[type_name] = frozenset(seen)
        return found

    def has_type(self, obj: str, types: tuple[str, ...]) -> bool:
        """Whether ``obj`` is an object of one of ``types`` (of it or of a subtype)."""
        declared = self.objects.get(obj)
        if declared is None:
            return False
        ancestors = self.ancestors(declared)
        return any(wanted in ancestors for wanted in types)

    def of_type(self, types: tuple[str, ...]) -> tuple[str, ...]:
        """Every object of one of ``types``, sorted."""
        found = self._of_type.get(types)
        if found is None:
            found = tuple(sorted(obj for obj in self.objects if self.has_type(obj, types)))
            self._of_type[types] = found
        return found


class State:
    """A set of ground facts, grouped by predicate; changed in place by :meth:`apply`."""

    def __init__(self, facts: Iterable[Fact] = ()) -> None:
        """The state holding ``facts``."""
        self.facts: dict[str, set[tuple[str, ...]]] = {}
        for predicate, args in facts:
            self.facts.setdefault(predicate, set()).add(args)

    def holds(self, predicate: str, args: tuple[str, ...]) -> bool:
        """Whether the fact is in the state."""
        return args in self.facts.get(predicate, ())

    def of(self, predicate: str) -> Iterable[tuple[str, ...]]:
        """The arguments of every fact of ``predicate``."""
        return self.facts.get(predicate, ())

    def apply(self, deletes: Iterable[Fact], adds: Iterable[Fact]) -> None:
        """Delete, then add (PDDL's order: a fact both deleted and added stays true)."""
        for predicate, args in deletes:
            self.facts.get(predicate, set()).discard(args)
        for predicate, args in adds:
            self.facts.setdefault(predicate, set()).add(args)


@dataclass
class Context:
    """What evaluation needs besides the binding: the state, the objects, variable types."""

    state: State
    universe: Universe
    types: dict[str, tuple[str, ...]]

    def with_variables(self, variables: Iterable[Parameter]) -> Context:
        """The same context with the quantified ``variables``' types added."""
        types = dict(self.types)
        types.update((variable.name, variable.types) for variable in variables)
        return Context(self.state, self.universe, types)

    def candidates(self, variable: str) -> tuple[str, ...]:
        """The objects ``variable`` may stand for (any object when its type is unknown)."""
        return self.universe.of_type(self.types.get(variable, (ROOT_TYPE,)))

    def fits(self, variable: str, value: str) -> bool:
        """Whether ``value`` is an object of ``variable``'s type."""
        return self.universe.has_type(value, self.types.get(variable, (ROOT_TYPE,)))


def substitute(term: str, binding: Mapping[str, str]) -> str:
    """``term``'s value when it is a bound variable, else ``term`` itself."""
    return binding.get(term, term)


@lru_cache(maxsize=4096)
def free_variables(formula: Formula) -> frozenset[str]:
    """The variables ``formula`` mentions outside its own quantifiers."""
    if isinstance(formula, Atom):
        return frozenset(term for term in formula.args if is_variable(term))
    if isinstance(formula, Equal):
        return frozenset(term for term in (formula.left, formula.right) if is_variable(term))
    if isinstance(formula, Not):
        return free_variables(formula.formula)
    if isinstance(formula, And | Or):
        return frozenset().union(*(free_variables(part) for part in formula.parts))
    if isinstance(formula, Imply):
        return free_variables(formula.condition) | free_variables(formula.consequence)
    return free_variables(formula.body) - {variable.name for variable in formula.variables}


def holds(formula: Formula, binding: Binding, context: Context) -> bool:
    """Whether ``formula`` is true under ``binding``; open variables read as 'for some value'."""
    return next(solutions(formula, binding, context), None) is not None


def solutions(formula: Formula, binding: Binding, context: Context) -> Iterator[Binding]:
    """Every extension of ``binding`` to ``formula``'s open variables that makes it true.

    Atoms bind open variables from the state's facts and equalities from their other
    side; a variable nothing binds that way is tried with every object of its type.
    The same binding may come more than once (from an ``or``).
    """
    if isinstance(formula, Atom):
        yield from _atom(formula, binding, context)
    elif isinstance(formula, Equal):
        yield from _equal(formula, binding, context)
    elif isinstance(formula, And):
        yield from _conjunction(formula.parts, binding, context)
    elif isinstance(formula, Or):
        for part in formula.parts:
            yield from solutions(part, binding, context)
    elif isinstance(formula, Imply):
        yield from solutions(Or((Not(formula.condition), formula.consequence)), binding, context)
    elif isinstance(formula, Not):
        for ground in _ground_open(formula.formula, binding, context):
            if not holds(formula.formula, ground, context):
                yield ground
    elif isinstance(formula, Forall):
        yield from _forall(formula, binding, context)
    else:
        yield from _exists(formula, binding, context)


def _atom(atom: Atom, binding: Binding, context: Context) -> Iterator[Binding]:
    """Solutions of an atom: a look-up when it is ground, else a match against its facts."""
    terms = tuple(substitute(term, binding) for term in atom.args)
    if not any(is_variable(term) for term in terms):
        if context.state.holds(atom.predicate, terms):
            yield binding
        return
    for args in context.state.of(atom.predicate):
        if len(args) == len(terms):
            extended = _match(terms, args, binding, context)
            if extended is not None:
                yield extended


def _match(
    terms: tuple[str, ...], args: tuple[str, ...], binding: Binding, context: Context
) -> Binding | None:
    """``binding`` extended so that ``terms`` read ``args``, or ``None`` when they cannot."""
    extended = dict(binding)
    for term, value in zip(terms, args, strict=True):
        if not is_variable(term):
            if term != value:
                return None
        elif term in extended:
            if extended[term] != value:
                return None
        elif context.fits(term, value):
            extended[term] = value
        else:
            return None
    return extended


def _equal(equal: Equal, binding: Binding, context: Context) -> Iterator[Binding]:
    """Solutions of ``(= a b)``: a comparison, or the open side bound to the other."""
    left, right = substitute(equal.left, binding), substitute(equal.right, binding)
    if is_variable(left) and is_variable(right):
        for value in context.candidates(left):
            if context.fits(right, value):
                yield {**binding, left: value, right: value}
    elif is_variable(left):
        if context.fits(left, right):
            yield {**binding, left: right}
    elif is_variable(right):
        if context.fits(right, left):
            yield {**binding, right: left}
    elif left == right:
        yield binding


def _conjunction(
    parts: tuple[Formula, ...], binding: Binding, context: Context
) -> Iterator[Binding]:
    """Solutions of a conjunction, each time taking first a ground test, else a binder."""
    if not parts:
        yield binding
        return
    index = _next_part(parts, binding)
    rest = parts[:index] + parts[index + 1 :]
    for extended in solutions(parts[index], binding, context):
        yield from _conjunction(rest, extended, context)


def _next_part(parts: tuple[Formula, ...], binding: Binding) -> int:
    """The part to evaluate next: a ground one, else one that binds variables, else the first."""
    binder = None
    for index, part in enumerate(parts):
        if all(variable in binding for variable in free_variables(part)):
            return index
        if binder is None and isinstance(part, Atom | Equal | And | Or | Exists):
            binder = index
    return 0 if binder is None else binder


def _ground_open(formula: Formula, binding: Binding, context: Context) -> Iterator[Binding]:
    """``binding`` extended with every typed value of ``formula``'s open variables."""
    open_variables = sorted(v for v in free_variables(formula) if v not in binding)
    if not open_variables:
        yield binding
        return
    domains = [context.candidates(variable) for variable in open_variables]
    for values in itertools.product(*domains):
        yield {**binding, **dict(zip(open_variables, values, strict=True))}


def _forall(formula: Forall, binding: Binding, context: Context) -> Iterator[Binding]:
    """Solutions of ``forall``: the body holds for every typed value of its variables."""
    names = [variable.name for variable in formula.variables]
    inner = context.with_variables(formula.variables)
    domains = [inner.candidates(name) for name in names]
    outer = _without(binding, names)
    for ground in _ground_open(formula, outer, context):
        if all(
            holds(formula.body, {**ground, **dict(zip(names, values, strict=True))}, inner)
            for values in itertools.product(*domains)
        ):
            yield _restore(ground, binding, names)


def _exists(formula: Exists, binding: Binding, context: Context) -> Iterator[Binding]:
    """Solutions of ``exists``: some typed value of its variables makes the body true."""
    names = [variable.name for variable in formula.variables]
    inner = context.with_variables(formula.variables)
    for found in solutions(formula.body, _without(binding, names), inner):
        if all(inner.candidates(name) for name in names if name not in found):
            yield _restore(found, binding, names)


def _without(binding: Binding, names: list[str]) -> Binding:
    """``binding`` without the (quantified, so local) ``names``."""
    return {name: value for name, value in binding.items() if name not in names}


def _restore(found: Binding, binding: Binding, names: list[str]) -> Binding:
    """``found`` without the local ``names``, the outer binding's values for them put back."""
    result = _without(found, names)
    result.update((name, binding[name]) for name in names if name in binding)
    return result


def first_false(formula: Formula, binding: Binding, context: Context) -> Formula | None:
    """The first conjunct of ``formula`` false under ``binding``, or ``None`` when it holds.

    For messages: a conjunction is searched part by part, anything else is returned whole.
    """
    if isinstance(formula, And):
        for part in formula.parts:
            found = first_false(part, binding, context)
            if found is not None:
                return found
        return None
    return None if holds(formula, binding, context) else formula


def effect_changes(effects: Iterable[Literal], binding: Binding) -> tuple[list[Fact], list[Fact]]:
    """The facts ``effects`` delete and add under ``binding`` (every variable bound)."""
    deletes: list[Fact] = []
    adds: list[Fact] = []
    for literal in effects:
        args = tuple(substitute(term, binding) for term in literal.atom.args)
        unbound = [term for term in args if is_variable(term)]
        if unbound:
            raise ValueError(
                f"effect {render(literal.atom, binding)} leaves {', '.join(unbound)} unbound"
            )
        (adds if literal.positive else deletes).append((literal.atom.predicate, args))
    return deletes, adds


def render(formula: Formula, binding: Mapping[str, str] | None = None) -> str:
    """``formula`` in HDDL syntax, its bound variables replaced by their values."""
    binding = binding or {}
    if isinstance(formula, Atom):
        args = (substitute(term, binding) for term in formula.args)
        return "(" + " ".join((formula.predicate, *args)) + ")"
    if isinstance(formula, Equal):
        return f"(= {substitute(formula.left, binding)} {substitute(formula.right, binding)})"
    if isinstance(formula, Not):
        return f"(not {render(formula.formula, binding)})"
    if isinstance(formula, And | Or):
        word = "and" if isinstance(formula, And) else "or"
        return "(" + " ".join((word, *(render(part, binding) for part in formula.parts))) + ")"
    if isinstance(formula, Imply):
        condition = render(formula.condition, binding)
        return f"(imply {condition} {render(formula.consequence, binding)})"
    word = "forall" if isinstance(formula, Forall) else "exists"
    names = [variable.name for variable in formula.variables]
    declared = " ".join(f"{v.name} - {type_text(v.types)}" for v in formula.variables)
    return f"({word} ({declared}) {render(formula.body, _without(dict(binding), names))})"


def type_text(types: tuple[str, ...]) -> str:
    """A type as HDDL writes it: ``name``, or ``(either a b)``."""
    return types[0] if len(types) == 1 else "(either " + " ".join(types) + ")"
