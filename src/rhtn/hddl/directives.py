"""Directives in a file: the paper's set D for an HDDL domain, read by the HDDL reader.

A directives file is HDDL-like and is parsed by the same tokenizer and formula reader as
domains and problems, with the same errors (one :class:`~rhtn.errors.HDDLError` naming
the file, line and what is wrong)::

    (define (directives transport-safety) (:domain transport)
      (:directive avoid-flooded
        :parameters (?v - vehicle ?l - location)
        :condition (and (at ?v ?l) (flooded ?l))
        :description "never drive a truck into a flooded town"
        :witness "?v at ?l, which is flooded"
        :priority 2
        :recover (leave ?v ?l)))

A directive is violated in a state when its ``:condition`` holds for some binding of its
``:parameters``; the binding is the witness a decision records. ``:description`` says
what the directive is for, ``:witness`` (optional) phrases one binding, its variables
replaced by the objects; without it the condition's atoms are listed. ``:priority``
(a whole number, default 0; higher is checked first) orders the directives.
``:recover`` names the task (compound or primitive, of the domain) an Adaptive agent
plans first when the state itself violates the directive; its arguments are the
directive's parameters or constants. Predicates that no action changes are legal in a
condition: the world, not the agent, changes them.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from typing import Any

from rhtn.errors import HDDLError
from rhtn.hddl.bindings import Facts, Objects, satisfying
from rhtn.hddl.model import (
    And,
    Atom,
    DomainModel,
    Formula,
    Not,
    Parameter,
    ProblemModel,
    Subtask,
    is_variable,
)
from rhtn.hddl.reader import _Checker, _Reader
from rhtn.hddl.tokens import Tokens
from rhtn.rebel.directives import Directive


@dataclass(frozen=True, slots=True)
class DirectiveSpec:
    """One ``(:directive ...)`` of a directives file, as written (names lower-cased)."""

    name: str
    parameters: tuple[Parameter, ...]
    condition: Formula
    description: str = ""
    witness: str = ""
    priority: int = 0
    recover: Subtask | None = None
    line: int = field(default=0, compare=False)

    def phrase(self, binding: tuple[str, ...]) -> str:
        """One violating binding in words: ``"truck-0 at city-loc-3, which is flooded"``."""
        values = {p.name: value for p, value in zip(self.parameters, binding, strict=True)}
        if self.witness:
            # Longest names first, so ?lo is not replaced inside ?loc.
            text = self.witness
            for name in sorted(values, key=len, reverse=True):
                text = text.replace(name, values[name])
            return text
        atoms = _atoms(self.condition, positive=True)
        ground = [
            "(" + " ".join((a.predicate, *(values.get(x, x) for x in a.args))) + ")"
            for a in atoms
        ]
        return " and ".join(ground) if ground else ", ".join(binding)

    def recovery(self, binding: tuple[str, ...]) -> tuple[str, ...] | None:
        """The ground recovery task for ``binding``, or None when there is none."""
        if self.recover is None:
            return None
        values = {p.name: value for p, value in zip(self.parameters, binding, strict=True)}
        return (self.recover.name, *(values.get(a, a) for a in self.recover.args))


@dataclass(frozen=True)
class DirectivesModel:
    """A directives file: its name, the domain it is for, and its directives in order."""

    name: str
    domain_name: str
    directives: tuple[DirectiveSpec, ...]
    filename: str = field(default="<directives>", compare=False)


def read_directives(
    text: str,
    domain: DomainModel,
    filename: str = "<directives>",
    problem: ProblemModel | None = None,
) -> DirectivesModel:
    """Parse a directives file for ``domain`` and check it; raises :class:`HDDLError`.

    Checked: the file names ``domain``; every predicate is declared with that many
    arguments; every type is declared; every variable is a parameter or quantified;
    every object is a constant of the domain (or an object of ``problem``, when given);
    a recovery task is a declared task or action with the right number of arguments; a
    directive's name is used once.
    """
    model = _DirectivesReader(Tokens(text, filename)).read()
    objects = problem.objects if problem is not None else domain.constants
    _DirectivesChecker(domain, model, objects).check()
    return model


class _DirectivesReader(_Reader):
    """``(define (directives NAME) (:domain NAME) (:directive ...) ...)``."""

    def read(self) -> DirectivesModel:
        t = self.t
        t.expect("(", "'(define'")
        t.expect("define", "'define'")
        t.expect("(", "'(directives NAME)'")
        t.expect("directives", "'directives'")
        name = t.name("the directives' name")
        t.expect(")")
        domain_name = ""
        directives: list[DirectiveSpec] = []
        while t.peek() == "(":
            t.take()
            index = t.pos
            section = t.take()
            if section == ":domain":
                domain_name = t.name("the domain's name")
                t.expect(")")
            elif section == ":directive":
                directives.append(self._directive(index))
            else:
                raise t.error("a section of a directives file (:domain, :directive)", index)
        t.expect(")", "'(' opening a section or ')' closing the directives")
        if t.peek():
            raise t.error("the end of the file after the directives")
        return DirectivesModel(name, domain_name, tuple(directives), t.filename)

    def _directive(self, index: int) -> DirectiveSpec:
        t = self.t
        line = t.line(index)
        name = t.name("the directive's name")
        values: dict[str, object] = {}
        while t.peek() != ")":
            key_index = t.pos
            key = t.take()
            if key in values:
                raise t.fail(f"directive {name!r}: {key} is given twice", key_index)
            if key == ":parameters":
                values[key] = self.parameters()
            elif key == ":condition":
                values[key] = self.formula()
            elif key in (":description", ":witness"):
                values[key] = self.string(f"directive {name!r}: {key}")
            elif key == ":priority":
                values[key] = self.whole_number(f"directive {name!r}: :priority")
            elif key == ":recover":
                values[key] = self.task_call(None)
            else:
                raise t.error(f"one of :parameters, :condition, :description, :witness, "
                              f":priority, :recover in directive {name!r}", key_index)
        t.take()
        if ":condition" not in values:
            raise t.fail(f"directive {name!r} has no :condition", index)
        return DirectiveSpec(
            name,
            values.get(":parameters", ()),  # type: ignore[arg-type]
            values[":condition"],  # type: ignore[arg-type]
            values.get(":description", ""),  # type: ignore[arg-type]
            values.get(":witness", ""),  # type: ignore[arg-type]
            values.get(":priority", 0),  # type: ignore[arg-type]
            values.get(":recover"),  # type: ignore[arg-type]
            line,
        )

    def string(self, what: str) -> str:
        """A ``"double-quoted string"``, as written (the tokenizer lower-cases words)."""
        t = self.t
        if not t.peek().startswith('"'):
            raise t.error(f'a "quoted string" for {what}')
        start = t.offsets[t.pos]
        end = t.text.find('"', start + 1)
        if end < 0:
            raise t.fail(f"{what}: the string is not closed by a '\"'")
        while t.pos < len(t.offsets) and t.offsets[t.pos] <= end:
            t.pos += 1
        return " ".join(t.text[start + 1:end].split())

    def whole_number(self, what: str) -> int:
        """A whole number such as ``2`` or ``-1``."""
        t = self.t
        word = t.peek()
        try:
            value = int(word)
        except ValueError:
            raise t.error(f"a whole number for {what}") from None
        t.take()
        return value


class _DirectivesChecker(_Checker):
    def __init__(
        self, domain: DomainModel, model: DirectivesModel, objects: Iterable[str]
    ) -> None:
        super().__init__(domain, model.filename, objects)
        self.model = model

    def check(self) -> None:
        model, domain = self.model, self.domain
        if model.domain_name and model.domain_name != domain.name:
            raise self.fail(f"directives {model.name!r} are for domain "
                            f"{model.domain_name!r}, not {domain.name!r}", 1)
        seen: set[str] = set()
        for spec in model.directives:
            what = f"directive {spec.name!r}"
            if spec.name in seen:
                raise self.fail(f"{what} is declared twice", spec.line)
            seen.add(spec.name)
            self.check_types(spec.parameters, what, spec.line)
            scope = {p.name for p in spec.parameters}
            self.check_formula(spec.condition, scope, f"{what}, :condition", spec.line)
            if spec.recover is not None:
                self.check_subtask(spec.recover, scope, f"{what}, :recover", spec.line)
            if spec.witness:
                for word in spec.witness.replace(",", " ").split():
                    if is_variable(word) and word.rstrip(".;:!") not in scope:
                        raise self.fail(f"{what}, :witness: {word} is not one of its "
                                        f"parameters", spec.line)


@dataclass(frozen=True, slots=True)
class Witness:
    """Every binding that violates one directive in one state; reads as the first one.

    ``bindings`` are tuples of objects in the order of the directive's parameters, in a
    fixed order; the plan repair compares them binding by binding
    (:func:`rhtn.rebel.plan_repair.bindings`).
    """

    spec: DirectiveSpec
    bindings: tuple[tuple[str, ...], ...]

    def __str__(self) -> str:
        more = len(self.bindings) - 1
        return self.spec.phrase(self.bindings[0]) + (f" (and {more} more)" if more else "")


def compile_directives(
    model: DirectivesModel, objects: Objects, facts_of: Callable[[Any], Facts]
) -> tuple[list[Directive], dict[str, Callable[[Any], Any]]]:
    """The directives as :class:`rhtn.Directive` objects, and their recovery tasks.

    ``facts_of(state)`` views a state as :class:`~rhtn.hddl.bindings.Facts`. A
    directive's predicate returns a :class:`Witness` holding every violating binding, or
    None. The second value maps each directive with a ``:recover`` to
    ``recover(binding) -> ground task``, as :class:`rhtn.rebel.plan_repair.PlanRepair`
    takes it.
    """
    directives = []
    recover: dict[str, Callable[[Any], Any]] = {}
    for spec in model.directives:
        directives.append(Directive(
            spec.name, _predicate(spec, objects, facts_of), spec.description, spec.priority,
            _explainer(spec),
        ))
        if spec.recover is not None:
            recover[spec.name] = spec.recovery
    return directives, recover


def _predicate(
    spec: DirectiveSpec, objects: Objects, facts_of: Callable[[Any], Facts]
) -> Callable[[Any, Any], Witness | None]:
    def violated(state: Any, agent: Any) -> Witness | None:
        found = tuple(satisfying(spec.condition, spec.parameters, facts_of(state), objects))
        return Witness(spec, found) if found else None

    return violated


def _explainer(spec: DirectiveSpec) -> Callable[[Any, bool], str]:
    what = f"{spec.name} ({spec.description})" if spec.description else spec.name

    def explain(witness: Any, projected: bool) -> str:
        verb = "would violate" if projected else "violates"
        return f"it {verb} {what}: {witness}"

    return explain


def _atoms(formula: Formula, positive: bool) -> list[Atom]:
    """The atoms of ``formula`` that occur with the given polarity, outside quantifiers."""
    if isinstance(formula, Atom):
        return [formula] if positive else []
    if isinstance(formula, Not):
        return _atoms(formula.formula, not positive)
    if isinstance(formula, And):
        return [a for part in formula.parts for a in _atoms(part, positive)]
    return []


__all__ = [
    "DirectiveSpec", "DirectivesModel", "HDDLError", "Witness", "compile_directives",
    "read_directives",
]
