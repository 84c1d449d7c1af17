"""The verifier's own evaluator: formulas, quantifiers, types and effects, read directly."""

from __future__ import annotations

from rhtn.hddl.model import (
    TRUE,
    And,
    Atom,
    Equal,
    Exists,
    Forall,
    Imply,
    Literal,
    Not,
    Or,
    Parameter,
)
from rhtn.hddl.verify_eval import (
    Context,
    State,
    Universe,
    effect_changes,
    first_false,
    holds,
    render,
    solutions,
)

# types:  object > device > lamp, fan;  object > switch
UNIVERSE = Universe(
    {"l1": "lamp", "l2": "lamp", "f1": "fan", "s1": "switch", "s2": "switch"},
    {"device": ("object",), "lamp": ("device",), "fan": ("device",), "switch": ("object",)},
)
STATE = State([("wired", ("s1", "l1")), ("wired", ("s2", "f1")), ("on", ("l1",))])
DEVICE = ("device",)


def context(**types: tuple[str, ...]) -> Context:
    return Context(STATE, UNIVERSE, {f"?{name}": value for name, value in types.items()})


def test_types_follow_the_hierarchy_and_either() -> None:
    assert UNIVERSE.of_type(DEVICE) == ("f1", "l1", "l2")
    assert UNIVERSE.of_type(("fan", "switch")) == ("f1", "s1", "s2")
    assert UNIVERSE.of_type(("object",)) == ("f1", "l1", "l2", "s1", "s2")
    assert not UNIVERSE.has_type("s1", DEVICE)
    assert not UNIVERSE.has_type("nobody", ("object",))


def test_open_variables_are_bound_from_facts_and_typed() -> None:
    wired = Atom("wired", ("?s", "?d"))
    assert list(solutions(wired, {}, context(s=("switch",), d=("lamp",)))) == [
        {"?s": "s1", "?d": "l1"}
    ]
    assert not holds(And((wired, Not(Atom("on", ("?d",))))), {"?s": "s1"}, context(d=DEVICE))
    assert holds(And((Not(Atom("on", ("?d",))), wired)), {}, context(d=DEVICE, s=("switch",)))


def test_equality_binds_or_compares() -> None:
    assert list(solutions(Equal("?x", "l2"), {}, context(x=DEVICE))) == [{"?x": "l2"}]
    assert not holds(Equal("?x", "s1"), {}, context(x=DEVICE))
    assert holds(Not(Equal("?x", "?y")), {"?x": "l1"}, context(y=("lamp",)))
    assert not holds(Not(Equal("?x", "?y")), {"?x": "f1"}, context(y=("fan",)))


def test_or_imply_exists_forall() -> None:
    on = Atom("on", ("?d",))
    assert holds(Or((on, Atom("broken", ("?d",)))), {"?d": "l1"}, context())
    assert not holds(Or(()), {}, context())
    assert holds(
        Imply(on, Exists((Parameter("?s", ("switch",)),), Atom("wired", ("?s", "?d")))),
        {"?d": "l1"},
        context(),
    )
    assert holds(Imply(on, TRUE), {"?d": "l2"}, context())
    every_lamp_wired = Forall(
        (Parameter("?l", ("lamp",)),), Exists((Parameter("?s"),), Atom("wired", ("?s", "?l")))
    )
    assert not holds(every_lamp_wired, {}, context())
    assert holds(Forall((Parameter("?f", ("fan",)),), Not(on)), {"?d": "f1"}, context())


def test_quantified_variables_are_local() -> None:
    # ?d outside stays l2 whatever the exists tries inside.
    inner = Exists((Parameter("?d", DEVICE),), Atom("on", ("?d",)))
    assert list(solutions(And((inner, Equal("?d", "l2"))), {}, context(d=DEVICE))) == [{"?d": "l2"}]


def test_first_false_names_the_conjunct_and_render_substitutes() -> None:
    formula = And((Atom("on", ("?d",)), Not(Atom("wired", ("s1", "?d")))))
    failed = first_false(formula, {"?d": "l1"}, context())
    assert failed is not None
    assert render(failed, {"?d": "l1"}) == "(not (wired s1 l1))"
    assert first_false(formula, {"?d": "f1"}, context()) == Atom("on", ("?d",))
    assert render(Forall((Parameter("?x", ("lamp", "fan")),), Atom("on", ("?x",)))) == (
        "(forall (?x - (either lamp fan)) (on ?x))"
    )


def test_effects_delete_then_add() -> None:
    state = State([("on", ("l1",))])
    deletes, adds = effect_changes(
        (Literal(Atom("on", ("?d",)), False), Literal(Atom("on", ("?d",)), True)), {"?d": "l1"}
    )
    state.apply(deletes, adds)
    assert state.holds("on", ("l1",))
