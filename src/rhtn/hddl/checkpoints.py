"""Goal checkpoints: stop a branch as soon as the problem's goal can no longer be reached.

The planner checks a state goal only after the whole task network (the ``__goal__``
task), so a top-level task that undoes a goal fact nothing later can restore is found
out only at the end, and every choice in between is backtracked through first
(Blocksworld-GTOHP: moving a finished tower's block to the table). Between two top-level
tasks of the problem's ``:htn`` a checkpoint task is inserted that applies only where
every goal literal that the remaining top-level tasks cannot change already holds.

What a task can change is an over-approximation computed once from the domain: for every
task (primitive or compound), the effect *patterns* its decompositions can produce, each
argument either one of the task's own parameters, a constant, or anything. A goal literal
``(on b16 b1)`` is repairable by ``(do_put_on b16 b1)`` when some method of ``do_put_on``
reaches ``(stack ?x ?y)`` with its own ``?x ?y``, but by no other ``do_put_on``. A
checkpoint therefore never cuts off a plan: a literal it requires can change no more.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from typing import Any

from rhtn.hddl.compiler import BINDER_PREFIX, TOP, State
from rhtn.hddl.conditions import Layout, ground_literals
from rhtn.hddl.model import DomainModel, ProblemModel, is_variable
from rhtn.htn.domain import Domain, Method
from rhtn.htn.tasks import Task

CHECKPOINT_PREFIX = "__reach__"
"""Prefix of the synthetic checkpoint tasks (one per place between top-level tasks)."""

Term = int | str | None
"""A pattern's argument: the task's parameter at that position, a constant, or anything."""
Pattern = tuple[str, bool, tuple[Term, ...]]
"""An effect a task may produce: (predicate, True for an add, arguments)."""
GoalLiteral = tuple[int, tuple[int, ...], bool]
"""A ground goal literal: (state table, fact, True when the fact must be there)."""
Requirement = tuple[GoalLiteral, ...]
"""Goal literals that must already hold at a checkpoint."""


def effect_patterns(dm: DomainModel) -> dict[str, frozenset[Pattern]]:
    """For every action and compound task, the effects its decompositions can produce."""
    effects: dict[str, set[Pattern]] = {}
    for action in dm.actions.values():
        position = {p.name: i for i, p in enumerate(action.parameters)}
        effects[action.name] = {
            (lit.atom.predicate, lit.positive,
             tuple(position.get(t) if is_variable(t) else t for t in lit.atom.args))
            for lit in action.effects
        }
    for task in dm.tasks:
        effects.setdefault(task, set())
    changed = True
    while changed:  # a fixed point over the (possibly recursive) methods
        changed = False
        for method in dm.methods:
            own: dict[str, int] = {}
            for i, t in enumerate(method.task.args):
                if is_variable(t):
                    own.setdefault(t, i)
            target = effects.setdefault(method.task.name, set())
            before = len(target)
            for sub in method.subtasks:
                for predicate, positive, terms in tuple(effects.get(sub.name, ())):
                    target.add((predicate, positive,
                                tuple(_through(term, sub.args, own) for term in terms)))
            changed = changed or len(target) != before
    return {name: frozenset(found) for name, found in effects.items()}


def _through(term: Term, args: Sequence[str], own: dict[str, int]) -> Term:
    """A subtask's pattern argument seen from the method's task."""
    if not isinstance(term, int):
        return term  # a constant, or anything
    arg = args[term]
    if is_variable(arg):
        return own.get(arg)  # the task's own parameter, or a method variable: anything
    return arg


def add_checkpoints(
    domain: Domain, dm: DomainModel, problem: ProblemModel, layout: Layout,
    objects: Sequence[str],
) -> bool:
    """Insert goal checkpoints between the top-level tasks of ``domain``'s ``__top__``.

    Returns False (and changes nothing) when there is nothing to check: no ``:htn``, or
    no goal literal on a predicate that actions change.
    """
    goal = _goal_literals(problem, layout)
    top = domain.methods.get(TOP)
    if not goal or not top:
        return False
    patterns = effect_patterns(dm)
    object_id = {name: i for i, name in enumerate(objects)}
    made: dict[tuple[Task, ...], list[Task]] = {}

    def interleave(tasks: list[Task]) -> list[Task]:
        key = tuple(tasks)
        out = made.get(key)
        if out is None:
            needs = _requirements(tasks, goal, patterns, layout, object_id)
            out = []
            for task, need in zip(tasks, needs, strict=True):
                out.append(task)
                if need:
                    name = f"{CHECKPOINT_PREFIX}{len(domain.methods)}"
                    domain.add_method(name, _checkpoint(need), name=name)
                    out.append((name,))
            made[key] = out
        return list(out)

    domain.methods[TOP] = tuple(Method(m.task, m.name, _wrap(m.fn, interleave)) for m in top)
    return True


def _goal_literals(problem: ProblemModel, layout: Layout) -> list[GoalLiteral]:
    """The goal's top-level ground literals over dynamic predicates."""
    out = []
    for atom, positive in ground_literals(problem.goal, layout):
        fact = tuple(layout.object_id[t] for t in atom.args)
        out.append((layout.table[atom.predicate], fact, positive))
    return out


