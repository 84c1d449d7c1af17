"""Compile an HDDL domain and problem, once, into an :class:`rhtn.Domain` of closures.

The result plans with the core planner (:func:`rhtn.find_plan`, :func:`rhtn.decompose`)
and the online :class:`rhtn.Agent` like any domain written in Python:

- **Objects** become small ints (declaration order), so facts hash fast and the search
  is deterministic from run to run.
- **The state** (:class:`State`) is a tuple holding one frozenset of argument tuples per
  *dynamic* predicate (one that some action changes). Predicates no action changes are
  *static*: they live in the compiled closures as precomputed sets and indexes on their
  bound arguments, never in the state. An action copies only the tables it changes.
- **Actions** are closures ``fn(state, *args) -> State | None`` checking the argument
  types, the compiled precondition, then applying deletes before adds.
- **Methods** are closures ``fn(state, *args)``: the task's arguments bind the method's
  parameters; the others are bound by matching the precondition (and ``:constraints``)
  against the state. One binding gives a list of subtasks; several give a generator
  whose bindings the planner tries lazily, one per choice (see
  :mod:`rhtn.htn.planner`). A parameter that only a primitive subtask uses is bound by
  that action's precondition: when the subtask comes first, right away; otherwise when
  the subtask is reached, through a small *binder* task ``__bind__ACTION__MASK`` whose
  generator method yields the ground action. A parameter nothing binds is enumerated by
  its type.
- **Pull-up** (:mod:`rhtn.hddl.pullup`): a method also checks, in its own state, the
  literals a later subtask needs (through compound subtasks' entry conditions) that no
  action the earlier subtasks can run makes true, type-aware; they bind what would
  otherwise be enumerated, or become ``exists`` tests; a disjunction over static
  predicates becomes a derived relation the matcher binds with
  (:attr:`rhtn.hddl.conditions.Layout.derived`).
- The problem's ``:htn`` becomes the method of a task ``__top__`` (its ``:parameters``
  bound like a method's), and its goal a last task ``__goal__`` that applies only where
  the goal holds, so the planner backtracks until it does.
- Recursive compound tasks are marked for the planner's revisit pruning ("dejavu",
  :attr:`rhtn.Domain.revisit_tasks`): a task met again on its own branch in the same
  state is not decomposed again; and (``remember_visits``) neither is one met again
  anywhere with the same rest of the task list in an equal state: symmetric bindings
  (walking couples in another order, say) then cost one search, not one each; and
  (``remember_failures``, see :mod:`rhtn.htn.revisits`) neither is one whose search
  from an equal state failed before, under ancestors that are on the branch again.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from itertools import product
from typing import Any

from rhtn.hddl.conditions import (
    Env,
    Layout,
    Test,
    compile_matcher,
    compile_test,
    conjuncts,
    free_variables,
    getter,
)
from rhtn.hddl.model import (
    ROOT_TYPE,
    TRUE,
    Action,
    And,
    Atom,
    DomainModel,
    Equal,
    Exists,
    Forall,
    Formula,
    Imply,
    Method,
    Not,
    Or,
    Parameter,
    ProblemModel,
    Subtask,
    is_variable,
)
from rhtn.hddl.pullup import PullUp
from rhtn.htn.domain import Domain
from rhtn.htn.tasks import Task

TOP = "__top__"
"""The synthetic task whose one method is the problem's initial task network."""
GOAL = "__goal__"
"""The synthetic last task that applies only where the problem's goal holds."""
BINDER_PREFIX = "__bind__"
"""Prefix of the synthetic tasks that bind a primitive subtask's free parameters."""
DERIVED_LIMIT = 20_000
"""The most combinations of objects a derived relation is computed over."""


def is_synthetic(name: str) -> bool:
    """True for a task the compiler made up (never a name HDDL allows: it starts with ``_``)."""
    return name.startswith("__")


class State(tuple):
    """A compiled HDDL state: one frozenset of argument tuples per dynamic predicate.

    The last item is the state's hash, kept up to date by every action from the facts it
    adds and deletes (the XOR of one hash per fact), so that the planner's revisit
    pruning hashes a state in constant time, however many facts it holds. It is
    immutable; :meth:`rhtn.hddl.Problem.facts` names its facts.
    """

    __slots__ = ()

    def __hash__(self) -> int:
        return self[-1]

    def tables(self) -> tuple[frozenset[tuple[int, ...]], ...]:
        """The fact tables, one per dynamic predicate (without the hash)."""
        return tuple(self[:-1])


