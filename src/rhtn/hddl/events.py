"""Events files: how the world changes between ticks, by schedule or at random.

An events file is HDDL-like and read by the same tokenizer and reader as domains::

    (define (events rainy-week) (:domain trucks)
      (at 3 (flooded north))              ; before the decision of tick 3
      (at 9 (not (flooded north)))
      (each-tick 0.1 (flooded ?l))        ; each tick, with probability 0.1, one random
      (each-tick 0.2 (not (flooded ?l)))) ; binding becomes true (or false)

``(at T literal)`` sets a ground fact before the agent decides at tick ``T`` (0 is the
initial state). ``(each-tick P literal)`` is drawn before every decision from tick 1 on:
with probability ``P`` one binding of its variables, chosen uniformly among all of them
(each variable ranges over the objects of the predicate's parameter type at its place),
is made true, or false for the ``not`` form. The draws do not depend on the state, so one
seed gives every agent the same stream of events.

Every predicate must be declared, with that many arguments; every object must be the
problem's; probabilities lie in [0, 1]; ticks are whole numbers >= 0.
"""

from __future__ import annotations

import itertools
import random
from dataclasses import dataclass, field

from rhtn.hddl.bindings import Objects
from rhtn.hddl.model import Atom, DomainModel, ProblemModel, is_variable
from rhtn.hddl.reader import _Checker, _Reader
from rhtn.hddl.tokens import Tokens

Fact = tuple[str, tuple[str, ...]]
"""A ground atom: ``("flooded", ("north",))``."""


@dataclass(frozen=True, slots=True)
class Change:
    """One fact made true (``positive``) or false by an event."""

    fact: Fact
    positive: bool

    def __str__(self) -> str:
        atom = "(" + " ".join((self.fact[0], *self.fact[1])) + ")"
        return atom if self.positive else f"(not {atom})"


@dataclass(frozen=True, slots=True)
class Scheduled:
    """``(at tick literal)``: a ground fact set before the decision of ``tick``."""

    tick: int
    change: Change
    line: int = field(default=0, compare=False)


@dataclass(frozen=True, slots=True)
class EachTick:
    """``(each-tick probability literal)``: a random binding of ``atom`` changes."""

    probability: float
    atom: Atom
    positive: bool
    line: int = field(default=0, compare=False)


@dataclass(frozen=True)
class EventsModel:
    """An events file: the scheduled events in tick order and the random ones in order."""

    name: str
    domain_name: str
    scheduled: tuple[Scheduled, ...]
    each_tick: tuple[EachTick, ...]
    filename: str = field(default="<events>", compare=False)

    @property
    def predicates(self) -> frozenset[str]:
        """The predicates the events change (the world's, whatever the actions do)."""
        return frozenset({s.change.fact[0] for s in self.scheduled}
                         | {e.atom.predicate for e in self.each_tick})


def read_events(
    text: str, domain: DomainModel, problem: ProblemModel, filename: str = "<events>"
) -> EventsModel:
    """Parse an events file for ``domain`` and ``problem`` and check it.

    Raises :class:`~rhtn.errors.HDDLError` naming the file, the line and what is wrong.
    """
    model = _EventsReader(Tokens(text, filename)).read()
    _EventsChecker(domain, problem, model).check()
    return model


class EventStream:
    """The changes an events file makes, tick by tick, from a seeded random stream.

    Args:
        model: the events file.
        domain: the domain (for the types of the predicates' parameters).
        objects: the problem's objects by type.
        rng: the random stream (``random.Random(seed)``): the only source of chance.
    """

    def __init__(
        self, model: EventsModel, domain: DomainModel, objects: Objects, rng: random.Random
    ) -> None:
        self.model = model
        self.rng = rng
        self._at: dict[int, list[Change]] = {}
        for event in model.scheduled:
            self._at.setdefault(event.tick, []).append(event.change)
        self._choices = [_instances(e.atom, domain, objects) for e in model.each_tick]

    def changes(self, tick: int) -> list[Change]:
        """The changes before the decision of ``tick``: scheduled first, then random ones."""
        out = list(self._at.get(tick, ()))
        if tick >= 1:
            for event, choices in zip(self.model.each_tick, self._choices, strict=True):
                # Always one draw per rule per tick, so the stream is the same whatever
                # happened in the world.
                if self.rng.random() < event.probability and choices:
                    fact = choices[self.rng.randrange(len(choices))]
                    out.append(Change(fact, event.positive))
        return out


