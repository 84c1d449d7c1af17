"""Means and Student-t confidence intervals, trend slopes, and per-cell summaries."""

import math

import pytest

from rhtn.lab.stats import mean_ci, slope_ci, summarise, t_quantile


@pytest.mark.parametrize(
    ("df", "expected"),
    [  # t(0.975, df) from the standard tables
        (1, 12.7062047),
        (2, 4.3026527),
        (4, 2.7764451),
        (9, 2.2621572),
        (30, 2.0422725),
        (99, 1.9842170),
        (5000, 1.9604386),
    ],
)
def test_t_quantile_matches_the_tables(df, expected):
    assert t_quantile(0.95, df) == pytest.approx(expected, abs=5e-7)


def test_t_quantile_at_other_confidences():
    assert t_quantile(0.99, 10) == pytest.approx(3.1692727, abs=5e-7)
    assert t_quantile(0.90, 3) == pytest.approx(2.3533634, abs=5e-7)


def test_ci_of_a_known_sample_matches_a_hand_computation():
    # 1..5: mean 3, s^2 = 10/4 = 2.5, se = sqrt(2.5/5) = 0.7071068,
    # half width = 2.7764451 * 0.7071068 = 1.9632432
    s = mean_ci([1, 2, 3, 4, 5])
    assert s.mean == 3
    assert s.n == 5
    assert s.ci_low == pytest.approx(3 - 1.9632432, abs=1e-6)
    assert s.ci_high == pytest.approx(3 + 1.9632432, abs=1e-6)


def test_one_value_has_a_mean_but_no_interval():
    s = mean_ci([4.0])
    assert s.mean == 4.0 and s.n == 1
    assert math.isnan(s.ci_low) and math.isnan(s.ci_high)


def test_zero_variance_gives_an_interval_of_width_zero():
    s = mean_ci([2, 2, 2, 2])
    assert (s.mean, s.ci_low, s.ci_high) == (2, 2, 2)


def test_mean_of_nothing_is_refused():
    with pytest.raises(ValueError, match="no values"):
        mean_ci([])


def test_slope_of_an_exact_line_has_zero_width():
    s = slope_ci([0, 1, 2, 3], [1, 3, 5, 7])
    assert (s.slope, s.ci_low, s.ci_high) == pytest.approx((2, 2, 2))


def test_slope_interval_matches_a_hand_computation():
    # x = 0,1,2,3; y = 1,3,5,7.5: slope = sum(dx*dy)/sxx = 10.75/5 = 2.15, intercept
    # 4.125 - 2.15*1.5 = 0.9; residuals .1, -.05, -.2, .15, SSE = 0.075;
    # se = sqrt(SSE/(n-2)/sxx) = sqrt(0.0075) = 0.0866025; t(0.975, 2) = 4.3026527
    # -> half width 0.3726206
    s = slope_ci([0, 1, 2, 3], [1, 3, 5, 7.5])
    assert s.slope == pytest.approx(2.15)
    assert s.ci_high - s.slope == pytest.approx(0.3726206, abs=1e-6)


def test_slope_needs_two_distinct_x():
    with pytest.raises(ValueError):
        slope_ci([1], [1])
    with pytest.raises(ValueError):
        slope_ci([1, 1], [1, 2])
    assert math.isnan(slope_ci([0, 1], [0, 1]).ci_low)


def test_summarise_groups_by_world_agent_and_p_and_skips_absent_measures():
    rows = [
        {"world": "w", "agent": "a", "p": "0.1", "goals": 1, "gold": None},
        {"world": "w", "agent": "a", "p": "0.1", "goals": 3, "gold": None},
        {"world": "w", "agent": "a", "p": "0", "goals": 5, "gold": None},
    ]
    cells = summarise(rows, lambda world: ("goals", "gold"))
    assert [(c.p, c.measure, c.summary.mean, c.summary.n) for c in cells] == [
        ("0", "goals", 5.0, 1),
        ("0.1", "goals", 2.0, 2),
    ]


def test_an_interval_is_clipped_to_the_bounds_of_the_measure():
    from rhtn.lab.stats import mean_ci

    s = mean_ci([5, 5, 4, 5], bounds=(0, 5))
    assert s.ci_high == 5 and s.ci_low < s.mean == 4.75
    assert mean_ci([0, 0, 1, 0], bounds=(0, 1)).ci_low == 0


def test_measure_bounds_come_from_the_worlds_registry():
    from rhtn.lab.measures import measure_bounds

    assert measure_bounds("oreschu", "goals") == (0, 5)
    assert measure_bounds("monster", "gold")[1] < math.inf  # the coins of every gold cell
    assert measure_bounds("monster", "deaths") == (0, 1)
    assert measure_bounds("oreschu", "penalty") == (0, math.inf)


def test_the_pooled_interval_is_that_of_every_value_together():
    from rhtn.lab.stats import Summary, mean_ci, pooled_ci

    groups = [[0, 1, 1, 0, 1], [1, 1, 0], [0, 0, 0, 1]]
    together = mean_ci([v for g in groups for v in g])
    pooled = pooled_ci([mean_ci(g) for g in groups])
    assert math.isclose(pooled.mean, together.mean)
    assert math.isclose(pooled.ci_low, together.ci_low)
    assert math.isclose(pooled.ci_high, together.ci_high)
    # Summaries made by hand carry no sd: it is read back from their half widths.
    bare = [Summary(s.mean, s.ci_low, s.ci_high, s.n) for s in map(mean_ci, groups)]
    assert math.isclose(pooled_ci(bare).ci_low, together.ci_low)
