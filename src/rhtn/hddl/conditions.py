"""Formulas compiled once into closures: tests on a binding, and matchers that bind.

The compiled problem's state is a tuple with one frozenset of argument tuples per
*dynamic* predicate (one some action changes); objects are small ints. A *binding* is a
tuple of object ids, one slot per variable, in the order the variables got bound. Two
kinds of closure come out of here:

- a **test** ``test(state, env) -> bool`` of a formula whose variables are all bound;
  atoms of *static* predicates (no action changes them) are looked up in precomputed
  sets, never in the state, and ground ones are decided at compile time;
- a **matcher** ``match(state, env) -> iterator of bindings`` that extends ``env`` with
  every binding of some further variables under which a conjunction holds, in a
  deterministic order: it enumerates the facts of one atom at a time (a static atom
  through an index on its bound arguments), runs each test as soon as its variables are
  bound, and falls back to the objects of a variable's type only when no atom binds it.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from itertools import product
from operator import itemgetter
from typing import Any

from rhtn.hddl.model import (
    And,
    Atom,
    Equal,
    Exists,
    Forall,
    Formula,
    Imply,
    Not,
    Or,
    Parameter,
    is_variable,
)

Env = tuple[int, ...]
Test = Callable[[Any, Env], bool]
Matcher = Callable[[Any, Env], Iterator[Env]]
Getter = Callable[[Env], tuple[int, ...]]


@dataclass
class Layout:
    """How facts are stored: the compile-time facts every closure is built from.

    Attributes:
        table: dynamic predicate -> its index in the state tuple.
        static: static predicate -> the set of its (constant) argument tuples.
        object_id: object name -> id.
        of_type: type name -> ids of the objects of that type (and its subtypes), in
            declaration order.
        predicate_types: predicate -> for each argument position, the set of object ids
            its declared type admits (to know when a binding needs a type check).
        indexed: whether static atoms are enumerated through an index on their bound
            arguments (True) or by scanning their facts (False, to measure the index).
        initial: dynamic predicate -> its facts in the initial state, from which the
            matcher estimates how many facts an atom matches (see :meth:`fanout`).
        derived: relations the compiler made up, each the set of tuples satisfying a
            formula over static predicates only (matched like a static predicate; not
            facts of the problem).
    """

    table: dict[str, int]
    static: dict[str, frozenset[tuple[int, ...]]]
    object_id: dict[str, int]
    of_type: dict[str, tuple[int, ...]]
    predicate_types: dict[str, tuple[frozenset[int], ...]]
    _indexes: dict[tuple[str, tuple[int, ...]], dict[tuple[int, ...], list[tuple[int, ...]]]]
    indexed: bool = True
    initial: dict[str, frozenset[tuple[int, ...]]] = field(default_factory=dict)
    _fanouts: dict[tuple[str, tuple[int, ...]], float] = field(default_factory=dict)
    derived: dict[str, frozenset[tuple[int, ...]]] = field(default_factory=dict)
    _groups: dict[tuple[Any, ...], dict[tuple[int, ...], list[tuple[int, ...]]]] = field(
        default_factory=dict)

    def is_rigid(self, predicate: str) -> bool:
        """True for a static predicate or a derived relation (neither is in the state)."""
        return predicate in self.static or predicate in self.derived

    def rigid(self, predicate: str) -> frozenset[tuple[int, ...]]:
        """The facts of a static predicate or a derived relation."""
        facts = self.static.get(predicate)
        return self.derived.get(predicate, frozenset()) if facts is None else facts

    def objects_of(self, types: Sequence[str]) -> tuple[int, ...]:
        """The ids of the objects of any of ``types`` (an either-type), without repeats."""
        if len(types) == 1:
            return self.of_type.get(types[0], ())
        return tuple(dict.fromkeys(o for t in types for o in self.of_type.get(t, ())))

    def fanout(self, predicate: str, bound: tuple[int, ...]) -> float:
        """About how many facts of ``predicate`` match once positions ``bound`` are known.

        The facts per distinct value of those positions: exact for a static predicate,
        from the initial state for a dynamic one (and at least 1 there, since actions
        add facts as the search goes).
        """
        key = (predicate, bound)
        estimate = self._fanouts.get(key)
        if estimate is None:
            static = self.is_rigid(predicate)
            facts = self.rigid(predicate) if static else self.initial.get(predicate, ())
            keys = {tuple(f[i] for i in bound) for f in facts}
            estimate = len(facts) / len(keys) if keys else 0.0
            if not static:
                estimate = max(estimate, 1.0)
            self._fanouts[key] = estimate
        return estimate

    def static_index(
        self, predicate: str, bound: tuple[int, ...]
    ) -> dict[tuple[int, ...], list[tuple[int, ...]]]:
        """The facts of static ``predicate`` grouped by their values at positions ``bound``.

        Each group lists the facts themselves; built once per (predicate, positions).
        """
        key = (predicate, bound)
        index = self._indexes.get(key)
        if index is None:
            index = {}
            get = itemgetter(*bound) if bound else None
            for fact in sorted(self.rigid(predicate)):
                if get is None:
                    k: tuple[int, ...] = ()
                elif len(bound) == 1:
                    k = (get(fact),)
                else:
                    k = get(fact)
                index.setdefault(k, []).append(fact)
            self._indexes[key] = index
        return index


# -- getters: argument tuples from a binding --------------------------------------------


def getter(terms: Sequence[str], slots: Mapping[str, int], layout: Layout) -> Getter:
    """A function ``env -> tuple of object ids`` for the terms (variables or constants)."""
    if not terms:
        return lambda env: ()
    if all(is_variable(t) for t in terms):
        idx = [slots[t] for t in terms]
        if len(idx) == 1:
            (i,) = idx
            return lambda env: (env[i],)
        return itemgetter(*idx)
    parts = [(True, slots[t]) if is_variable(t) else (False, layout.object_id[t]) for t in terms]
    return lambda env: tuple(env[v] if is_slot else v for is_slot, v in parts)


def is_ground_under(formula: Formula, bound: Iterable[str]) -> bool:
    """True when every free variable of ``formula`` is in ``bound``."""
    return free_variables(formula) <= set(bound)


def free_variables(formula: Formula) -> set[str]:
    """The variables of ``formula`` not bound by one of its own quantifiers."""
    if isinstance(formula, Atom):
        return {t for t in formula.args if is_variable(t)}
    if isinstance(formula, Equal):
        return {t for t in (formula.left, formula.right) if is_variable(t)}
    if isinstance(formula, Not):
        return free_variables(formula.formula)
    if isinstance(formula, And | Or):
        out: set[str] = set()
        for part in formula.parts:
            out |= free_variables(part)
        return out
    if isinstance(formula, Imply):
        return free_variables(formula.condition) | free_variables(formula.consequence)
    return free_variables(formula.body) - {v.name for v in formula.variables}


# -- tests --------------------------------------------------------------------------------

_TRUE: Test = lambda state, env: True  # noqa: E731
_FALSE: Test = lambda state, env: False  # noqa: E731


def compile_test(formula: Formula, slots: Mapping[str, int], layout: Layout) -> Test:
    """A closure deciding ``formula`` under a binding of all its free variables.

    ``slots`` maps each bound variable to its place in the binding.
    """
    test = _test(formula, dict(slots), layout)
    return _TRUE if test is True else _FALSE if test is False else test


def _test(formula: Formula, slots: dict[str, int], layout: Layout) -> Test | bool:
    """A test closure, or a bool when the formula is decided at compile time."""
    if isinstance(formula, Atom):
        ground = not any(is_variable(t) for t in formula.args)
        if layout.is_rigid(formula.predicate):
            facts = layout.rigid(formula.predicate)
            if ground:
                return tuple(layout.object_id[t] for t in formula.args) in facts
            get = getter(formula.args, slots, layout)
            return lambda state, env: get(env) in facts
        index = layout.table[formula.predicate]
        if ground:
            fact = tuple(layout.object_id[t] for t in formula.args)
            return lambda state, env: fact in state[index]
        get = getter(formula.args, slots, layout)
        return lambda state, env: get(env) in state[index]
    if isinstance(formula, Equal):
        left, right = formula.left, formula.right
        if not is_variable(left) and not is_variable(right):
            return left == right
        if not is_variable(left):
            left, right = right, left
        i = slots[left]
        if is_variable(right):
            j = slots[right]
            return lambda state, env: env[i] == env[j]
        value = layout.object_id[right]
        return lambda state, env: env[i] == value
    if isinstance(formula, Not):
        inner = _test(formula.formula, slots, layout)
        if isinstance(inner, bool):
            return not inner
        return lambda state, env: not inner(state, env)
    if isinstance(formula, And | Or):
        conjunction = isinstance(formula, And)
        parts: list[Test] = []
        for part in formula.parts:
            test = _test(part, slots, layout)
            if test is (not conjunction):
                return not conjunction  # a false conjunct, or a true disjunct
            if not isinstance(test, bool):
                parts.append(test)
        if not parts:
            return conjunction
        if len(parts) == 1:
            return parts[0]
        if len(parts) == 2:
            a, b = parts
            if conjunction:
                return lambda state, env: a(state, env) and b(state, env)
            return lambda state, env: a(state, env) or b(state, env)
        if conjunction:
            return lambda state, env: all(p(state, env) for p in parts)
        return lambda state, env: any(p(state, env) for p in parts)
    if isinstance(formula, Imply):
        return _test(Or((Not(formula.condition), formula.consequence)), slots, layout)
    if (isinstance(formula, Exists) and _dense(slots)
            and not any(v.name in slots for v in formula.variables)):
        return _exists_by_matching(formula, slots, layout)
    # forall / exists: every (some) combination of objects of the variables' types.
    inner_slots = dict(slots)
    base = max(slots.values(), default=-1) + 1
    for k, var in enumerate(formula.variables):
        inner_slots[var.name] = base + k
    body = _test(formula.body, inner_slots, layout)
    universal = isinstance(formula, Forall)
    combos = list(product(*(layout.objects_of(v.types) for v in formula.variables)))
    if isinstance(body, bool):
        return body if combos else universal
    width = base
    if universal:
        def forall(state: Any, env: Env) -> bool:
            head = env if len(env) == width else env[:width]
            return all(body(state, head + combo) for combo in combos)
        return forall

    def exists(state: Any, env: Env) -> bool:
        head = env if len(env) == width else env[:width]
        return any(body(state, head + combo) for combo in combos)

    return exists


def _dense(slots: Mapping[str, int]) -> bool:
    """True when the slots are exactly 0 .. n-1, one variable each (as a matcher needs)."""
    return sorted(slots.values()) == list(range(len(slots)))


def _exists_by_matching(formula: Exists, slots: Mapping[str, int], layout: Layout) -> Test:
    """``exists`` decided by matching its body's atoms against the state, not by trying
    every combination of objects: the first binding found answers."""
    matcher, head, _ = compile_matcher(conjuncts(formula.body), dict(slots),
                                       list(formula.variables), layout)
    width = len(slots)
    if matcher is None:  # pragma: no cover - an exists always has a variable to bind
        return head or _TRUE

    def exists(state: Any, env: Env) -> bool:
        bound = env if len(env) == width else env[:width]
        if head is not None and not head(state, bound):
            return False
        return next(matcher(state, bound), None) is not None

    return exists


# -- matchers -------------------------------------------------------------------------


def conjuncts(formula: Formula) -> list[Formula]:
    """The top-level conjuncts of ``formula`` (nested ``and`` flattened)."""
    if isinstance(formula, And):
        out: list[Formula] = []
        for part in formula.parts:
            out.extend(conjuncts(part))
        return out
    return [formula]


def ground_literals(formula: Formula, layout: Layout) -> Iterator[tuple[Atom, bool]]:
    """The top-level ground literals of ``formula`` over dynamic predicates, each with True
    when it is positive (what a goal check can test fact by fact; the rest is left out)."""
    for part in conjuncts(formula):
        positive = not isinstance(part, Not)
        atom = part.formula if isinstance(part, Not) else part
        if (isinstance(atom, Atom) and atom.predicate in layout.table
                and not any(is_variable(t) for t in atom.args)):
            yield atom, positive


def compile_matcher(
    formulas: Sequence[Formula],
    slots: dict[str, int],
    to_bind: Sequence[Parameter],
    layout: Layout,
) -> tuple[Matcher | None, Test | None, dict[str, int]]:
    """Compile the conjunction of ``formulas`` into a test and a matcher.

    ``slots`` holds the variables bound before matching; ``to_bind`` the further
    variables (with their types) that the match binds: those the formulas mention are
    bound by the atoms that contain them, the others by their type. Returns
    ``(matcher, test, slots)``: ``test`` (or None) must hold under the initial binding,
    ``matcher`` (None when nothing is left to bind) yields the extended bindings, and
    ``slots`` gives every variable's place.
    """
    slots = dict(slots)
    types = {p.name: p.types for p in to_bind}
    pending = [f for formula in formulas for f in conjuncts(formula)]
    unbound = [p.name for p in to_bind if p.name not in slots]

    def ready_tests() -> list[Formula]:
        ready = [f for f in pending if free_variables(f) <= slots.keys()]
        for f in ready:
            pending.remove(f)
        return ready

    first = ready_tests()
    head = _conjunction(first, slots, layout)
    steps: list[tuple[Callable[..., Any], list[Test]]] = []
    while unbound:
        atom = _best_atom(pending, slots, layout)
        if atom is not None:
            pending.remove(atom)
            step = _atom_step(atom, slots, types, layout)
        else:
            # No atom binds what is left: take the next variable from its type.
            wanted = [v for v in unbound if any(v in free_variables(f) for f in pending)]
            var = wanted[0] if wanted else unbound[0]
            objects = layout.objects_of(types[var])
            slots[var] = len(slots)
            step = _type_step(objects)
        unbound = [v for v in unbound if v not in slots]
        tests = [_as_test(f, slots, layout) for f in ready_tests()]
        steps.append((step, [t for t in tests if t is not _TRUE]))
    if pending:  # pragma: no cover - every free variable is a slot or in to_bind
        raise AssertionError(f"unbound variables in {pending}")
    matcher = _chain(steps) if steps else None
    return matcher, (None if head is _TRUE else head), slots


def _conjunction(formulas: list[Formula], slots: dict[str, int], layout: Layout) -> Test:
    if not formulas:
        return _TRUE
    return compile_test(And(tuple(formulas)), slots, layout)


def _as_test(formula: Formula, slots: dict[str, int], layout: Layout) -> Test:
    return compile_test(formula, slots, layout)


def _best_atom(pending: list[Formula], slots: dict[str, int], layout: Layout) -> Atom | None:
    """The positive atom to enumerate next: the fewest facts expected to match (see
    :meth:`Layout.fanout`), then static before dynamic, then most arguments bound."""
    best: Atom | None = None
    best_key: tuple[float, int, int] | None = None
    for f in pending:
        if not isinstance(f, Atom):
            continue
        free = [t for t in f.args if is_variable(t) and t not in slots]
        if not free:
            continue
        bound = len(f.args) - len(set(free))
        positions = tuple(i for i, t in enumerate(f.args) if not is_variable(t) or t in slots)
        key = (layout.fanout(f.predicate, positions),
               0 if layout.is_rigid(f.predicate) else 1, -bound)
        if best_key is None or key < best_key:
            best, best_key = f, key
    return best


def _atom_step(
    atom: Atom, slots: dict[str, int], types: Mapping[str, tuple[str, ...]], layout: Layout
) -> Callable[..., Any]:
    """Bind the free variables of ``atom`` to each matching fact (assigning their slots)."""
    bound_pos: list[int] = []
    key_parts: list[tuple[bool, int]] = []
    new_pos: list[int] = []
    same: list[tuple[int, int]] = []  # (position, earlier position of the same new variable)
    first_seen: dict[str, int] = {}
    for pos, term in enumerate(atom.args):
        if not is_variable(term):
            bound_pos.append(pos)
            key_parts.append((False, layout.object_id[term]))
        elif term in slots:
            bound_pos.append(pos)
            key_parts.append((True, slots[term]))
        elif term in first_seen:
            same.append((pos, first_seen[term]))
        else:
            first_seen[term] = pos
            new_pos.append(pos)
    # A type check only where the predicate's own type does not already imply the variable's.
    declared = layout.predicate_types[atom.predicate]
    checks: list[tuple[int, frozenset[int]]] = []
    for var, pos in first_seen.items():
        allowed = frozenset(layout.objects_of(types[var]))
        if not declared[pos] <= allowed:
            checks.append((pos, allowed))
    for var in first_seen:
        slots[var] = len(slots)
    new_get = itemgetter(*new_pos)
    single = len(new_pos) == 1

    def accept(fact: tuple[int, ...]) -> bool:
        for pos, earlier in same:
            if fact[pos] != fact[earlier]:
                return False
        return all(fact[pos] in allowed for pos, allowed in checks)

    plain = not same and not checks
    if layout.is_rigid(atom.predicate) and not layout.indexed:
        facts = sorted(layout.rigid(atom.predicate))
        return _scan(lambda state: facts, bound_pos, key_parts, accept, new_get, single)
    if layout.is_rigid(atom.predicate):
        # The same atom shape recurs in many closures (pulled-up literals, exists):
        # its groups are built once per problem.
        shape = (atom.predicate, tuple(bound_pos), tuple(new_pos), tuple(same),
                 tuple(checks))
        groups = layout._groups.get(shape)
        if groups is None:
            groups = {}
            for k, facts in layout.static_index(atom.predicate, tuple(bound_pos)).items():
                values = [(new_get(f),) if single else new_get(f) for f in facts
                          if accept(f)]
                if values:
                    groups[k] = values
            layout._groups[shape] = groups
        if not key_parts:
            only = groups.get((), [])
            return lambda state, env: [env + v for v in only]
        if all(is_slot for is_slot, _ in key_parts) and len(key_parts) == 1:
            i = key_parts[0][1]
            empty: list[tuple[int, ...]] = []
            return lambda state, env: [env + v for v in groups.get((env[i],), empty)]
        parts = key_parts
        return lambda state, env: [
            env + v for v in groups.get(tuple(env[x] if s else x for s, x in parts), ())
        ]
    table = layout.table[atom.predicate]
    if not key_parts:
        if plain and single:
            (p,) = new_pos
            return lambda state, env: [(*env, f[p]) for f in state[table]]
        return lambda state, env: [
            env + ((new_get(f),) if single else new_get(f))
            for f in state[table] if accept(f)
        ]
    if len(key_parts) == 1 and key_parts[0][0]:
        (bp,) = bound_pos
        i = key_parts[0][1]
        if plain and single:
            (p,) = new_pos
            return lambda state, env: [
                (*env, f[p]) for f in state[table] if f[bp] == env[i]
            ]
        return lambda state, env: [
            env + ((new_get(f),) if single else new_get(f))
            for f in state[table] if f[bp] == env[i] and accept(f)
        ]
    return _scan(itemgetter(table), bound_pos, key_parts, accept, new_get, single)


def _scan(
    facts_of: Callable[[Any], Iterable[tuple[int, ...]]],
    bound_pos: Sequence[int],
    key_parts: Sequence[tuple[bool, int]],
    accept: Callable[[tuple[int, ...]], bool],
    new_get: Callable[[tuple[int, ...]], Any],
    single: bool,
) -> Callable[[Any, Env], list[Env]]:
    """A step that scans every fact ``facts_of(state)`` gives for the bound values.

    The general case, for tables with no index on the bound positions: a static
    predicate when the index is turned off, or a dynamic one bound in several places.
    """
    pairs = list(zip(bound_pos, key_parts, strict=True))

    def scan(state: Any, env: Env) -> list[Env]:
        want = [(pos, env[x] if s else x) for pos, (s, x) in pairs]
        out = []
        for f in facts_of(state):
            for pos, value in want:
                if f[pos] != value:
                    break
            else:
                if accept(f):
                    out.append(env + ((new_get(f),) if single else new_get(f)))
        return out

    return scan


def _type_step(objects: tuple[int, ...]) -> Callable[..., Any]:
    return lambda state, env: [(*env, o) for o in objects]


def _chain(steps: list[tuple[Callable[..., Any], list[Test]]]) -> Matcher:
    """Compose the steps into one generator of bindings, depth first, in order."""
    step, tests = steps[0]
    if len(steps) == 1:
        if not tests:
            def last(state: Any, env: Env) -> Iterator[Env]:
                yield from step(state, env)
            return last

        def last_tested(state: Any, env: Env) -> Iterator[Env]:
            for e in step(state, env):
                for t in tests:
                    if not t(state, e):
                        break
                else:
                    yield e
        return last_tested
    rest = _chain(steps[1:])

    def run(state: Any, env: Env) -> Iterator[Env]:
        for e in step(state, env):
            for t in tests:
                if not t(state, e):
                    break
            else:
                yield from rest(state, e)

    return run
