"""Pull-up: which later preconditions a method may check (and bind on) in its own state.

A depth-first planner decomposes a method's subtasks in order. When a parameter is
bound only by a later subtask's precondition, every value is tried and the earlier
subtasks are searched for each, though the later precondition fails for most. A
literal of a later subtask's precondition can be decided in the method's own state
instead when nothing that runs in between can change it the wrong way:

- a positive literal ``(p a b)`` needed true later, and no action reachable from the
  earlier subtasks (through their methods, transitively) has an *add* effect that can
  unify with it: if it is false now it is still false then, so the method fails anyway;
- a negative literal ``(not (p a b))`` likewise, with *delete* effects.

So checking it now prunes only bindings that cannot succeed: the search stays complete.
Unification is type-aware ("typredicate"): an effect ``(at ?v ?l)`` with ``?v - vehicle``
cannot touch ``(at ?p ?x)`` with ``?p - package`` when no object is both; constants are
one-object types and a variable repeated in the effect or the literal must take one value.

A compound task has *entry conditions*: the literals its methods need in the state the
task starts in (a method's precondition and constraints, its first subtask's, and what
it pulls up from its later subtasks). With one method, its own parameters become
existential variables; with several, only the literals over the task's parameters that
every method needs count. Those pull up through a caller like an action's
precondition, so a condition two levels down (Transport's ``load -> pick_up``) is seen.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from itertools import count

from rhtn.hddl.conditions import Layout, conjuncts, free_variables
from rhtn.hddl.model import (
    Action,
    And,
    Atom,
    DomainModel,
    Equal,
    Exists,
    Formula,
    Method,
    Not,
    Or,
    Parameter,
    Subtask,
    is_variable,
)

Types = tuple[str, ...]


@dataclass(frozen=True)
class Entry:
    """Literals needed where a subtask starts, over its arguments and existential variables.

    ``literals`` mention the subtask's own terms and the variables in ``existential``
    (fresh names, with their types), which a caller must not bind: any value will do.
    """

    literals: tuple[Formula, ...]
    existential: Mapping[str, Types] = field(default_factory=dict)


def is_literal(formula: Formula) -> bool:
    """True for an atom, a negated atom or an equality (what the pull-up handles)."""
    inner = formula.formula if isinstance(formula, Not) else formula
    return isinstance(inner, Atom | Equal)


class PullUp:
    """The analysis of one domain against one problem's objects (built once per compile)."""

    def __init__(self, dm: DomainModel, layout: Layout) -> None:
        self.dm = dm
        self.layout = layout
        self._reach = _reachable_actions(dm)
        self._entries: dict[str, Entry | None] = {}
        self._fresh = count()
        self._adds: dict[str, list[tuple[Action, Atom]]] = {}
        self._dels: dict[str, list[tuple[Action, Atom]]] = {}
        for action in dm.actions.values():
            for lit in action.effects:
                side = self._adds if lit.positive else self._dels
                side.setdefault(lit.atom.predicate, []).append((action, lit.atom))

    # -- what runs between ---------------------------------------------------------------

    def actions_of(self, subtasks: Iterable[Subtask]) -> frozenset[str]:
        """The actions that decomposing ``subtasks`` can run (transitively)."""
        out: set[str] = set()
        for sub in subtasks:
            if sub.name in self.dm.actions:
                out.add(sub.name)
            else:
                out |= self._reach.get(sub.name, frozenset())
        return frozenset(out)

    def is_stable(
        self, literal: Formula, types: Mapping[str, Types], actions: frozenset[str]
    ) -> bool:
        """True when none of ``actions`` can make ``literal`` hold that did not hold before.

        ``types`` gives the types of the literal's variables. Static predicates and
        equalities are always stable. A conjunction, disjunction or ``exists`` of
        literals (what :meth:`subtask_entry` gives) is stable when each literal in it is:
        it is monotone in them.
        """
        if isinstance(literal, And | Or):
            return all(self.is_stable(f, types, actions) for f in literal.parts)
        if isinstance(literal, Exists):
            inner = dict(types)
            inner.update((v.name, v.types) for v in literal.variables)
            return self.is_stable(literal.body, inner, actions)
        positive = not isinstance(literal, Not)
        atom = literal.formula if isinstance(literal, Not) else literal
        if not isinstance(atom, Atom):
            return True  # an equality: objects never change
        if atom.predicate not in self.layout.table:
            return True
        effects = (self._adds if positive else self._dels).get(atom.predicate, ())
        return not any(
            action.name in actions and self._unifies(action, effect, atom, types)
            for action, effect in effects
        )

    def _unifies(
        self, action: Action, effect: Atom, atom: Atom, types: Mapping[str, Types]
    ) -> bool:
        """Whether some objects of the right types make ``effect`` and ``atom`` equal."""
        action_types = {p.name: p.types for p in action.parameters}
        parent: dict[str, str] = {}
        allowed: dict[str, frozenset[int]] = {}

        def node(term: str, side: str, declared: Mapping[str, Types]) -> str:
            if not is_variable(term):
                key = "=" + term
                objects = frozenset((self.layout.object_id[term],))
            else:
                key = side + term
                objects = frozenset(self.layout.objects_of(declared.get(term, ("object",))))
            if key not in parent:
                parent[key] = key
                allowed[key] = objects
            return key

        def find(key: str) -> str:
            while parent[key] != key:
                key = parent[key]
            return key

        for e, a in zip(effect.args, atom.args, strict=True):
            x = find(node(e, "e", action_types))
            y = find(node(a, "l", types))
            if x != y:
                parent[x] = y
                allowed[y] = allowed[x] & allowed[y]
                if not allowed[y]:
                    return False
        return True

    # -- entry conditions ----------------------------------------------------------------

    def subtask_entry(self, sub: Subtask) -> Entry | None:
        """What must hold where ``sub`` starts, in the caller's terms (None: nothing known)."""
        if sub.name in self.dm.actions:
            action = self.dm.actions[sub.name]
            mapping = {p.name: a for p, a in zip(action.parameters, sub.args, strict=True)}
            literals = [f for f in conjuncts(action.precondition) if is_literal(f)]
            return Entry(tuple(_rename(f, mapping) for f in literals))
        entry = self._task_entry(sub.name)
        if entry is None or not entry.literals:
            return None
        schema = self.dm.tasks[sub.name]
        mapping = {p.name: a for p, a in zip(schema.parameters, sub.args, strict=True)}
        existential: dict[str, Types] = {}
        for var, var_types in entry.existential.items():
            mapping[var] = fresh = self._fresh_name(var)
            existential[fresh] = var_types
        return Entry(tuple(_rename(f, mapping) for f in entry.literals), existential)

    def _fresh_name(self, var: str) -> str:
        """A new variable name, never used before: no HDDL variable has a ``~``."""
        return f"?~{next(self._fresh)}~{var.lstrip('?').rsplit('~', 1)[-1]}"

    def _task_entry(self, task: str) -> Entry | None:
        """The entry condition of a compound task with one method, over its parameters."""
        if task in self._entries:
            return self._entries[task]
        self._entries[task] = None  # a task met again while computing its own: nothing known
        methods = [m for m in self.dm.methods if m.task.name == task]
        schema = self.dm.tasks.get(task)
        if not methods or schema is None:
            return None
        entries = []
        for method in methods:
            entry = self._method_as_task_entry(method, schema.parameters)
            if entry is None:
                return None
            entries.append(entry)
        if len(entries) == 1:
            found = entries[0]
        else:
            # Whichever method is chosen, what they all need holds: the literals over the
            # task's own parameters common to every method, and the disjunction of what
            # each needs (its own variables existential).
            common = [f for f in entries[0].literals
                      if not free_variables(f) & entries[0].existential.keys()]
            for other in entries[1:]:
                common = [f for f in common if f in other.literals]
            ways: list[Formula] = []
            for entry in entries:
                rest = [f for f in entry.literals if f not in common]
                if not rest:
                    ways = []  # one method needs nothing more: the disjunction is true
                    break
                body: Formula = rest[0] if len(rest) == 1 else And(tuple(rest))
                own = sorted(free_variables(body) & entry.existential.keys())
                if own:
                    body = Exists(tuple(Parameter(v, entry.existential[v]) for v in own), body)
                ways.append(body)
            found = Entry(tuple(common) + ((Or(tuple(ways)),) if ways else ()))
        self._entries[task] = found
        return found

    def _method_as_task_entry(
        self, method: Method, parameters: Sequence[Parameter]
    ) -> Entry | None:
        """``method``'s entry in the names of its task's ``parameters``."""
        args = method.task.args
        if not all(is_variable(t) for t in args) or len(set(args)) != len(args):
            return None  # a constant or repeated argument: keep it simple, say nothing
        literals, types = self.method_entry(method)
        # The method's parameters in the task's names; the others stay existential.
        mapping = {a: p.name for a, p in zip(args, parameters, strict=True)}
        existential: dict[str, Types] = {}
        for var, var_types in types.items():
            if var not in mapping:
                mapping[var] = fresh = self._fresh_name(var)
                existential[fresh] = var_types
        return Entry(tuple(_rename(f, mapping) for f in literals), existential)

    def method_entry(self, method: Method) -> tuple[list[Formula], dict[str, Types]]:
        """The literals ``method`` needs where it starts, and the types of their variables.

        Its own precondition and constraints, its first subtask's entry, and the stable
        literals of its later subtasks' entries.
        """
        types: dict[str, Types] = {p.name: p.types for p in method.parameters}
        literals = [f for g in (method.precondition, method.constraints)
                    for f in conjuncts(g) if is_literal(f)]
        for k, sub in enumerate(method.subtasks):
            entry = self.subtask_entry(sub)
            if entry is None:
                continue
            types.update(entry.existential)
            if k == 0:
                literals.extend(entry.literals)
                continue
            between = self.actions_of(method.subtasks[:k])
            literals.extend(f for f in entry.literals if self.is_stable(f, types, between))
        return _unique(literals), types


