"""An HDDL problem with directives and events, as a world an online agent acts in.

:class:`HDDLWorld` joins four things: the compiled problem (an :class:`rhtn.Domain`, its
initial state and top-level tasks), the directives (installed on that domain with the
generic plan repair of :mod:`rhtn.rebel.plan_repair`), and the events that change the
state between ticks. :class:`rhtn.hddl.online.OnlineEpisode` plays it.

The compiled state is reached only through :class:`Compiled`, so the world does not
depend on how the planner stores facts.
"""

from __future__ import annotations

import random
from collections.abc import Callable, Sequence
from typing import Any, Protocol

from rhtn.hddl.bindings import Facts, Objects
from rhtn.hddl.directives import DirectivesModel, compile_directives
from rhtn.hddl.events import Change, EventsModel, EventStream
from rhtn.hddl.model import DomainModel, ProblemModel
from rhtn.htn.domain import Domain
from rhtn.htn.tasks import Task
from rhtn.rebel.plan_repair import PlanRepair, install_plan_repair


class Compiled(Protocol):
    """What the world needs from a compiled HDDL problem."""

    domain: Domain
    state: Any
    tasks: list[Task]

    def facts(self, state: Any) -> Facts:
        """``state`` seen as ground facts."""
        ...

    def with_changes(self, state: Any, changes: Sequence[Change]) -> tuple[Any, list[Change]]:
        """``state`` with ``changes`` made, and those of them that changed a fact."""
        ...


class HDDLWorld:
    """A compiled HDDL problem, its directives and its events (see the module docstring).

    Args:
        domain_model, problem_model: what the reader read.
        compiled: the compiled problem (its domain gets the directives and the repair).
        directives: the directives file read, or None for none.
        events: the events file read, or None for a world that only the agent changes.
        max_expansions: a planning budget for each repair search, or None.
    """

    def __init__(
        self,
        domain_model: DomainModel,
        problem_model: ProblemModel,
        compiled: Compiled,
        directives: DirectivesModel | None = None,
        events: EventsModel | None = None,
        *,
        max_expansions: int | None = None,
    ) -> None:
        self.name = problem_model.name
        self.domain_model = domain_model
        self.problem_model = problem_model
        self.compiled = compiled
        self.domain = compiled.domain
        self.directives_model = directives
        self.events_model = events
        self.objects = Objects(domain_model, problem_model.objects)
        recover: dict[str, Callable[[Any], Any]] = {}
        if directives is not None:
            compiled_directives, recover = compile_directives(directives, self.objects,
                                                              compiled.facts)
            for directive in compiled_directives:
                self.domain.add_directive(directive)
        self.repair: PlanRepair = install_plan_repair(self.domain, recover,
                                                      max_expansions=max_expansions)

    def __repr__(self) -> str:
        return (f"HDDLWorld({self.name!r}: {len(self.domain.directives)} directives, "
                f"{'events' if self.events_model else 'no events'})")

    def initial_state(self) -> Any:
        """The problem's initial state."""
        return self.compiled.state

    def top_tasks(self) -> list[Task]:
        """The problem's top-level tasks, in order."""
        return list(self.compiled.tasks)

    def events(self, rng: random.Random) -> Callable[[int], list[Change]]:
        """``changes(tick)`` drawn from ``rng``; no changes at all without an events file."""
        if self.events_model is None:
            return lambda tick: []
        return EventStream(self.events_model, self.domain_model, self.objects, rng).changes

    def change(self, state: Any, changes: Sequence[Change]) -> tuple[Any, list[Change]]:
        """``state`` with ``changes`` made, and the ones that changed a fact."""
        if not changes:
            return state, []
        return self.compiled.with_changes(state, changes)