def fact_hash(index: int, fact: tuple[int, ...]) -> int:
    """The hash one fact of table ``index`` adds to its state's hash."""
    return hash((index, fact))


class Compiled:
    """What :func:`compile_problem` produces: the domain, the initial state and tasks."""

    def __init__(
        self, domain: Domain, state: State, tasks: list[Task], layout: Layout,
        objects: tuple[str, ...], revisit_tasks: frozenset[str],
    ) -> None:
        self.domain = domain
        self.state = state
        self.tasks = tasks
        self.layout = layout
        self.objects = objects
        self.revisit_tasks = revisit_tasks


def compile_problem(
    domain_model: DomainModel,
    problem: ProblemModel,
    *,
    dejavu: bool = True,
    first_action: bool = True,
    static_subtasks: bool = True,
    static_predicates: bool = True,
    index_static: bool = True,
    memo: bool = True,
    pullup: bool = True,
    failure_memo: bool = True,
) -> Compiled:
    """Compile ``domain_model`` and ``problem`` into closures (see the module docstring).

    The switches exist to measure what each choice buys: ``dejavu=False`` turns the
    revisit pruning off; ``first_action=False`` stops matching a method's first
    primitive subtask's precondition with the method's own (then it only binds that
    subtask's free parameters); ``static_subtasks=False`` stops checking the static part
    of later primitive subtasks' preconditions when the method is expanded;
    ``static_predicates=False`` keeps every predicate in the state, as if every one were
    dynamic; ``index_static=False`` scans a static predicate's facts instead of looking
    up an index on the bound arguments; ``memo=False`` stops remembering, across
    branches, where a recursive task was met (see :attr:`rhtn.Domain.remember_visits`);
    ``pullup=False`` stops checking, in a method's own state, the literals of later
    subtasks that nothing in between can make true (see :mod:`rhtn.hddl.pullup`);
    ``failure_memo=False`` stops remembering where a recursive task's search failed (see
    :attr:`rhtn.Domain.remember_failures`).
    """
    compiler = _Compiler(domain_model, problem, first_action, static_subtasks, pullup)
    compiled = compiler.run(dejavu, static_predicates, index_static)
    compiled.domain.remember_visits = memo and bool(compiled.revisit_tasks)
    compiled.domain.remember_failures = failure_memo and bool(compiled.revisit_tasks)
    return compiled


