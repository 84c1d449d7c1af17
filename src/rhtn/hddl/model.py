"""What an HDDL domain and problem say, as frozen dataclasses (the reader's output).

The model is plain data, with no planning in it: the planner compiles it
(:mod:`rhtn.hddl.compiler`) and the verifier reads it on its own. Every name is lower
case (HDDL names are case-insensitive). A *term* is a string: a variable starts with
``?`` (``"?truck"``), anything else is an object or a constant (``"truck_0"``).

Shape of a domain::

    DomainModel
      name, requirements                      str, tuple of ":keyword" strings
      types        {type: parent types}       "object" is the root; either-types have 2+
      constants    {name: type}
      predicates   {name: Predicate(name, parameters)}
      tasks        {name: TaskSchema(name, parameters)}     the compound tasks
      actions      {name: Action(name, parameters, precondition, effects)}
      methods      (Method(name, parameters, task, precondition, constraints, subtasks), ...)

and of a problem::

    ProblemModel
      name, domain_name
      objects      {name: type}               the problem's objects and the domain's constants
      init         (Atom, ...)                ground
      htn          TaskNetwork(parameters, subtasks, constraints) or None
      goal         a Formula (TRUE when the problem has no :goal)

A :class:`Parameter` is a variable with its type; its ``types`` hold several names for an
``(either ...)`` type. A precondition is a :data:`Formula` tree of :class:`Atom`,
:class:`Equal`, :class:`Not`, :class:`And`, :class:`Or`, :class:`Imply`,
:class:`Forall` and :class:`Exists`. An effect is a tuple of :class:`Literal`. Subtasks
are :class:`Subtask` in their one total order (the reader turns ``:ordering`` pairs into
it, and refuses an order that is only partial). ``line`` fields say where a construct
starts in its file, for messages.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

ROOT_TYPE = "object"
"""The type every other type descends from."""


def is_variable(term: str) -> bool:
    """True when ``term`` is a variable (``?x``), False for an object or constant."""
    return term.startswith("?")


@dataclass(frozen=True, slots=True)
class Parameter:
    """A typed variable: ``?x - truck`` is ``Parameter("?x", ("truck",))``.

    ``types`` has one name, or several for ``(either a b)``: a value of any of them fits.
    """

    name: str
    types: tuple[str, ...] = (ROOT_TYPE,)


# -- formulas ----------------------------------------------------------------------------


@dataclass(frozen=True, slots=True)
class Atom:
    """``(predicate term ...)``."""

    predicate: str
    args: tuple[str, ...]
    line: int = field(default=0, compare=False)


@dataclass(frozen=True, slots=True)
class Equal:
    """``(= left right)``: the two terms denote the same object."""

    left: str
    right: str


@dataclass(frozen=True, slots=True)
class Not:
    """``(not formula)``."""

    formula: Formula


@dataclass(frozen=True, slots=True)
class And:
    """``(and formula ...)``; ``And(())`` is true (an empty precondition)."""

    parts: tuple[Formula, ...]


@dataclass(frozen=True, slots=True)
class Or:
    """``(or formula ...)``; ``Or(())`` is false."""

    parts: tuple[Formula, ...]


@dataclass(frozen=True, slots=True)
class Imply:
    """``(imply condition consequence)``."""

    condition: Formula
    consequence: Formula


@dataclass(frozen=True, slots=True)
class Forall:
    """``(forall (?x - t ...) body)``: the body holds for every object of those types."""

    variables: tuple[Parameter, ...]
    body: Formula


@dataclass(frozen=True, slots=True)
class Exists:
    """``(exists (?x - t ...) body)``: the body holds for some object of those types."""

    variables: tuple[Parameter, ...]
    body: Formula


Formula = Atom | Equal | Not | And | Or | Imply | Forall | Exists
"""A precondition, constraint or goal formula."""

TRUE: Formula = And(())
"""The empty formula, true in every state."""


@dataclass(frozen=True, slots=True)
class Literal:
    """One effect: ``atom`` becomes true (``positive``) or false (``(not atom)``)."""

    atom: Atom
    positive: bool


# -- the domain --------------------------------------------------------------------------


@dataclass(frozen=True, slots=True)
class Predicate:
    """A declared predicate and its typed parameters."""

    name: str
    parameters: tuple[Parameter, ...]
    line: int = field(default=0, compare=False)


@dataclass(frozen=True, slots=True)
class TaskSchema:
    """A declared compound task (``(:task name :parameters (...))``)."""

    name: str
    parameters: tuple[Parameter, ...]
    line: int = field(default=0, compare=False)


@dataclass(frozen=True, slots=True)
class Action:
    """A primitive task: typed parameters, a precondition and its effects."""

    name: str
    parameters: tuple[Parameter, ...]
    precondition: Formula
    effects: tuple[Literal, ...]
    line: int = field(default=0, compare=False)


@dataclass(frozen=True, slots=True)
class Subtask:
    """One task of a method or task network: ``(id (name term ...))``; ``id`` may be None."""

    id: str | None
    name: str
    args: tuple[str, ...]
    line: int = field(default=0, compare=False)


@dataclass(frozen=True, slots=True)
class Method:
    """A way to decompose ``task`` (a :class:`Subtask` whose id is None).

    ``constraints`` is the method's ``:constraints`` formula (TRUE when absent); like the
    precondition it must hold, on the parameters alone, for the method to apply.
    ``subtasks`` are in their total order.
    """

    name: str
    parameters: tuple[Parameter, ...]
    task: Subtask
    precondition: Formula
    constraints: Formula
    subtasks: tuple[Subtask, ...]
    line: int = field(default=0, compare=False)


@dataclass(frozen=True)
class DomainModel:
    """An HDDL domain: types, constants, predicates, compound tasks, actions, methods.

    Mappings keep declaration order; ``methods`` is in declaration order, the order a
    depth-first planner tries them in.
    """

    name: str
    requirements: tuple[str, ...]
    types: Mapping[str, tuple[str, ...]]
    constants: Mapping[str, str]
    predicates: Mapping[str, Predicate]
    tasks: Mapping[str, TaskSchema]
    actions: Mapping[str, Action]
    methods: tuple[Method, ...]
    filename: str = field(default="<domain>", compare=False)

    def supertypes(self, type_name: str) -> frozenset[str]:
        """``type_name`` and every type it descends from (always including ``object``)."""
        seen = {type_name, ROOT_TYPE}
        todo = [type_name]
        while todo:
            for parent in self.types.get(todo.pop(), ()):
                if parent not in seen:
                    seen.add(parent)
                    todo.append(parent)
        return frozenset(seen)

    def methods_of(self, task: str) -> tuple[Method, ...]:
        """The methods of compound task ``task``, in declaration order."""
        return tuple(m for m in self.methods if m.task.name == task)


# -- the problem -------------------------------------------------------------------------


@dataclass(frozen=True, slots=True)
class TaskNetwork:
    """A problem's ``:htn``: free parameters, subtasks in their total order, constraints."""

    parameters: tuple[Parameter, ...]
    subtasks: tuple[Subtask, ...]
    constraints: Formula = TRUE
    line: int = field(default=0, compare=False)


@dataclass(frozen=True)
class ProblemModel:
    """An HDDL problem: objects, the initial state, the initial task network, the goal.

    ``objects`` holds the problem's objects and the domain's constants, each with its
    type. ``htn`` is None when the problem has no ``:htn`` (nothing to decompose).
    """

    name: str
    domain_name: str
    objects: Mapping[str, str]
    init: tuple[Atom, ...]
    htn: TaskNetwork | None
    goal: Formula = TRUE
    filename: str = field(default="<problem>", compare=False)
