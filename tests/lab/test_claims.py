"""The paper's claims table and each kind of check, on cells with known numbers."""

import pytest

from rhtn.lab.claims import CLAIMS, FAILS, HOLDS, UNTESTED, check_claims
from rhtn.lab.stats import Cell, Summary


def _cells(world, measure, agent, means, half=0.1, n=100):
    """One cell per p = 0, 0.1, ... with the given means and CI half width."""
    return [
        Cell(world, agent, str(round(i / 10, 1)) if i else "0", measure,
             Summary(m, m - half, m + half, n))
        for i, m in enumerate(means)
    ]  # fmt: skip


def _verdict(cells, ident):
    (verdict,) = [v for v in check_claims(cells) if v.claim.ident == ident]
    return verdict


def test_the_table_has_the_21_cells_of_spec_section_4():
    assert len(CLAIMS) == 21
    assert len({c.ident for c in CLAIMS}) == 21
    assert {c.world for c in CLAIMS} == {"oreschu", "monster"}


def test_range_and_rising_trend_hold_when_the_curve_rises_inside_the_range():
    cells = _cells("oreschu", "goals", "compliant", [2.1, 2.3, 2.5, 2.7])
    v = _verdict(cells, "oreschu.goals.compliant")
    assert v.status == HOLDS
    assert "2.1-2.7" in v.measured and "slope +2 per unit p" in v.measured
    assert v.why == ""


def test_range_fails_naming_the_probabilities_outside_it():
    cells = _cells("oreschu", "goals", "nonadaptive", [2.2, 1.5, 1.4])
    v = _verdict(cells, "oreschu.goals.nonadaptive")
    assert v.status == FAILS
    assert v.why.startswith(
        "The 95% interval lies below 2-2.5 at p = 0.1, 0.2 (2 of 3 probabilities): "
        "over all p the mean is 1.7, 15% below the band"
    )


def test_an_interval_that_overlaps_the_range_counts_as_consistent():
    cells = _cells("oreschu", "goals", "adaptive", [3.95, 4.55], half=0.1)
    assert _verdict(cells, "oreschu.goals.adaptive").status == HOLDS


def test_a_flat_curve_does_not_show_a_trend():
    cells = _cells("oreschu", "goals", "compliant", [2.5, 2.4, 2.6, 2.5])
    v = _verdict(cells, "oreschu.goals.compliant")
    assert v.status == FAILS
    assert "includes 0, so no rising trend" in v.why


def test_a_trend_the_wrong_way_says_so():
    cells = _cells("oreschu", "discrepancies", "compliant", [4.2, 4.6, 5.0, 5.4])
    v = _verdict(cells, "oreschu.discrepancies.compliant")
    assert v.status == FAILS
    assert "rises with p instead of falling" in v.why


def test_a_trend_needs_three_probabilities():
    cells = _cells("oreschu", "goals", "compliant", [2.5, 2.6])
    v = _verdict(cells, "oreschu.goals.compliant")
    assert v.status == UNTESTED
    assert "three or more" in v.why


def test_zero_holds_only_when_every_mean_is_zero():
    zero = _cells("monster", "deaths", "adaptive", [0, 0, 0], half=0)
    assert _verdict(zero, "monster.deaths.adaptive").status == HOLDS
    some = _cells("monster", "deaths", "adaptive", [0, 0.02, 0], half=0.02)
    v = _verdict(some, "monster.deaths.adaptive")
    assert v.status == FAILS
    assert "above 0 at 1 of 3 probabilities" in v.why


def test_rankings_compare_the_means_over_all_p_with_every_other_agent():
    cells = (
        _cells("monster", "goals", "compliant", [1.0, 1.1])
        + _cells("monster", "goals", "nonadaptive", [0.8, 0.9])
        + _cells("monster", "goals", "adaptive", [1.5, 1.6])
    )
    verdicts = {v.claim.ident: v for v in check_claims(cells)}
    assert verdicts["monster.goals.adaptive"].status == HOLDS
    assert verdicts["monster.goals.nonadaptive"].status == HOLDS
    assert verdicts["monster.goals.compliant"].status == HOLDS
    assert "highest at 2 of 2 p" in verdicts["monster.goals.adaptive"].measured
    swapped = (
        _cells("monster", "goals", "compliant", [1.0, 1.1])
        + _cells("monster", "goals", "nonadaptive", [1.2, 1.3])
        + _cells("monster", "goals", "adaptive", [1.1, 1.1])
    )
    verdicts = {v.claim.ident: v for v in check_claims(swapped)}
    assert verdicts["monster.goals.adaptive"].status == FAILS
    assert (
        verdicts["monster.goals.adaptive"].why == "Nonadaptive scored as high or higher over all p."
    )
    assert verdicts["monster.goals.compliant"].status == FAILS