class _Compiler:
    def __init__(
        self, domain_model: DomainModel, problem: ProblemModel, first_action: bool,
        static_subtasks: bool, pullup: bool,
    ) -> None:
        self.pull_up = pullup
        self.pullup: PullUp | None = None
        self.merge_first = first_action
        self.merge_static = static_subtasks
        self.dm = domain_model
        self.pm = problem
        self.domain = Domain(domain_model.name or "hddl")
        self.binders: dict[tuple[str, tuple[int, ...]], str] = {}

    # -- layout -------------------------------------------------------------------------

    def run(self, dejavu: bool, static_predicates: bool, index_static: bool) -> Compiled:
        dm, pm = self.dm, self.pm
        objects = tuple(pm.objects)
        object_id = {name: i for i, name in enumerate(objects)}
        of_type: dict[str, list[int]] = {ROOT_TYPE: list(range(len(objects)))}
        for name, type_name in pm.objects.items():
            for t in dm.supertypes(type_name):
                if t != ROOT_TYPE:
                    of_type.setdefault(t, []).append(object_id[name])
        for t in dm.types:
            of_type.setdefault(t, [])
        changed = {lit.atom.predicate for a in dm.actions.values() for lit in a.effects}
        if not static_predicates:
            changed = set(dm.predicates)
        table = {p: i for i, p in enumerate(p for p in dm.predicates if p in changed)}
        facts: dict[str, set[tuple[int, ...]]] = {p: set() for p in dm.predicates}
        for atom in pm.init:
            facts[atom.predicate].add(tuple(object_id[t] for t in atom.args))
        static = {p: frozenset(f) for p, f in facts.items() if p not in table}
        self.layout = layout = Layout(
            table=table,
            static=static,
            object_id=object_id,
            of_type={t: tuple(ids) for t, ids in of_type.items()},
            predicate_types={},
            _indexes={},
            indexed=index_static,
            initial={p: frozenset(facts[p]) for p in table},
        )
        layout.predicate_types = {
            p.name: tuple(frozenset(layout.objects_of(q.types)) for q in p.parameters)
            for p in dm.predicates.values()
        }
        code = 0
        for p, index in table.items():
            for fact in facts[p]:
                code ^= fact_hash(index, fact)
        state = State((*(frozenset(facts[p]) for p in table), code))
        self.all_objects = frozenset(range(len(objects)))
        if self.pull_up:
            self.pullup = PullUp(dm, layout)

        for action in dm.actions.values():
            self.domain.add_action(self._action(action), name=action.name)
        for task in dm.tasks:
            # Every declared compound task is a task of the domain, even one with no method.
            self.domain.methods.setdefault(task, ())
        for method in dm.methods:
            self.domain.add_method(method.task.name, self._method(method), name=method.name)

        tasks: list[Task] = []
        if pm.htn is not None:
            top = Method(TOP, pm.htn.parameters, Subtask(None, TOP, ()), TRUE,
                         pm.htn.constraints, pm.htn.subtasks, pm.htn.line)
            self.domain.add_method(TOP, self._method(top), name=TOP)
            tasks.append((TOP,))
        if pm.goal != TRUE:
            goal = compile_test(pm.goal, {}, layout)
            self.domain.add_method(
                GOAL, lambda state: [] if goal(state, ()) else None, name=GOAL
            )
            tasks.append((GOAL,))
        revisit = _recursive_tasks(dm) if dejavu else frozenset()
        self.domain.revisit_tasks = revisit
        return Compiled(self.domain, state, tasks, layout, objects, revisit)

    def _allowed(self, types: Sequence[str]) -> frozenset[int] | None:
        """The object ids a parameter of ``types`` admits, or None when that is all of them."""
        allowed = frozenset(self.layout.objects_of(types))
        return None if allowed == self.all_objects else allowed

    # -- actions ------------------------------------------------------------------------

    def _action(self, action: Action) -> Callable[..., Any]:
        layout = self.layout
        slots = {p.name: i for i, p in enumerate(action.parameters)}
        type_checks = [(i, a) for i, p in enumerate(action.parameters)
                       if (a := self._allowed(p.types)) is not None]
        pre = compile_test(action.precondition, slots, layout)
        changes: dict[int, tuple[list[Any], list[Any]]] = {}
        for literal in action.effects:
            index = layout.table[literal.atom.predicate]
            dels, adds = changes.setdefault(index, ([], []))
            (adds if literal.positive else dels).append(getter(literal.atom.args, slots, layout))
        effects = [(index, dels, adds) for index, (dels, adds) in sorted(changes.items())]

        def act(state: State, *args: int) -> State | None:
            for i, allowed in type_checks:
                if args[i] not in allowed:
                    return None
            if not pre(state, args):
                return None
            new = list(state)
            code = state[-1]
            for index, dels, adds in effects:
                facts = set(state[index])
                for get in dels:
                    fact = get(args)
                    if fact in facts:
                        facts.remove(fact)
                        code ^= hash((index, fact))
                for get in adds:
                    fact = get(args)
                    if fact not in facts:
                        facts.add(fact)
                        code ^= hash((index, fact))
                new[index] = frozenset(facts)
            new[-1] = code
            return State(new)

        act.__name__ = action.name
        act.__qualname__ = f"hddl action {action.name}"
        return act

    # -- methods ------------------------------------------------------------------------

    def _method(self, method: Method) -> Callable[..., Any]:
        dm, layout = self.dm, self.layout
        params = {p.name: p for p in method.parameters}
        schema = dm.tasks.get(method.task.name)
        slots: dict[str, int] = {}
        eq_checks: list[tuple[int, int]] = []
        const_checks: list[tuple[int, int]] = []
        type_checks: list[tuple[int, frozenset[int]]] = []
        for pos, term in enumerate(method.task.args):
            if not is_variable(term):
                const_checks.append((pos, layout.object_id[term]))
                slots[f"#{pos}"] = pos
            elif term in slots:
                eq_checks.append((pos, slots[term]))
                slots[f"#{pos}"] = pos
            else:
                slots[term] = pos
                allowed = self._allowed(params[term].types)
                if allowed is not None and schema is not None:
                    declared = frozenset(layout.objects_of(schema.parameters[pos].types))
                    if not declared <= allowed:
                        type_checks.append((pos, allowed))
        formulas: list[Formula] = [method.precondition, method.constraints]
        mentioned = set(slots)
        for f in formulas:
            mentioned |= free_variables(f)
        free = [v for v in params if v not in mentioned]
        subtasks = list(method.subtasks)
        # A first primitive subtask runs in this very state: its precondition binds its
        # free parameters and prunes bindings under which it would fail anyway.
        if subtasks and subtasks[0].name in dm.actions and self.merge_first:
            first = subtasks[0]
            formulas.append(_instantiate(dm.actions[first.name], first.args))
            free = [v for v in free if v not in first.args]
        elif subtasks and subtasks[0].name in dm.actions:
            first = subtasks[0]
            if any(t in free for t in first.args):
                formulas.append(_instantiate(dm.actions[first.name], first.args))
                free = [v for v in free if v not in first.args]
        # Static facts never change: the static part of every later primitive subtask's
        # precondition can be checked (and bind) right here, once for the whole method.
        if self.merge_static:
            for sub in subtasks[1:]:
                if sub.name in dm.actions:
                    static = self._static_part(_instantiate(dm.actions[sub.name], sub.args))
                    if static:
                        formulas.extend(static)
                        free = [v for v in free
                                if not any(v in free_variables(f) for f in static)]
        deferred: dict[int, list[str]] = {}
        for var in free:
            uses = [k for k, sub in enumerate(subtasks) if var in sub.args]
            if not uses:
                continue  # a parameter nothing uses: any object will do, none is needed
            (k, *more) = uses
            sub = subtasks[k]
            if not more and sub.name in dm.actions and sub.args.count(var) == 1:
                deferred.setdefault(k, []).append(var)
        deferred_vars = {v for vs in deferred.values() for v in vs}
        if self.pullup is not None:
            formulas.extend(self._pulled_up(method, formulas, deferred_vars))
        used = {t for sub in subtasks for t in sub.args}
        for f in formulas:
            used |= free_variables(f)
        to_bind = [params[v] for v in params
                   if v not in slots and v not in deferred_vars and v in used]
        matcher, head, slots = compile_matcher(formulas, slots, to_bind, layout)
        builders = [self._builder(sub, slots, k in deferred) for k, sub in enumerate(subtasks)]
        return _method_closure(method.name, eq_checks, const_checks, type_checks, head,
                               matcher, builders)

    def _pulled_up(
        self, method: Method, formulas: list[Formula], deferred: set[str]
    ) -> list[Formula]:
        """The later subtasks' literals this method can decide in its own state.

        What the first subtask needs holds here by definition; a later one's literal
        when no action the subtasks before it can run makes it true (see
        :mod:`rhtn.hddl.pullup`). Literals over the method's variables join the match
        (so they bind what would otherwise be enumerated by type); those that mention
        a parameter bound later by a binder, or a variable of a subtask's own method,
        become an ``exists`` test, so that no new choice point appears.
        """
        pull = self.pullup
        assert pull is not None
        types: dict[str, tuple[str, ...]] = {p.name: p.types for p in method.parameters}
        have = {f for g in formulas for f in conjuncts(g)}
        picked: list[Formula] = []
        existential: set[str] = set(deferred)
        for k, sub in enumerate(method.subtasks):
            if k == 0 and sub.name in self.dm.actions:
                continue  # the first action's precondition is the first-action match's
            entry = pull.subtask_entry(sub)
            if entry is None:
                continue
            types.update(entry.existential)
            existential |= entry.existential.keys()
            between = pull.actions_of(method.subtasks[:k])
            for f in entry.literals:
                if f not in have and (k == 0 or pull.is_stable(f, types, between)):
                    have.add(f)
                    picked.append(f)
        picked = [self._derived(f, types) for f in picked]
        direct = [f for f in picked if not free_variables(f) & existential]
        return direct + _existential_groups(
            [f for f in picked if free_variables(f) & existential], existential, types)

    def _derived(self, formula: Formula, types: dict[str, tuple[str, ...]]) -> Formula:
        """``formula`` as an atom of a derived relation, when static facts decide it.

        A disjunction or ``exists`` over static predicates (what a compound task with
        several methods pulls up) is a test that cannot bind; its satisfying tuples,
        computed once here, make a relation the matcher enumerates through an index
        like a static predicate, so it binds its variables instead of checking every
        combination. Kept as it is when it has a dynamic atom or too many combinations.
        """
        if isinstance(formula, Atom | Equal | Not):
            return formula
        if not all(self.layout.is_rigid(a.predicate) for a in _atoms(formula)):
            return formula
        variables = sorted(free_variables(formula))
        if not variables:
            return formula
        domains = [self.layout.objects_of(types[v]) for v in variables]
        size = 1
        for d in domains:
            size *= len(d)
        if size > DERIVED_LIMIT:
            return formula
        test = compile_test(formula, {v: i for i, v in enumerate(variables)}, self.layout)
        facts = frozenset(c for c in product(*domains) if test(None, c))
        name = f"__derived__{len(self.layout.derived)}"
        self.layout.derived[name] = facts
        self.layout.predicate_types[name] = tuple(frozenset(d) for d in domains)
        return Atom(name, tuple(variables))

    def _static_part(self, formula: Formula) -> list[Formula]:
        """The top-level conjuncts of ``formula`` that only static predicates decide."""
        out: list[Formula] = []
        for f in conjuncts(formula):
            atom = f.formula if isinstance(f, Not) else f
            static = isinstance(atom, Atom) and atom.predicate not in self.layout.table
            if static or isinstance(atom, Equal):
                out.append(f)
        return out

    def _builder(
        self, sub: Subtask, slots: dict[str, int], deferred: bool
    ) -> Callable[[Env], Task]:
        """``env -> task`` for one subtask; a deferred one becomes its binder task."""
        layout = self.layout
        name = sub.name
        terms: Sequence[str] = sub.args
        if deferred:
            mask = tuple(i for i, t in enumerate(sub.args) if not is_variable(t) or t in slots)
            name = self._binder(sub.name, mask)
            terms = [sub.args[i] for i in mask]
        if not terms:
            task = (name,)
            return lambda env: task
        get = getter(terms, slots, layout)
        head = (name,)
        return lambda env: head + get(env)

    def _binder(self, action_name: str, mask: tuple[int, ...]) -> str:
        """The binder task of ``action_name`` with arguments at ``mask`` bound (made once)."""
        key = (action_name, mask)
        name = self.binders.get(key)
        if name is not None:
            return name
        name = f"{BINDER_PREFIX}{action_name}__{'_'.join(map(str, mask)) or 'none'}"
        self.binders[key] = name
        action = self.dm.actions[action_name]
        slots = {action.parameters[i].name: k for k, i in enumerate(mask)}
        to_bind = [p for i, p in enumerate(action.parameters) if i not in mask]
        matcher, head, slots = compile_matcher([action.precondition], slots, to_bind,
                                               self.layout)
        order = getter([p.name for p in action.parameters], slots, self.layout)
        task_head = (action_name,)
        assert matcher is not None  # a binder exists only for parameters left to bind

        def bind(state: State, *args: int) -> Iterator[list[Task]] | None:
            if head is not None and not head(state, args):
                return None
            return ([task_head + order(e)] for e in matcher(state, args))

        self.domain.add_method(name, bind, name=name)
        return name


