"""Goal-directed method order: with a state goal, a loop's unconditional stop is tried last.

A depth-first planner tries a task's methods in the order the domain declares them, and
domains often declare a loop's base case first. When the base case tests whether the
loop is done (Blocksworld's ``do_clear`` when the block is clear already, Monroe's
``get_to`` when the object is there), trying it first is right. When it is an
*unconditional stop* (no precondition, no constraints, only actions without
preconditions: Hiking's ``walk_everyone`` -> ``nop``), it is a guess that the loop has
done enough, and with a state goal that guess is refuted only at the very end, after
every choice made since has been backtracked through: Hiking p22 (the last couples left
behind at every hop) is about 2 M expansions with no plan in 10 s.

So, when the problem has a goal, the unconditional stops of a task that has a directly
recursive method (a subtask that is the task itself) are tried after the task's other
methods, in their declared order. HyperTensioN's HDDL reader, given a goal, puts every
task's recursive methods first. That reorders tasks in nine of the suite's domains (this
rule: Hiking and Robot) and moves base cases that test whether the loop is done; on the
seven others it solved no more problems (same counts at 10 s), and side by side it cost
a little where it differs (Blocksworld-GTOHP p30: 24,786 expansions against 23,700;
Monroe-Fully-Observable pfile19: 7,246 against 7,199), so only the unconditional stop
moves. Only the order of the same decompositions changes: no plan is lost or added, and
the goal is still checked after the plan.
``build(..., goal_order=False)`` (:func:`rhtn.hddl.problem.build`) keeps the declared
order, to measure what this buys.
"""

from __future__ import annotations

from rhtn.hddl.model import TRUE, DomainModel, Method
from rhtn.htn.domain import Domain


def unconditional_stops(dm: DomainModel) -> frozenset[str]:
    """The methods that always apply and end a loop: moved last under a goal.

    A method is one when it has no precondition and no constraints, all its subtasks
    are actions without preconditions, and its task has a directly recursive method.
    """
    looping = {m.task.name for m in dm.methods if is_recursive(m)}
    return frozenset(m.name for m in dm.methods
                     if m.task.name in looping and _always_applies(m, dm))


def stops_last(domain: Domain, dm: DomainModel) -> tuple[str, ...]:
    """Move the unconditional stops of ``dm`` after their tasks' other methods.

    ``domain`` is the compiled domain (its methods named as the HDDL methods); its
    methods' order changes in place. Returns the tasks whose order changed.
    """
    return reorder_methods(domain, unconditional_stops(dm), first=False)


def reorder_methods(domain: Domain, names: frozenset[str], *, first: bool) -> tuple[str, ...]:
    """Move the methods called ``names`` before (``first``) or after their tasks' other
    methods, in place, each group keeping its declared order; returns the tasks whose
    order changed."""
    changed = []
    for task, methods in domain.methods.items():
        moved = tuple(m for m in methods if m.name in names)
        kept = tuple(m for m in methods if m.name not in names)
        ordered = moved + kept if first else kept + moved
        if ordered != methods:
            domain.methods[task] = ordered
            changed.append(task)
    return tuple(changed)


def is_recursive(method: Method) -> bool:
    """True when one of ``method``'s subtasks is its own task (directly recursive)."""
    return any(s.name == method.task.name for s in method.subtasks)


def _always_applies(method: Method, dm: DomainModel) -> bool:
    if method.precondition != TRUE or method.constraints != TRUE:
        return False
    actions = [dm.actions.get(s.name) for s in method.subtasks]
    return all(a is not None and a.precondition == TRUE for a in actions)
