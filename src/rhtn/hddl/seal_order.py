"""Method order: a loop's sealing exit is tried before the loop goes on.

Some domains write a search over states as a loop: a task whose recursive methods change
the state one step and recurse (AssemblyHierarchical's ``ConnectDevices``: connect or
disconnect two ports, then ``ConnectDevices`` again), and whose exit checks whether the
state is a solution. When the exit is declared last, a depth-first planner checks a state
only after every state below it has failed: the check waits for the whole subtree.

This module moves an exit first when it *seals* the loop: its first subtask is an action
that adds a ground literal ``p`` which no action deletes and which every action the loop's
recursive methods can reach requires false (``(not p)`` as a conjunct of its
precondition). Once that action has run, no loop action can ever run again, so what
follows it in the exit is a check of the state the loop reached, one bounded subtree,
with no way back into the loop. Trying it first makes the loop a search that tests each
state when it is entered (a goal test at generation) instead of after its whole subtree:
on AssemblyHierarchical (exit ``m3``: ``guard`` adds ``pGuard``, which ``connect_*`` and
``disconnect`` require false) depth02 goes from 7,114 to about 1,700 expansions and
depth03-05 are solved (see BENCHMARKS.md).

An exit that is also an unconditional stop (:mod:`rhtn.hddl.method_order`: no
precondition, only actions without preconditions) checks nothing, so it is not moved
here; under a goal it goes last there.

Soundness and completeness: only the order in which a task's methods are tried changes;
every method stays, with its preconditions and subtasks, so the planner explores the same
decompositions and every plan it finds is one it could find before (the plan is still
checked against the goal). ``build(..., seal_order=False)`` (:func:`rhtn.hddl.problem.build`)
keeps the declared order, to measure what this buys.
"""

from __future__ import annotations

from rhtn.hddl.method_order import is_recursive, reorder_methods, unconditional_stops
from rhtn.hddl.model import And, Atom, DomainModel, Formula, Method, Not, is_variable
from rhtn.htn.domain import Domain


def sealing_exits(dm: DomainModel) -> frozenset[str]:
    """The names of the methods that seal their task's loop (tried first).

    A method is one when its task has a directly recursive method (a subtask that is the
    task itself), it is not recursive itself, it is not an unconditional stop, and its
    first subtask is an action with an effect adding a ground atom that no action deletes
    and that every action reachable from the task's recursive methods (not through the
    task itself) requires false.
    """
    stops = unconditional_stops(dm)
    deleted = {lit.atom.predicate for a in dm.actions.values() for lit in a.effects
               if not lit.positive}
    by_task: dict[str, list[Method]] = {}
    for m in dm.methods:
        by_task.setdefault(m.task.name, []).append(m)
    found: set[str] = set()
    for task, methods in by_task.items():
        recursive = [m for m in methods if is_recursive(m)]
        if not recursive:
            continue
        loop_actions = _reachable_actions(dm, by_task, recursive, task)
        if not loop_actions:
            continue
        for method in methods:
            if method in recursive or method.name in stops or not method.subtasks:
                continue
            first = dm.actions.get(method.subtasks[0].name)
            if first is None:
                continue
            seals = [lit.atom for lit in first.effects
                     if lit.positive and lit.atom.predicate not in deleted
                     and not any(is_variable(t) for t in lit.atom.args)]
            if any(all(_requires_false(dm.actions[a].precondition, seal) for a in loop_actions)
                   for seal in seals):
                found.add(method.name)
    return frozenset(found)


def sealing_exits_first(domain: Domain, dm: DomainModel) -> tuple[str, ...]:
    """Move the sealing exits of ``dm`` before their tasks' other methods.

    ``domain`` is the compiled domain (its methods named as the HDDL methods); its
    methods' order changes in place, the others keeping their relative order. Returns
    the tasks whose order changed.
    """
    return reorder_methods(domain, sealing_exits(dm), first=True)


def _reachable_actions(dm: DomainModel, by_task: dict[str, list[Method]],
                       methods: list[Method], task: str) -> set[str]:
    """The actions the subtasks of ``methods`` can decompose into, not through ``task``."""
    actions: set[str] = set()
    seen = {task}
    todo = [s.name for m in methods for s in m.subtasks]
    while todo:
        name = todo.pop()
        if name in seen:
            continue
        seen.add(name)
        if name in dm.actions:
            actions.add(name)
        else:
            todo.extend(s.name for m in by_task.get(name, ()) for s in m.subtasks)
    return actions


def _requires_false(precondition: Formula, atom: Atom) -> bool:
    parts = precondition.parts if isinstance(precondition, And) else (precondition,)
    return any(isinstance(p, Not) and p.formula == atom for p in parts)
