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
from dataclasses import replace
from pathlib import Path
from typing import Any, Protocol

from rhtn.errors import HDDLError
from rhtn.hddl.bindings import Facts, Objects
from rhtn.hddl.directives import DirectivesModel, compile_directives, read_directives
from rhtn.hddl.events import Change, EventsModel, EventStream, read_events
from rhtn.hddl.model import Action, Atom, DomainModel, Literal, Or, ProblemModel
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

    def ground(self, task: Task) -> Task:
        """A task written with object names, as the compiled domain takes it."""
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
            compiled_directives, by_name = compile_directives(directives, self.objects,
                                                              compiled.facts)
            recover = {name: _grounded(fn, compiled.ground) for name, fn in by_name.items()}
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

    def named(self, record: Any) -> Any:
        """A JSON-ready trace record with every task's object ids replaced by their names.

        The compiled domain's tasks take object ids (``["drive", 4, 0, 1]``); a trace is
        read by people, so it names them (``["drive", "truck-0", "depot", "north"]``). A
        task here is a list whose first item is a string and whose others are all ids.
        """
        names = getattr(self.compiled, "names", None)
        return record if names is None else _named(record, names)


def _named(value: Any, names: tuple[str, ...]) -> Any:
    if isinstance(value, dict):
        return {key: _named(item, names) for key, item in value.items()}
    if isinstance(value, list | tuple):
        if (value and isinstance(value[0], str) and len(value) > 1
                and all(type(v) is int for v in value[1:])):
            return [value[0], *(names[v] for v in value[1:])]
        return [_named(item, names) for item in value]
    return value


def _grounded(
    recover: Callable[[Any], Task | None], ground: Callable[[Task], Task]
) -> Callable[[Any], Task | None]:
    """``recover`` answering in the compiled domain's terms."""

    def recover_ground(binding: Any) -> Task | None:
        task = recover(binding)
        return None if task is None else ground(task)

    return recover_ground


class CompiledProblem:
    """:class:`Compiled` over the HDDL compiler's problem (:mod:`rhtn.hddl.problem`).

    The compiler names objects by small ints and keeps each predicate some action
    changes in one table of its state tuple; directives and events speak in names, so
    this view translates. Each top-level task of the problem's ``:htn`` is its own task
    (the agent abandons them one at a time); a ``:htn`` with parameters stays the
    compiler's one ``__top__`` task. The state goal, if any, is not pursued online.
    """

    def __init__(self, problem: Any) -> None:
        self.problem = problem
        self.domain = problem.domain
        self.state = problem.state
        layout = problem.layout
        self.names: tuple[str, ...] = problem.objects
        self.ids: dict[str, int] = dict(layout.object_id)
        self.table: dict[str, int] = dict(layout.table)
        self.static: dict[str, frozenset[tuple[int, ...]]] = dict(layout.static)
        htn = problem.model.htn
        if htn is not None and not htn.parameters:
            self.tasks = [self.ground((s.name, *s.args)) for s in htn.subtasks]
        else:
            self.tasks = [t for t in problem.tasks if t[0] != "__goal__"]
        names = self.names
        self.domain.format_task = lambda task: (
            f"{task[0]}({', '.join(names[i] if isinstance(i, int) else str(i) for i in task[1:])})"
        )

    def ground(self, task: Task) -> Task:
        """A task written with object names, as the compiled domain takes it (ids)."""
        return (task[0], *(self.ids[a] for a in task[1:]))

    def facts(self, state: Any) -> Facts:
        """``state`` seen as ground facts in object names."""
        return _NamedFacts(self, state)

    def with_changes(self, state: Any, changes: Sequence[Change]) -> tuple[Any, list[Change]]:
        """``state`` with ``changes`` made (each a fact of a table of the state)."""
        tables = list(state)
        done = []
        for change in changes:
            predicate, args = change.fact
            index = self.table[predicate]
            fact = tuple(self.ids[a] for a in args)
            if (fact in tables[index]) != change.positive:
                tables[index] = (tables[index] | {fact} if change.positive
                                 else tables[index] - {fact})
                done.append(change)
        return (type(state)(tables) if done else state), done


class _NamedFacts:
    """A compiled state seen through :class:`~rhtn.hddl.bindings.Facts`, in names."""

    __slots__ = ("compiled", "state")

    def __init__(self, compiled: CompiledProblem, state: Any) -> None:
        self.compiled = compiled
        self.state = state

    def holds(self, predicate: str, args: tuple[str, ...]) -> bool:
        c = self.compiled
        fact = tuple(c.ids[a] for a in args)
        index = c.table.get(predicate)
        if index is None:
            return fact in c.static.get(predicate, ())
        return fact in self.state[index]

    def matching(self, predicate: str) -> list[tuple[str, ...]]:
        c = self.compiled
        index = c.table.get(predicate)
        facts = c.static.get(predicate, ()) if index is None else self.state[index]
        names = c.names
        return sorted(tuple(names[i] for i in f) for f in facts)


def load_world(
    domain_path: str | Path,
    problem_path: str | Path,
    directives_path: str | Path | None = None,
    events_path: str | Path | None = None,
    *,
    max_expansions: int | None = None,
) -> HDDLWorld:
    """Read the four files and compile them into an :class:`HDDLWorld`.

    Raises :class:`~rhtn.errors.HDDLError` naming the file and line on bad input,
    including a file that cannot be read.
    """
    from rhtn.hddl.problem import build
    from rhtn.hddl.reader import read_domain, read_problem

    domain_model = read_domain(_read(domain_path), str(domain_path))
    problem_model = read_problem(_read(problem_path), domain_model, str(problem_path))
    directives = None
    if directives_path is not None:
        directives = read_directives(_read(directives_path), domain_model,
                                     str(directives_path), problem=problem_model)
    events = None
    if events_path is not None:
        events = read_events(_read(events_path), domain_model, problem_model,
                             str(events_path))
    fluent = events.predicates if events is not None else frozenset()
    compiled = CompiledProblem(build(with_fluents(domain_model, fluent), problem_model))
    return HDDLWorld(domain_model, problem_model, compiled, directives, events,
                     max_expansions=max_expansions)


def with_fluents(domain_model: DomainModel, predicates: frozenset[str]) -> DomainModel:
    """A copy of ``domain_model`` in which the world may change ``predicates``.

    The compiler keeps in the state only the predicates some action changes, and bakes
    the others in as constants. The world's events change predicates no action of the
    agent changes, so each gets one action of the world's, ``__world__PRED``, which no
    method uses and whose precondition never holds: the agent can never take it, and
    the compiler keeps the predicate in the state where events can reach it.
    """
    changed = {lit.atom.predicate for a in domain_model.actions.values() for lit in a.effects}
    extra = {}
    for name in sorted(predicates - changed):
        params = domain_model.predicates[name].parameters
        atom = Atom(name, tuple(p.name for p in params))
        action_name = f"__world__{name}"
        extra[action_name] = Action(action_name, params, Or(()), (Literal(atom, True),))
    if not extra:
        return domain_model
    return replace(domain_model, actions={**domain_model.actions, **extra})


def _read(path: str | Path) -> str:
    try:
        return Path(path).read_text(encoding="utf-8")
    except OSError as err:
        raise HDDLError(f"cannot read the file: {err.strerror or err}", str(path)) from None
    except UnicodeDecodeError as err:
        raise HDDLError(f"not UTF-8 text ({err.reason})", str(path)) from None