def _requirements(
    tasks: list[Task], goal: list[GoalLiteral],
    patterns: dict[str, frozenset[Pattern]], layout: Layout, object_id: dict[str, int],
) -> list[Requirement]:
    """For each top-level task, the goal literals nothing after it can change."""
    open_literals = list(goal)  # not (yet) changeable by the tasks seen, from the end
    needs: list[Requirement] = [()] * len(tasks)
    for k in range(len(tasks) - 1, -1, -1):
        needs[k] = tuple(open_literals) if k < len(tasks) - 1 else ()
        ground = _ground_patterns(tasks[k], patterns, layout, object_id)
        if ground is None:  # a task of unknown effects may change anything
            open_literals = []
        else:
            open_literals = [lit for lit in open_literals
                             if not any(_changes(p, lit) for p in ground)]
        if not open_literals:
            break
    return needs


def _ground_patterns(
    task: Task, patterns: dict[str, frozenset[Pattern]], layout: Layout,
    object_id: dict[str, int],
) -> list[tuple[int, bool, tuple[int | None, ...]]] | None:
    """The task's effect patterns with its arguments filled in (None: unknown task)."""
    name, args = task[0], task[1:]
    if name.startswith(BINDER_PREFIX):
        # A binder stands for its action with the arguments at its mask bound.
        action, _, mask = name[len(BINDER_PREFIX):].rpartition("__")
        if action not in patterns:
            return None
        positions = [] if mask == "none" else [int(i) for i in mask.split("_")]
        full: dict[int, Any] = dict(zip(positions, args, strict=True))
        name, args = action, tuple(full.get(i) for i in range(max(positions, default=-1) + 1))
    found = patterns.get(name)
    if found is None:
        return None
    out = []
    for predicate, positive, terms in found:
        table = layout.table.get(predicate)
        if table is None:
            continue
        values: list[int | None] = []
        for term in terms:
            if isinstance(term, int):
                values.append(args[term] if term < len(args) else None)
            elif term is None:
                values.append(None)
            else:
                values.append(object_id.get(term))
        out.append((table, positive, tuple(values)))
    return out


def _changes(pattern: tuple[int, bool, tuple[int | None, ...]],
             literal: GoalLiteral) -> bool:
    """True when an effect of ``pattern`` could make ``literal`` true (add/delete)."""
    table, adds, values = pattern
    lit_table, fact, positive = literal
    if table != lit_table or adds != positive:
        return False
    return all(v is None or v == f for v, f in zip(values, fact, strict=True))


def _checkpoint(need: Requirement) -> Callable[[State], list[Task] | None]:
    """The checkpoint's method: no subtasks, where every required literal holds."""
    def check(state: State) -> list[Task] | None:
        for table, fact, positive in need:
            if (fact in state[table]) is not positive:
                return None
        return []
    return check


def _wrap(fn: Callable[..., Any], interleave: Callable[[list[Task]], list[Task]]
          ) -> Callable[..., Any]:
    """``__top__``'s method with checkpoints between the tasks of each decomposition."""
    def top(state: State, *args: int) -> Any:
        result = fn(state, *args)
        if result is None or result is False:
            return result
        if type(result) is list:
            return interleave(result)
        return _each(result, interleave)
    top.__name__ = getattr(fn, "__name__", TOP)
    top.__qualname__ = getattr(fn, "__qualname__", TOP)
    return top


def _each(results: Iterator[list[Task]], interleave: Callable[[list[Task]], list[Task]]
          ) -> Iterator[list[Task]]:
    for tasks in results:
        yield interleave(tasks)