def _unique(formulas: Sequence[Formula]) -> list[Formula]:
    seen: set[Formula] = set()
    out = []
    for f in formulas:
        if f not in seen:
            seen.add(f)
            out.append(f)
    return out


def _rename(formula: Formula, mapping: Mapping[str, str]) -> Formula:
    """A literal (or an and, or, exists of them) with its variables renamed by ``mapping``.

    An ``exists``'s own variables are renamed too when ``mapping`` names them (a caller
    gives every existential variable a fresh name).
    """
    if isinstance(formula, And):
        return And(tuple(_rename(f, mapping) for f in formula.parts))
    if isinstance(formula, Or):
        return Or(tuple(_rename(f, mapping) for f in formula.parts))
    if isinstance(formula, Exists):
        variables = tuple(Parameter(mapping.get(v.name, v.name), v.types)
                          for v in formula.variables)
        return Exists(variables, _rename(formula.body, mapping))
    if isinstance(formula, Not):
        return Not(_rename(formula.formula, mapping))
    if isinstance(formula, Equal):
        return Equal(mapping.get(formula.left, formula.left),
                     mapping.get(formula.right, formula.right))
    assert isinstance(formula, Atom)
    return Atom(formula.predicate, tuple(mapping.get(t, t) for t in formula.args),
                formula.line)


def _reachable_actions(dm: DomainModel) -> dict[str, frozenset[str]]:
    """For each compound task, the actions its decompositions can run (transitively)."""
    direct: dict[str, set[str]] = {t: set() for t in dm.tasks}
    calls: dict[str, set[str]] = {t: set() for t in dm.tasks}
    for m in dm.methods:
        for s in m.subtasks:
            (direct if s.name in dm.actions else calls).setdefault(m.task.name, set()).add(
                s.name)
    out: dict[str, frozenset[str]] = {}
    for task in direct:
        seen = {task}
        todo = [task]
        actions: set[str] = set()
        while todo:
            t = todo.pop()
            actions |= direct.get(t, set())
            for c in calls.get(t, ()):
                if c not in seen:
                    seen.add(c)
                    todo.append(c)
        out[task] = frozenset(actions)
    return out
