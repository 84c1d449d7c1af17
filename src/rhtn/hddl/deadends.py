"""Dead ends: a goal literal that no action still to come can make true.

Some predicates move one way only: no action adds ``(goal_on ?b ?d)`` (Multiarm-Blocksworld
only deletes it), none deletes what it only adds. A literal over such a predicate that is
false now stays false. When every action that could achieve a false goal literal needs,
to be in a plan at all, such a literal that is false now (in its own precondition, or in
the precondition of a method that must introduce it), the goal can no longer be reached
and the branch is a dead end, however many choices lie below it.

What an action *needs* is computed once from the domain: for every task (primitive or
compound), the alternatives of monotone literals that hold wherever it can appear, one
alternative per place it appears (a method's subtask), made of that method's monotone
precondition literals and, when the method's own task has one alternative, that task's;
each literal's arguments are the task's own parameters, constants, or anything. A task
of the problem's ``:htn`` needs nothing; a task that appears nowhere, never runs.

The check is only sound where no method is half done: a literal a method checked when it
was expanded may have been deleted by its earlier subtasks while a later one (the
achiever) waits in the task list. So it runs only when a *tail* task is expanded: a
compound task that appears only as the last subtask of tail tasks' methods or in the
``:htn``. Then the rest of the task list is this task and the top-level tasks after it,
all still to be expanded, so every achiever to come is introduced from now on.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

from rhtn.hddl.compiler import State
from rhtn.hddl.conditions import Layout, conjuncts, ground_literals
from rhtn.hddl.model import (
    Atom,
    DomainModel,
    Formula,
    Method,
    Not,
    ProblemModel,
    Subtask,
    is_variable,
)
from rhtn.htn.domain import Domain
from rhtn.htn.domain import Method as CompiledMethod

Term = int | str | None
"""A guard's argument: the task's parameter at that position, a constant, or anything."""
Guard = tuple[str, bool, tuple[Term, ...]]
"""A monotone literal a task needs: (predicate, True when it must hold, arguments)."""
Alternative = tuple[Guard, ...]
"""Guards that hold together wherever a task appears in one place."""
Needs = tuple[Alternative, ...] | None
"""A task's alternatives (empty: it never runs), or None: it needs nothing."""


def one_way_predicates(dm: DomainModel) -> tuple[frozenset[str], frozenset[str]]:
    """The predicates no action adds, and those no action deletes (static ones in both)."""
    added = {lit.atom.predicate for a in dm.actions.values() for lit in a.effects if lit.positive}
    deleted = {lit.atom.predicate for a in dm.actions.values() for lit in a.effects
               if not lit.positive}
    names = frozenset(dm.predicates)
    return names - added, names - deleted


def task_needs(dm: DomainModel, problem: ProblemModel) -> dict[str, Needs]:
    """For every action and compound task, the monotone literals it needs (see the module)."""
    never_added, never_deleted = one_way_predicates(dm)
    places: dict[str, list[tuple[Method, Subtask]]] = {}
    for method in dm.methods:
        for sub in method.subtasks:
            places.setdefault(sub.name, []).append((method, sub))
    top = {sub.name for sub in problem.htn.subtasks} if problem.htn is not None else set()
    memo: dict[str, Needs] = {}
    busy: set[str] = set()

    def guards(formula: Formula, args: Sequence[str]) -> list[Guard]:
        out = []
        for part in conjuncts(formula):
            positive = not isinstance(part, Not)
            atom = part.formula if isinstance(part, Not) else part
            if not isinstance(atom, Atom):
                continue
            if atom.predicate not in (never_added if positive else never_deleted):
                continue
            out.append((atom.predicate, positive, tuple(_term(t, args) for t in atom.args)))
        return out

    def need(name: str) -> Needs:
        if name in memo:
            return memo[name]
        if name in top:
            memo[name] = None  # a top-level task runs unconditionally
            return None
        if name in busy:
            return None  # a cycle: nothing known for sure
        busy.add(name)
        alternatives: list[Alternative] = []
        unconditional = False
        for method, sub in places.get(name, ()):
            own = guards(method.precondition, sub.args)
            parent = need(method.task.name)
            if parent is not None and not parent:
                continue  # the method's task never runs, nor does this subtask
            if parent is not None and len(parent) == 1:
                own.extend(_lift(g, method.task.args, sub.args) for g in parent[0])
            if not own:
                unconditional = True
                break
            alternatives.append(tuple(dict.fromkeys(own)))
        busy.discard(name)
        result: Needs = None if unconditional else tuple(dict.fromkeys(alternatives))
        action = dm.actions.get(name)
        if action is not None:
            own_pre = tuple(guards(action.precondition, [p.name for p in action.parameters]))
            if own_pre:
                result = ((own_pre,) if result is None
                          else tuple(tuple(dict.fromkeys(alt + own_pre)) for alt in result))
        memo[name] = result
        return result

    for name in (*dm.actions, *dm.tasks):
        need(name)
    return memo