def _method_closure(
    name: str,
    eq_checks: list[tuple[int, int]],
    const_checks: list[tuple[int, int]],
    type_checks: list[tuple[int, frozenset[int]]],
    head: Test | None,
    matcher: Any,
    builders: list[Callable[[Env], Task]],
) -> Callable[..., Any]:
    """The method function the planner calls, specialised to what the method needs."""
    prologue = eq_checks or const_checks or type_checks

    def applies(args: tuple[int, ...]) -> bool:
        for pos, other in eq_checks:
            if args[pos] != args[other]:
                return False
        for pos, value in const_checks:
            if args[pos] != value:
                return False
        return all(args[pos] in allowed for pos, allowed in type_checks)

    if matcher is None:
        def one(state: State, *args: int) -> list[Task] | None:
            if prologue and not applies(args):
                return None
            if head is not None and not head(state, args):
                return None
            return [b(args) for b in builders]
        fn: Callable[..., Any] = one
    else:
        def several(state: State, *args: int) -> Iterator[list[Task]] | None:
            if prologue and not applies(args):
                return None
            if head is not None and not head(state, args):
                return None
            return ([b(e) for b in builders] for e in matcher(state, args))
        fn = several
    fn.__name__ = name
    fn.__qualname__ = f"hddl method {name}"
    return fn