def _instances(atom: Atom, domain: DomainModel, objects: Objects) -> list[Fact]:
    """Every ground instance of ``atom``, its variables typed by the predicate's parameters."""
    params = domain.predicates[atom.predicate].parameters
    types: dict[str, tuple[str, ...]] = {}
    for term, param in zip(atom.args, params, strict=True):
        if is_variable(term):
            types.setdefault(term, param.types)
    variables = list(types)
    facts = []
    for combo in itertools.product(*(objects.of(types[v]) for v in variables)):
        value = dict(zip(variables, combo, strict=True))
        facts.append((atom.predicate, tuple(value.get(a, a) for a in atom.args)))
    return facts


class _EventsReader(_Reader):
    """``(define (events NAME) (:domain NAME) (at ...) (each-tick ...) ...)``."""

    def read(self) -> EventsModel:
        t = self.t
        t.expect("(", "'(define'")
        t.expect("define", "'define'")
        t.expect("(", "'(events NAME)'")
        t.expect("events", "'events'")
        name = t.name("the events' name")
        t.expect(")")
        domain_name = ""
        scheduled: list[Scheduled] = []
        each_tick: list[EachTick] = []
        while t.peek() == "(":
            t.take()
            index = t.pos
            line = t.line()
            head = t.take()
            if head == ":domain":
                domain_name = t.name("the domain's name")
                t.expect(")")
                continue
            if head == "at":
                tick = self._number("a tick (a whole number >= 0)", whole=True)
                atom, positive = self._literal()
                scheduled.append(Scheduled(int(tick), Change((atom.predicate, atom.args),
                                                             positive), line))
            elif head == "each-tick":
                probability = self._number("a probability between 0 and 1", whole=False)
                atom, positive = self._literal()
                each_tick.append(EachTick(probability, atom, positive, line))
            else:
                raise t.error("an event: (at TICK literal) or (each-tick PROBABILITY "
                              "literal), or (:domain NAME)", index)
            t.expect(")", "')' closing the event")
        t.expect(")", "'(' opening an event or ')' closing the events")
        if t.peek():
            raise t.error("the end of the file after the events")
        scheduled.sort(key=lambda s: s.tick)  # stable: same-tick events keep file order
        return EventsModel(name, domain_name, tuple(scheduled), tuple(each_tick), t.filename)

    def _number(self, what: str, whole: bool) -> float:
        t = self.t
        word = t.peek()
        try:
            value = float(int(word)) if whole else float(word)
        except ValueError:
            raise t.error(what) from None
        if (whole and value < 0) or (not whole and not 0.0 <= value <= 1.0):
            raise t.error(what)
        t.take()
        return value

    def _literal(self) -> tuple[Atom, bool]:
        """``(pred term ...)`` or ``(not (pred term ...))``."""
        t = self.t
        t.expect("(", "'(' opening a literal")
        positive = True
        if t.peek() == "not":
            t.take()
            t.expect("(", "'(' opening the atom of (not ...)")
            positive = False
        line = t.line()
        predicate = t.name("a predicate")
        atom = self.atom_body(predicate, line)
        if not positive:
            t.expect(")", "')' closing (not ...)")
        return atom, positive


class _EventsChecker(_Checker):
    def __init__(self, domain: DomainModel, problem: ProblemModel, model: EventsModel) -> None:
        super().__init__(domain, model.filename, problem.objects)
        self.model = model

    def check(self) -> None:
        model, domain = self.model, self.domain
        if model.domain_name and model.domain_name != domain.name:
            raise self.fail(f"events {model.name!r} are for domain {model.domain_name!r}, "
                            f"not {domain.name!r}", 1)
        for event in model.scheduled:
            predicate, args = event.change.fact
            for term in args:
                if is_variable(term):
                    raise self.fail(f"(at {event.tick} ...): {term} is a variable; a "
                                    f"scheduled event changes one ground fact", event.line)
            self.check_atom(Atom(predicate, args), set(), f"(at {event.tick} ...)", event.line)
        for rule in model.each_tick:
            scope = {a for a in rule.atom.args if is_variable(a)}
            self.check_atom(rule.atom, scope, f"(each-tick {rule.probability:g} ...)",
                            rule.line)


__all__ = ["Change", "EachTick", "EventStream", "EventsModel", "Scheduled", "read_events"]