def _term(term: str, args: Sequence[str]) -> Term:
    """A method's term as seen from the subtask with ``args``: its position, or anything."""
    if not is_variable(term):
        return term
    return args.index(term) if term in args else None


def _lift(guard: Guard, task_args: Sequence[str], sub_args: Sequence[str]) -> Guard:
    """A guard of a method's task, as seen from one of its subtasks."""
    predicate, positive, terms = guard
    out: list[Term] = []
    for t in terms:
        if isinstance(t, int):
            out.append(_term(task_args[t], sub_args))
        else:
            out.append(t)
    return predicate, positive, tuple(out)


def tail_tasks(dm: DomainModel, problem: ProblemModel) -> frozenset[str]:
    """The compound tasks that appear only as the last subtask of tail tasks' methods, or
    in the problem's ``:htn`` (the greatest such set)."""
    if problem.htn is None:
        return frozenset()
    candidates = set(dm.tasks)
    changed = True
    while changed:
        changed = False
        for method in dm.methods:
            for k, sub in enumerate(method.subtasks):
                if sub.name not in candidates:
                    continue
                last = k == len(method.subtasks) - 1
                if not last or method.task.name not in candidates:
                    candidates.discard(sub.name)
                    changed = True
    top = {sub.name for sub in problem.htn.subtasks}
    used = top | {sub.name for m in dm.methods for sub in m.subtasks}
    return frozenset(t for t in candidates if t in used)


DeadTest = Callable[[State], bool]
Fact = tuple[int, ...]
GroundGuard = tuple[int, bool, tuple[int | None, ...]]
"""A guard on the state: (table, True when a fact must be there, ids; None for anything)."""


def compile_dead_end(
    dm: DomainModel, problem: ProblemModel, layout: Layout
) -> DeadTest | None:
    """A test ``state -> True`` when some goal literal can no longer be made true, or None
    when no goal literal can be found out that way.

    Most goal literals have one achiever needing one ground literal (``(on b d)`` needs
    ``(goal_on b d)``); they are decided together by set operations on the two tables,
    and the literals whose guard is gone are recomputed only when the guard's table
    changed (an action shares the tables it does not change), so that a goal of
    thousands of literals costs a subset test, not a loop, per check.
    """
    needs = task_needs(dm, problem)
    paired: dict[tuple[int, bool, int, bool], dict[Fact, list[Fact]]] = {}
    shared: dict[tuple[tuple[GroundGuard, ...], ...], list[tuple[int, Fact, bool]]] = {}
    for atom, positive in ground_literals(problem.goal, layout):
        ways = _achievers(dm, atom, positive, needs, layout)
        if ways is None:
            continue  # some achiever needs nothing monotone: never dead
        table = layout.table[atom.predicate]
        fact = tuple(layout.object_id[t] for t in atom.args)
        if len(ways) == 1 and len(ways[0]) == 1 and None not in ways[0][0][2]:
            guard_table, must, guard = ways[0][0]
            group = paired.setdefault((table, positive, guard_table, must), {})
            group.setdefault(guard, []).append(fact)  # type: ignore[arg-type]
        else:
            key = tuple(tuple(way) for way in ways)
            shared.setdefault(key, []).append((table, fact, positive))
    tests = [_paired_test(*key, pairs) for key, pairs in paired.items()]
    tests.extend(_shared_test(ways, literals) for ways, literals in shared.items())
    if not tests:
        return None
    if len(tests) == 1:
        return tests[0]
    return lambda state: any(t(state) for t in tests)


def _paired_test(
    table: int, positive: bool, guard_table: int, must: bool,
    pairs: dict[Fact, list[Fact]],
) -> DeadTest:
    """Dead when a goal fact whose one guard is gone is not (is, for a negative literal)
    in ``table``; the goal facts with their guard gone are cached per guard table."""
    guards = frozenset(pairs)
    cache: list[Any] = [None, frozenset()]

    def gone(state: State) -> frozenset[tuple[int, ...]]:
        facts = state[guard_table]
        if facts is not cache[0]:
            lost = guards - facts if must else guards & facts
            cache[0] = facts
            cache[1] = frozenset(f for g in lost for f in pairs[g])
        return cache[1]

    if positive:
        return lambda state: not gone(state) <= state[table]
    return lambda state: not gone(state).isdisjoint(state[table])