@pytest.mark.parametrize(
    ("adaptive", "status"), [(75, HOLDS), (65, HOLDS), (100, FAILS), (50, FAILS)]
)
def test_about_half_is_a_ratio_within_a_factor_1_25_of_one_half(adaptive, status):
    cells = _cells("oreschu", "penalty", "compliant", [150, 150]) + _cells(
        "oreschu", "penalty", "adaptive", [adaptive, adaptive]
    )
    assert _verdict(cells, "oreschu.penalty.adaptive").status == status


def test_claims_about_agents_or_worlds_not_swept_are_not_tested():
    cells = _cells("oreschu", "penalty", "adaptive", [70, 72])
    verdicts = {v.claim.ident: v for v in check_claims(cells)}
    assert verdicts["oreschu.penalty.adaptive"].status == UNTESTED
    assert "no compliant agent" in verdicts["oreschu.penalty.adaptive"].why
    assert verdicts["monster.gold.adaptive"].status == UNTESTED
    assert all(v.status == UNTESTED for k, v in verdicts.items() if k.startswith("monster"))


def test_a_miss_carries_its_cause_when_the_data_show_the_premise():
    # Adaptive: goals rise with p, and at p = 0 the failing agents spent their 38 points.
    cells = _cells("oreschu", "goals", "adaptive", [3.4, 4.9, 5.0]) + _cells(
        "oreschu", "penalty", "adaptive", [103, 60, 55]
    )
    why = _verdict(cells, "oreschu.goals.adaptive").why
    assert "back and forth until its 38 points run out (1.6 of 5 agents" in why
    assert why.endswith(".")


def test_no_cause_is_given_when_the_premise_is_absent():
    # the same goals, but the agents that fail did not spend their points
    cells = _cells("oreschu", "goals", "adaptive", [3.4, 4.9, 5.0]) + _cells(
        "oreschu", "penalty", "adaptive", [20, 60, 55]
    )
    v = _verdict(cells, "oreschu.goals.adaptive")
    assert v.status == FAILS and "back and forth" not in v.why


def test_a_near_miss_is_reported_as_one_and_no_cause_is_invented():
    # Compliant penalty dips below the band at one p only; the mean over all p is inside.
    cells = _cells("oreschu", "penalty", "compliant", [150, 130, 150])
    v = _verdict(cells, "oreschu.penalty.compliant")
    assert v.status == FAILS
    assert "over all p the mean is 143, inside 140-160; only 1 of 3 probabilities miss" in v.why
    assert "red steps" not in v.why


def test_a_miss_at_another_level_says_so_and_claims_no_cause():
    cells = _cells("oreschu", "penalty", "compliant", [130, 128, 126])
    why = _verdict(cells, "oreschu.penalty.compliant").why
    assert "over all p the mean is 128, 8.57% below the band" in why
    assert "no cause is known" in why


def test_a_bound_tests_the_interval_of_the_pooled_mean_not_each_p():
    # Every p's interval reaches over 0.5, but the mean over all p is 0.49: it fails.
    low = _cells("monster", "deaths", "compliant", [0.48, 0.5, 0.49], half=0.1)
    v = _verdict(low, "monster.deaths.compliant")
    assert v.status == FAILS
    assert "95% interval of the mean over all p" in v.why and "above 0.5" in v.why
    high = _cells("monster", "deaths", "compliant", [0.55, 0.6, 0.58], half=0.1)
    v = _verdict(high, "monster.deaths.compliant")
    assert v.status == HOLDS and "over all p, 95% interval" in v.measured
