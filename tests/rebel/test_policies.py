"""The policies as values: names, equality, and what each answers."""

import pytest

import rhtn
from rhtn.rebel.policies import PAPER_POLICIES, policy_named


def test_built_in_policies_by_name():
    assert [type(policy_named(p.name)) for p in PAPER_POLICIES] == [
        rhtn.Compliant, rhtn.Nonadaptive, rhtn.Adaptive,
    ]


def test_unknown_policy_name_lists_the_valid_ones():
    with pytest.raises(rhtn.ConfigError, match="unknown agent 'brave'.*compliant, nonadaptive"):
        policy_named("brave")


def test_compliant_does_not_heed_directives_and_the_others_do():
    assert not rhtn.Compliant().heeds_directives
    assert rhtn.Nonadaptive().heeds_directives and rhtn.Adaptive().heeds_directives


def test_policies_compare_by_kind():
    assert rhtn.Adaptive() == rhtn.Adaptive() != rhtn.Nonadaptive()
    assert len({rhtn.Adaptive(), rhtn.Adaptive()}) == 1


def test_nonadaptive_always_abandons():
    answer = rhtn.Nonadaptive().respond(rhtn.Domain("d"), None, None, [])
    assert isinstance(answer, rhtn.Abandon)
