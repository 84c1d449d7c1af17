"""An HDDL planning problem ready to plan: the models, the compiled domain, state and tasks.

>>> problem = load("domain.hddl", "p01.hddl")                        # doctest: +SKIP
>>> plan = rhtn.find_plan(problem.domain, problem.state, problem.tasks)  # doctest: +SKIP
>>> [problem.name_task(a) for a in plan]                              # doctest: +SKIP
['drive truck_0 city_loc_2 city_loc_1', ...]
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from rhtn.errors import HDDLError
from rhtn.hddl.checkpoints import add_checkpoints
from rhtn.hddl.compiler import State, compile_problem, is_synthetic
from rhtn.hddl.conditions import Layout
from rhtn.hddl.dead_subtasks import reject_dead_subtasks
from rhtn.hddl.deadends import add_dead_end_checks
from rhtn.hddl.method_order import stops_last
from rhtn.hddl.model import TRUE, Atom, DomainModel, Formula, ProblemModel
from rhtn.hddl.reader import read_domain, read_problem
from rhtn.hddl.seal_order import sealing_exits_first
from rhtn.htn.domain import Domain
from rhtn.htn.tasks import Task


@dataclass(frozen=True)
class Problem:
    """A read and compiled HDDL problem.

    Attributes:
        domain_model: the domain as read (:class:`~rhtn.hddl.model.DomainModel`).
        model: the problem as read (:class:`~rhtn.hddl.model.ProblemModel`).
        domain: the compiled :class:`rhtn.Domain`; its tasks take object ids (ints).
        state: the initial :class:`~rhtn.hddl.compiler.State` (fact tables, then its hash).
        tasks: the initial task list: ``("__top__",)`` for the problem's ``:htn`` and
            ``("__goal__",)`` when it has a goal (both synthetic, see
            :mod:`rhtn.hddl.compiler`).
        goal: the goal formula (TRUE when there is none).
        objects: object names by id.
        layout: where the compiled state keeps each predicate's facts.
    """

    domain_model: DomainModel
    model: ProblemModel
    domain: Domain
    state: State
    tasks: list[Task]
    goal: Formula
    objects: tuple[str, ...]
    layout: Layout = field(repr=False, compare=False)

    def name_task(self, task: Task) -> str:
        """A task or action as HDDL writes it, without parentheses: ``drive truck_0 a b``."""
        names = self.objects
        return " ".join((task[0], *(names[i] for i in task[1:])))

    def facts(self, state: State | None = None) -> list[Atom]:
        """The facts of ``state`` (default: the initial one), static ones included, sorted."""
        state = self.state if state is None else state
        compiled = self.layout
        out: list[Atom] = []
        for predicate, index in compiled.table.items():
            out.extend(Atom(predicate, tuple(self.objects[i] for i in f)) for f in state[index])
        for predicate, facts in compiled.static.items():
            out.extend(Atom(predicate, tuple(self.objects[i] for i in f)) for f in facts)
        return sorted(out, key=lambda a: (a.predicate, a.args))

    @staticmethod
    def is_synthetic(name: str) -> bool:
        """True for a task the compiler added (``__top__``, ``__goal__``, binders)."""
        return is_synthetic(name)


def parse_problem(
    text: str, domain: DomainModel, filename: str = "<problem>", **options: bool
) -> Problem:
    """Read an HDDL problem of ``domain`` (a :class:`DomainModel`) and compile it.

    ``options`` are :func:`~rhtn.hddl.compiler.compile_problem`'s switches
    (``dejavu=False`` and the like, to measure what each buys), ``checkpoints``,
    ``dead_ends``, ``goal_order``, ``dead_subtasks`` and ``seal_order`` (see :func:`build`).
    """
    model = read_problem(text, domain, filename)
    return build(domain, model, **options)


def build(
    domain: DomainModel, model: ProblemModel, *, checkpoints: bool = True,
    dead_ends: bool = True, goal_order: bool = True, dead_subtasks: bool = True,
    seal_order: bool = True, **options: bool
) -> Problem:
    """Compile read models into a :class:`Problem` (``options`` as :func:`parse_problem`).

    ``checkpoints=False`` leaves out the goal checkpoints between the top-level tasks
    (:mod:`rhtn.hddl.checkpoints`), ``dead_ends=False`` the check for goal literals no
    action to come can make true (:mod:`rhtn.hddl.deadends`), to measure what each buys;
    ``goal_order=False`` keeps the declared method order when the problem has a goal
    (else a loop's unconditional stop comes last, :mod:`rhtn.hddl.method_order`);
    ``dead_subtasks=False`` keeps the decompositions with a subtask that can never be
    decomposed (:mod:`rhtn.hddl.dead_subtasks`); ``seal_order=False`` keeps a loop's
    sealing exit where it is declared (else it is tried first, :mod:`rhtn.hddl.seal_order`).
    """
    compiled = compile_problem(domain, model, **options)
    if goal_order and model.goal != TRUE:
        stops_last(compiled.domain, domain)
    if seal_order:
        sealing_exits_first(compiled.domain, domain)
    if dead_subtasks:
        reject_dead_subtasks(compiled.domain, domain, model, compiled.layout)
    if dead_ends:
        add_dead_end_checks(compiled.domain, domain, model, compiled.layout)
    if checkpoints:
        add_checkpoints(compiled.domain, domain, model, compiled.layout, compiled.objects)
    return Problem(domain, model, compiled.domain, compiled.state, compiled.tasks,
                   model.goal, compiled.objects, compiled.layout)


def load(domain_path: str | Path, problem_path: str | Path, **options: bool) -> Problem:
    """Read an HDDL domain file and problem file and compile them into a :class:`Problem`.

    Raises :class:`~rhtn.errors.HDDLError` (naming the file and line) on bad input,
    including a file that cannot be read. ``options`` as :func:`parse_problem`.
    """
    domain_text = _read(domain_path)
    problem_text = _read(problem_path)
    domain = read_domain(domain_text, str(domain_path))
    return parse_problem(problem_text, domain, str(problem_path), **options)


def _read(path: str | Path) -> str:
    try:
        return Path(path).read_text(encoding="utf-8", errors="replace")
    except OSError as err:
        raise HDDLError(f"cannot read the file: {err.strerror or err}", str(path)) from None
