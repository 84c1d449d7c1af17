"""A plain, slow interpretation of an HDDL model as an rhtn.Domain, for the online tests.

A state is a frozenset of ground facts ``(predicate, args)``. Actions check their
precondition and apply their effects; a method yields one decomposition per binding of
its free parameters, in the order :func:`rhtn.hddl.bindings.satisfying` finds them.
It satisfies :class:`rhtn.hddl.world.Compiled`, so the online layer can be tested on
its own, and kept small enough to check by eye.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from typing import Any

import rhtn
from rhtn.hddl.bindings import Objects, holds, satisfying
from rhtn.hddl.events import Change
from rhtn.hddl.model import Action, And, DomainModel, Method, ProblemModel

State = frozenset


class FactSet:
    """A frozenset of facts seen through :class:`rhtn.hddl.bindings.Facts`."""

    def __init__(self, facts: frozenset) -> None:
        self.facts = facts

    def holds(self, predicate: str, args: tuple[str, ...]) -> bool:
        return (predicate, args) in self.facts

    def matching(self, predicate: str) -> list[tuple[str, ...]]:
        return sorted(args for p, args in self.facts if p == predicate)


class Interpreted:
    """The compiled problem, the interpreted way (see the module docstring)."""

    def __init__(self, domain_model: DomainModel, problem: ProblemModel) -> None:
        self.objects = Objects(domain_model, problem.objects)
        self.domain = rhtn.Domain(domain_model.name)
        for action in domain_model.actions.values():
            self.domain.add_action(self._action(action), name=action.name)
        for method in domain_model.methods:
            self.domain.add_method(method.task.name, self._method(method), name=method.name)
        self.state = frozenset((a.predicate, a.args) for a in problem.init)
        assert problem.htn is not None
        self.tasks = [(s.name, *s.args) for s in problem.htn.subtasks]

    def ground(self, task: tuple) -> tuple:
        return task

    def facts(self, state: frozenset) -> FactSet:
        return FactSet(state)

    def with_changes(self, state: frozenset, changes: Sequence[Change]) -> tuple[Any, list]:
        done = []
        for change in changes:
            if (change.fact in state) != change.positive:
                state = state | {change.fact} if change.positive else state - {change.fact}
                done.append(change)
        return state, done

    def _action(self, action: Action) -> Any:
        names = [p.name for p in action.parameters]
        objects = self.objects

        def apply(state: frozenset, *args: str) -> frozenset | None:
            binding = dict(zip(names, args, strict=True))
            if not holds(action.precondition, binding, FactSet(state), objects):
                return None
            facts = set(state)
            for literal in action.effects:
                if not literal.positive:
                    facts.discard((literal.atom.predicate,
                                   tuple(binding.get(a, a) for a in literal.atom.args)))
            for literal in action.effects:
                if literal.positive:
                    facts.add((literal.atom.predicate,
                               tuple(binding.get(a, a) for a in literal.atom.args)))
            return frozenset(facts)

        return apply

    def _method(self, method: Method) -> Any:
        condition = And((method.precondition, method.constraints))
        objects = self.objects

        def decompose(state: frozenset, *args: str) -> Iterator[list]:
            bound = {}
            for term, value in zip(method.task.args, args, strict=True):
                if term.startswith("?"):
                    if bound.setdefault(term, value) != value:
                        return
                elif term != value:
                    return
            names = [p.name for p in method.parameters]
            for values in satisfying(condition, method.parameters, FactSet(state), objects,
                                     bound):
                binding = dict(zip(names, values, strict=True))
                yield [(s.name, *(binding.get(a, a) for a in s.args)) for s in method.subtasks]

        return decompose