def _atoms(formula: Formula) -> Iterator[Atom]:
    """Every atom in ``formula``."""
    if isinstance(formula, Atom):
        yield formula
    elif isinstance(formula, Not):
        yield from _atoms(formula.formula)
    elif isinstance(formula, And | Or):
        for part in formula.parts:
            yield from _atoms(part)
    elif isinstance(formula, Imply):
        yield from _atoms(formula.condition)
        yield from _atoms(formula.consequence)
    elif isinstance(formula, Exists | Forall):
        yield from _atoms(formula.body)


def _existential_groups(
    literals: list[Formula], existential: set[str], types: dict[str, tuple[str, ...]]
) -> list[Formula]:
    """One ``exists`` per group of literals linked by their existential variables."""
    groups: list[tuple[set[str], list[Formula]]] = []
    for f in literals:
        own = free_variables(f) & existential
        linked = [g for g in groups if g[0] & own]
        merged: tuple[set[str], list[Formula]] = (set(own), [])
        for g in linked:
            merged[0].update(g[0])
            merged[1].extend(g[1])
            groups.remove(g)
        merged[1].append(f)
        groups.append(merged)
    return [Exists(tuple(Parameter(v, types[v]) for v in sorted(vs)), And(tuple(fs)))
            for vs, fs in groups]


