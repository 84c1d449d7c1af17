"""Directives and discrepancies."""

from rhtn.rebel.directives import Directive, Discrepancy, first_violation


def test_default_violation_phrase_uses_name_description_and_witness():
    d = Directive("avoid-red", lambda s, a: 7, "never enter a red zone")
    assert d.violation(7, True) == "it would violate avoid-red (never enter a red zone) at 7"
    assert d.violation(True, False) == "it violates avoid-red (never enter a red zone)"


def test_first_violation_returns_the_first_violated_directive_and_its_witness():
    ds = [Directive("a", lambda s, g: False), Directive("b", lambda s, g: "zone 2"),
          Directive("c", lambda s, g: True)]
    assert first_violation(ds, None, 0)[0].name == "b"
    assert first_violation(ds, None, 0, skip=frozenset({"b"}))[0].name == "c"


def test_discrepancy_knows_whether_it_is_projected():
    d = Directive("x", lambda s, a: True, explain=lambda w, p: f"{'would' if p else 'does'} {w}")
    disc = Discrepancy("projected", d, "hit", 1, ("up", 1))
    assert disc.projected and disc.violation() == "would hit"
