"""Directives and discrepancies."""

from rhtn.htn.directives import Directive as HtnDirective
from rhtn.rebel.directives import Directive, Discrepancy


def test_default_violation_phrase_uses_name_description_and_witness():
    d = Directive("avoid-red", lambda s, a: 7, "never enter a red zone")
    assert d.violation(7, True) == "it would violate avoid-red (never enter a red zone) at 7"
    assert d.violation(True, False) == "it violates avoid-red (never enter a red zone)"


def test_a_directive_is_the_htn_layers_and_the_rebel_layer_names_the_same_class():
    assert Directive is HtnDirective


def test_discrepancy_knows_whether_it_is_projected():
    d = Directive("x", lambda s, a: True, explain=lambda w, p: f"{'would' if p else 'does'} {w}")
    disc = Discrepancy("projected", d, "hit", 1, ("up", 1))
    assert disc.projected and disc.violation() == "would hit"