def _instantiate(action: Action, args: Sequence[str]) -> Formula:
    """The action's precondition with its parameters replaced by ``args`` (method terms)."""
    mapping = {p.name: a for p, a in zip(action.parameters, args, strict=True)}
    return _substitute(action.precondition, mapping, f"?{action.name}~")


def _substitute(formula: Formula, mapping: dict[str, str], prefix: str) -> Formula:
    """``formula`` with variables renamed by ``mapping``; quantified ones get ``prefix``."""
    def term(t: str) -> str:
        return mapping.get(t, t)

    if isinstance(formula, Atom):
        return Atom(formula.predicate, tuple(term(t) for t in formula.args), formula.line)
    if isinstance(formula, Equal):
        return Equal(term(formula.left), term(formula.right))
    if isinstance(formula, Not):
        return Not(_substitute(formula.formula, mapping, prefix))
    if isinstance(formula, And):
        return And(tuple(_substitute(p, mapping, prefix) for p in formula.parts))
    if isinstance(formula, Or):
        return Or(tuple(_substitute(p, mapping, prefix) for p in formula.parts))
    if isinstance(formula, Imply):
        return Imply(_substitute(formula.condition, mapping, prefix),
                     _substitute(formula.consequence, mapping, prefix))
    inner = dict(mapping)
    variables = []
    for v in formula.variables:
        inner[v.name] = prefix + v.name[1:]
        variables.append(Parameter(inner[v.name], v.types))
    body = _substitute(formula.body, inner, prefix)
    if isinstance(formula, Forall):
        return Forall(tuple(variables), body)
    return Exists(tuple(variables), body)


def _recursive_tasks(dm: DomainModel) -> frozenset[str]:
    """The compound tasks that can reach themselves through their methods' subtasks."""
    edges: dict[str, set[str]] = {t: set() for t in dm.tasks}
    for m in dm.methods:
        edges[m.task.name].update(s.name for s in m.subtasks if s.name in dm.tasks)
    recursive = set()
    for start in edges:
        seen: set[str] = set()
        todo = list(edges[start])
        while todo:
            t = todo.pop()
            if t == start:
                recursive.add(start)
                break
            if t not in seen:
                seen.add(t)
                todo.extend(edges[t])
    return frozenset(recursive)