def _shared_test(
    ways: tuple[tuple[GroundGuard, ...], ...], literals: list[tuple[int, Fact, bool]]
) -> DeadTest:
    """Dead when the goal literals that share these ``ways`` are not all true and no way
    may still hold (Childsnack: every ``(served ?c)`` needs some sandwich not made yet):
    the ways are tested once for all of them, the literals by a subset test per table."""
    tests = [[_state_test(g) for g in way] for way in ways]
    wanted: dict[tuple[int, bool], set[Fact]] = {}
    for table, fact, positive in literals:
        wanted.setdefault((table, positive), set()).add(fact)
    groups = [(table, positive, frozenset(facts)) for (table, positive), facts in wanted.items()]

    def dead(state: State) -> bool:
        for table, positive, facts in groups:
            if facts <= state[table] if positive else facts.isdisjoint(state[table]):
                continue  # every literal holds now
            return not any(all(g(state) for g in way) for way in tests)
        return False

    return dead


StateTest = Callable[[State], bool]


def _achievers(
    dm: DomainModel, goal: Atom, positive: bool, needs: dict[str, Needs], layout: Layout
) -> list[list[GroundGuard]] | None:
    """The ways ``goal`` (made true if ``positive``, else false) can still come about, each
    the guards its needs put on the state (those on static predicates decided here);
    None when one way needs nothing."""
    ways: list[list[GroundGuard]] = []
    for action in dm.actions.values():
        params = [p.name for p in action.parameters]
        for lit in action.effects:
            if lit.atom.predicate != goal.predicate or lit.positive != positive:
                continue
            binding = _unify(lit.atom.args, goal.args, params)
            if binding is None:
                continue
            alternatives = needs.get(action.name)
            if alternatives is None:
                return None
            for alternative in alternatives:
                way: list[GroundGuard] = []
                for predicate, must, terms in alternative:
                    args = tuple(binding.get(t) if isinstance(t, int) else t for t in terms)
                    guard = _ground_guard(predicate, must, args, layout)
                    if guard is False:
                        break
                    if guard is not True:
                        way.append(guard)
                else:
                    if not way:
                        return None
                    ways.append(list(dict.fromkeys(way)))
    return ways


def _unify(
    effect_args: Sequence[str], goal_args: Sequence[str], params: Sequence[str]
) -> dict[int, str] | None:
    """The action's parameters (by position) an effect's arguments fix to the goal's."""
    binding: dict[int, str] = {}
    for term, value in zip(effect_args, goal_args, strict=True):
        if not is_variable(term):
            if term != value:
                return None
            continue
        pos = params.index(term)
        if binding.setdefault(pos, value) != value:
            return None
    return binding


def _ground_guard(
    predicate: str, must: bool, args: tuple[str | None, ...], layout: Layout
) -> GroundGuard | bool:
    """A guard on the state, or whether it may hold when that is known now (a static
    predicate, or a negative guard with an argument left open, which cannot be refuted)."""
    ids = tuple(None if a is None else layout.object_id.get(a, -1) for a in args)
    ground = None not in ids
    if predicate not in layout.table:
        facts: Any = layout.rigid(predicate)
        if ground:
            return (ids in facts) is must
        if not must:
            return True
        bound = tuple(i for i, v in enumerate(ids) if v is not None)
        return tuple(v for v in ids if v is not None) in layout.static_index(predicate, bound)
    if not ground and not must:
        return True
    return layout.table[predicate], must, ids


def _state_test(guard: GroundGuard) -> StateTest:
    """A test that a guard on the state may still hold."""
    index, must, ids = guard
    if None not in ids:
        fact = ids
        if must:
            return lambda state: fact in state[index]
        return lambda state: fact not in state[index]
    if all(i is None for i in ids):
        return lambda state: bool(state[index])  # any fact at all will do
    return lambda state: any(_matches(f, ids) for f in state[index])


def _matches(fact: tuple[int, ...], pattern: tuple[int | None, ...]) -> bool:
    return all(p is None or p == v for p, v in zip(pattern, fact, strict=True))


def add_dead_end_checks(
    domain: Domain, dm: DomainModel, problem: ProblemModel, layout: Layout
) -> bool:
    """Make every method of every tail task fail in a dead-end state (see the module).

    Returns False (and changes nothing) when there is nothing to check.
    """
    tails = [t for t in tail_tasks(dm, problem) if domain.methods.get(t)]
    if not tails:
        return False
    dead = compile_dead_end(dm, problem, layout)
    if dead is None:
        return False
    last: list[Any] = [None, False]

    def is_dead(state: State) -> bool:
        # The methods of one task are tried in turn in the same state: decide it once.
        if state is not last[0]:
            last[0] = state
            last[1] = dead(state)
        return bool(last[1])

    for task in tails:
        domain.methods[task] = tuple(
            CompiledMethod(m.task, m.name, _guarded(m.fn, is_dead)) for m in domain.methods[task]
        )
    return True


def _guarded(fn: Callable[..., Any], is_dead: Callable[[State], bool]) -> Callable[..., Any]:
    def method(state: State, *args: int) -> Any:
        if is_dead(state):
            return None
        return fn(state, *args)
    method.__name__ = getattr(fn, "__name__", "method")
    method.__qualname__ = getattr(fn, "__qualname__", "method")
    return method

