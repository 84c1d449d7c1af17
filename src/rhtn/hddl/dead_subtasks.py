"""Dead subtasks: ground compound tasks that no decomposition can ever complete.

A method's choice can commit the search to a subtask that cannot be decomposed in any
state, and a depth-first planner learns that only after exhausting every choice in
between. Hiking p26 is the pattern: from ``place0`` the map forks into a dead-end branch
``place1 .. place9`` and the way ``place10 .. place19`` to the goal. ``trip_to2 ?c
place0 place19`` splits the trip at ``?mid``, and the first ``?mid`` the matcher finds is
``place1``: its second half ``trip_to2 ?c place1 place19`` can never be decomposed
(``place19`` is not reachable from ``place1`` by ``next``), but the search walks every
couple in every order up the dead branch before it tries ``place10``.

What is computed, once per problem: the ground instances of each compound task that
*might* be decomposable, a least fixed point over the task hierarchy that keeps only
what never changes. A method instance is kept when its static conditions hold (the
top-level conjuncts of its precondition and ``:constraints`` that are atoms of static
predicates, their negations, and (in)equalities, over variables the analysis binds;
everything else is assumed to hold) and every compound subtask instance it has is kept
(primitive subtasks are assumed executable); a task instance is kept when some method
instance of it is. Three things keep the grounding small: a task one of whose methods
has no static condition and only such tasks as subtasks is kept whole without grounding
(Hiking's ``walk_everyone``, whose first method is ``nop``); an argument that no static
condition reaches through any method (Hiking's couple in ``trip_to2``) is projected out;
and a method variable is bound only where a subtask's kept argument or a checked
condition needs it, from the static facts when a condition names it.

Soundness: if a ground task has a decomposition into an executable plan from some state,
then, by induction on the decomposition tree's height, it is kept: the method applied at
its root had its static conditions true (static facts are the same in every state) and
each compound subtask was decomposed by a lower tree, hence kept; assuming the other
conditions true only keeps more, and a projected-out argument is one on which nothing
checked depends. So a decomposition with a subtask that is not kept can never become
part of a plan, and rejecting it loses no plan. The methods (and ``__top__``) whose
subtasks may be dead are wrapped to reject such decompositions: one set lookup per
compound subtask of theirs, per decomposition; other methods are left as they are.

The grounding gives up (prunes nothing) past ``MAX_BINDINGS`` candidate bindings, and a
task with more than ``MAX_TASK_INSTANCES`` (projected) instances is not analysed.
``build(..., dead_subtasks=False)`` (:func:`rhtn.hddl.problem.build`) leaves it all out,
to measure what it buys.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from rhtn.hddl.compiler import TOP
from rhtn.hddl.conditions import Layout, conjuncts
from rhtn.hddl.model import (
    ROOT_TYPE,
    Atom,
    DomainModel,
    Equal,
    Formula,
    Method,
    Not,
    ProblemModel,
    is_variable,
)
from rhtn.htn.domain import Domain
from rhtn.htn.domain import Method as CompiledMethod
from rhtn.htn.tasks import Task

MAX_BINDINGS = 20_000
"""Candidate bindings the grounding may try, in all, before the analysis gives up."""

MAX_TASK_INSTANCES = 50_000
"""A compound task with more (projected) instances than this is not analysed."""

Values = tuple[int, ...]
Check = Callable[[Values], bool]


@dataclass(frozen=True)
class Condition:
    """A static condition of a method: an atom of a static predicate, or an equality."""

    predicate: str | None  # None for an equality
    terms: tuple[str, ...]
    positive: bool


@dataclass(frozen=True)
class Kept:
    """The analysis' result: for each analysed task, its kept (projected) instances.

    ``positions[name]`` are the argument positions kept in ``instances[name]``' tuples
    (``(name, *values at those positions)``); the others never matter.
    """

    positions: dict[str, tuple[int, ...]]
    instances: dict[str, frozenset[Task]]

    def project(self, task: Task) -> Task:
        """``task`` as ``instances`` hold it (its projected-out arguments dropped)."""
        return (task[0], *(task[1 + i] for i in self.positions[task[0]]))


class _TooLarge(Exception):
    """The grounding went past its budget."""


def kept_instances(
    dm: DomainModel, layout: Layout, max_bindings: int = MAX_BINDINGS,
) -> Kept | None:
    """The ground instances of compound tasks that might be decomposable (module doc).

    Tasks absent from the result (kept whole, or too many instances) are not analysed.
    Returns None when the grounding would try more than ``max_bindings`` bindings.
    """
    whole = _always_decomposable(dm, layout)
    candidates = {name for name in dm.tasks if name not in whole}
    conditions = {m.name: _conditions(m, candidates, layout) for m in dm.methods
                  if m.task.name in candidates}
    positions = _relevant_positions(dm, candidates, conditions)
    analysed = {
        name for name in candidates
        if _count(layout, [dm.tasks[name].parameters[i].types for i in positions[name]])
        <= MAX_TASK_INSTANCES
    }
    instances: list[tuple[Task, tuple[Task, ...]]] = []
    budget = [max_bindings]
    try:
        for method in dm.methods:
            if method.task.name in analysed:
                instances.extend(_ground(method, conditions[method.name], analysed,
                                         positions, layout, budget))
    except _TooLarge:
        return None
    kept = _propagate(instances)
    out: dict[str, set[Task]] = {name: set() for name in analysed}
    for task in kept:
        out[task[0]].add(task)
    return Kept({name: positions[name] for name in analysed},
                {name: frozenset(tasks) for name, tasks in out.items()})


def reject_dead_subtasks(
    domain: Domain, dm: DomainModel, problem: ProblemModel, layout: Layout,
) -> frozenset[str]:
    """Wrap ``domain``'s methods to reject decompositions with a subtask never decomposable.

    Returns the compound tasks some of whose instances are dead (empty: nothing wrapped).
    """
    kept = kept_instances(dm, layout)
    if kept is None:
        return frozenset()
    dead = frozenset(name for name in kept.instances if _has_dead(kept, name, dm, layout))
    if not dead:
        return dead
    risky = {m.name for m in dm.methods if any(s.name in dead for s in m.subtasks)}
    if problem.htn is not None and any(s.name in dead for s in problem.htn.subtasks):
        risky.add(TOP)
    keys = {name: _projector(kept.positions[name]) for name in dead}
    alive = {name: kept.instances[name] for name in dead}
    for task, methods in domain.methods.items():
        if any(m.name in risky for m in methods):
            domain.methods[task] = tuple(
                CompiledMethod(m.task, m.name, _guarded(m.fn, keys, alive))
                if m.name in risky else m for m in methods)
    return dead


def _has_dead(kept: Kept, name: str, dm: DomainModel, layout: Layout) -> bool:
    """True when some instance of ``name`` (of its declared types) is not kept."""
    allowed = [frozenset(layout.objects_of(dm.tasks[name].parameters[i].types))
               for i in kept.positions[name]]
    inside = sum(1 for task in kept.instances[name]
                 if all(v in a for v, a in zip(task[1:], allowed, strict=True)))
    total = 1
    for a in allowed:
        total *= len(a)
    return inside < total


def _projector(positions: tuple[int, ...]) -> Callable[[Task], Task]:
    if positions == tuple(range(len(positions))):
        size = len(positions) + 1
        return lambda task: task[:size]
    return lambda task: (task[0], *(task[1 + i] for i in positions))


def _guarded(
    fn: Callable[..., Any], keys: dict[str, Callable[[Task], Task]],
    alive: dict[str, frozenset[Task]],
) -> Callable[..., Any]:
    """``fn``, rejecting each decomposition with a dead subtask (a list, or a generator)."""
    def lives(tasks: list[Task]) -> bool:
        for task in tasks:
            key = keys.get(task[0])
            if key is not None and key(task) not in alive[task[0]]:
                return False
        return True

    def guarded(state: Any, *args: int) -> Any:
        result = fn(state, *args)
        if result is None or result is False:
            return result
        if type(result) is list:
            return result if lives(result) else None
        return (tasks for tasks in result if lives(tasks))

    guarded.__name__ = getattr(fn, "__name__", "method")
    guarded.__qualname__ = getattr(fn, "__qualname__", guarded.__name__)
    return guarded


# -- the analysis ------------------------------------------------------------------------


def _always_decomposable(dm: DomainModel, layout: Layout) -> set[str]:
    """Tasks every instance of which is kept, found without grounding.

    A task is when one of its methods has no static condition, takes the task's
    arguments as distinct variables of types that admit every argument the task does,
    and has only such tasks as compound subtasks (Hiking's ``walk_everyone``: ``nop``).
    """
    found: set[str] = set()
    changed = True
    while changed:
        changed = False
        for m in dm.methods:
            name = m.task.name
            if name in found or name not in dm.tasks:
                continue
            if any(s.name in dm.tasks and s.name not in found for s in m.subtasks):
                continue
            if any(_condition(f, layout) is not None
                   for f in (*conjuncts(m.precondition), *conjuncts(m.constraints))):
                continue
            args = m.task.args
            if len(set(args)) != len(args) or not all(is_variable(a) for a in args):
                continue
            types = {p.name: p.types for p in m.parameters}
            schema = dm.tasks[name].parameters
            if all(set(layout.objects_of(p.types))
                   <= set(layout.objects_of(types.get(a, (ROOT_TYPE,))))
                   for a, p in zip(args, schema, strict=True)):
                found.add(name)
                changed = True
    return found


def _condition(formula: Formula, layout: Layout) -> Condition | None:
    """The static condition ``formula`` is, or None for one the analysis assumes true."""
    positive = True
    if isinstance(formula, Not):
        positive, formula = False, formula.formula
    if isinstance(formula, Atom) and layout.is_rigid(formula.predicate):
        return Condition(formula.predicate, formula.args, positive)
    if isinstance(formula, Equal):
        return Condition(None, (formula.left, formula.right), positive)
    return None


def _conditions(method: Method, candidates: set[str], layout: Layout) -> list[Condition]:
    """The method's static conditions on variables of its task or compound subtasks."""
    seen = {t for s in (method.task, *(s for s in method.subtasks if s.name in candidates))
            for t in s.args}
    out = []
    for formula in (*conjuncts(method.precondition), *conjuncts(method.constraints)):
        found = _condition(formula, layout)
        if (found is not None
                and all(t in seen if is_variable(t) else t in layout.object_id
                        for t in found.terms)):
            out.append(found)
    return out


def _relevant_positions(
    dm: DomainModel, candidates: set[str], conditions: dict[str, list[Condition]],
) -> dict[str, tuple[int, ...]]:
    """Per task, the argument positions some checked condition depends on (least point).

    A position is relevant when, in some method, its term is a constant or a repeated
    variable, a condition names it, or it goes to a relevant position of a subtask.
    """
    relevant: dict[str, set[int]] = {name: set() for name in candidates}
    changed = True
    while changed:
        changed = False
        for m in dm.methods:
            name = m.task.name
            if name not in candidates:
                continue
            used = {t for c in conditions[m.name] for t in c.terms}
            for s in m.subtasks:
                if s.name in candidates:
                    used.update(s.args[j] for j in relevant[s.name])
            args = m.task.args
            for i, t in enumerate(args):
                if i in relevant[name]:
                    continue
                if not is_variable(t) or args.count(t) > 1 or t in used:
                    relevant[name].add(i)
                    changed = True
    return {name: tuple(sorted(found)) for name, found in relevant.items()}


def _count(layout: Layout, types: Sequence[Sequence[str]]) -> int:
    n = 1
    for t in types:
        n *= len(layout.objects_of(t))
    return n


def _ground(
    method: Method, conditions: list[Condition], analysed: set[str],
    positions: dict[str, tuple[int, ...]], layout: Layout, budget: list[int],
) -> list[tuple[Task, tuple[Task, ...]]]:
    """The method's instances: (projected task instance, projected subtask instances)."""
    ids = layout.object_id
    subtasks = [s for s in method.subtasks if s.name in analysed]
    head_terms = [method.task.args[i] for i in positions[method.task.name]]
    sub_terms = [[s.args[j] for j in positions[s.name]] for s in subtasks]
    needed = list(dict.fromkeys(
        t for t in (*head_terms, *(t for terms in sub_terms for t in terms),
                    *(t for c in conditions for t in c.terms))
        if is_variable(t)))
    at = {v: k for k, v in enumerate(needed)}
    types = {p.name: p.types for p in method.parameters}
    checks: list[list[Check]] = [[] for _ in needed]
    sources: list[tuple[dict[Values, list[int]], Callable[[Values], Values]] | None] = [
        None] * len(needed)
    for c in conditions:
        spots = [at[t] for t in c.terms if is_variable(t)]
        check = _check(c, at, ids, layout)
        if not spots:  # on constants alone: decided here
            if not check(()):
                return []
            continue
        last = max(spots)
        if c.predicate is not None and c.positive and sources[last] is None:
            sources[last] = _source(c, needed[last], at, ids, layout)
        checks[last].append(check)
    partial: list[Values] = [()]
    for k, variable in enumerate(needed):
        domain = layout.objects_of(types.get(variable, (ROOT_TYPE,)))
        allowed = frozenset(domain)
        source, level_checks = sources[k], checks[k]
        grown: list[Values] = []
        for values in partial:
            if source is None:
                options: Sequence[int] = domain
            else:
                index, key = source
                options = [v for v in index.get(key(values), ()) if v in allowed]
            budget[0] -= len(options)
            if budget[0] < 0:
                raise _TooLarge
            for v in options:
                extended = (*values, v)
                if all(check(extended) for check in level_checks):
                    grown.append(extended)
        partial = grown
    head = _builder(method.task.name, head_terms, at, ids)
    subs = [_builder(s.name, terms, at, ids) for s, terms in zip(subtasks, sub_terms,
                                                                  strict=True)]
    return [(head(values), tuple(dict.fromkeys(sub(values) for sub in subs)))
            for values in partial]


def _builder(name: str, terms: Sequence[str], at: dict[str, int], ids: dict[str, int]
             ) -> Callable[[Values], Task]:
    """Builds ``(name, *values of terms)`` from an assignment."""
    if all(is_variable(t) for t in terms):
        spots = [at[t] for t in terms]
        return lambda values: (name, *[values[k] for k in spots])
    fixed = [(at[t], 0) if is_variable(t) else (-1, ids[t]) for t in terms]
    return lambda values: (name, *[values[k] if k >= 0 else c for k, c in fixed])


def _check(c: Condition, at: dict[str, int], ids: dict[str, int], layout: Layout) -> Check:
    """The condition on an assignment (read once its last variable is bound)."""
    getters = [_getter(t, at, ids) for t in c.terms]
    positive = c.positive
    if c.predicate is None:
        left, right = getters
        return lambda values: (left(values) == right(values)) is positive
    facts = layout.rigid(c.predicate)
    return lambda values: (tuple(g(values) for g in getters) in facts) is positive


def _getter(term: str, at: dict[str, int], ids: dict[str, int]) -> Callable[[Values], int]:
    if is_variable(term):
        k = at[term]
        return lambda values: values[k]
    value = ids[term]
    return lambda values: value


def _source(
    c: Condition, variable: str, at: dict[str, int], ids: dict[str, int], layout: Layout,
) -> tuple[dict[Values, list[int]], Callable[[Values], Values]]:
    """``variable``'s candidates: the facts of ``c``'s atom, indexed by its other terms."""
    assert c.predicate is not None
    spot = c.terms.index(variable)
    others = [(i, _getter(t, at, ids)) for i, t in enumerate(c.terms) if t != variable]
    index: dict[Values, list[int]] = {}
    for fact in layout.rigid(c.predicate):
        index.setdefault(tuple(fact[i] for i, _ in others), []).append(fact[spot])
    getters = [g for _, g in others]
    return index, lambda values: tuple(g(values) for g in getters)


def _propagate(instances: list[tuple[Task, tuple[Task, ...]]]) -> set[Task]:
    """The least set of heads closed under "every subtask kept": unit propagation."""
    kept: set[Task] = set()
    waiting: dict[Task, list[int]] = {}
    missing: list[int] = []
    ready: list[Task] = []
    for i, (head, subs) in enumerate(instances):
        missing.append(len(subs))
        if not subs:
            ready.append(head)
        for sub in subs:
            waiting.setdefault(sub, []).append(i)
    while ready:
        head = ready.pop()
        if head in kept:
            continue
        kept.add(head)
        for i in waiting.get(head, ()):
            missing[i] -= 1
            if missing[i] == 0:
                ready.append(instances[i][0])
    return kept

