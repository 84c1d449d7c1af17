"""The sweep grid: --p, --agents and --world parsing, canonical p keys, world seeds."""

import pytest

from rhtn.errors import ConfigError
from rhtn.lab.grid import (
    Grid,
    p_key,
    paper_grid,
    parse_agents,
    parse_probabilities,
    parse_worlds,
    world_seed,
)
from rhtn.worlds.variants import PAPER_VARIANTS


def test_range_includes_both_ends_and_has_no_float_drift():
    ps = parse_probabilities("0:0.5:0.05")
    assert len(ps) == 11
    assert [p_key(p) for p in ps] == [
        "0", "0.05", "0.1", "0.15", "0.2", "0.25", "0.3", "0.35", "0.4", "0.45", "0.5"
    ]  # fmt: skip
    assert ps[3] == 0.15  # the double nearest to 0.15, not 0.15000000000000002


def test_p_from_a_range_and_from_a_list_have_the_same_key():
    from_range = parse_probabilities("0:0.5:0.05")[3]
    from_list = parse_probabilities("0.15")[0]
    assert p_key(from_range) == p_key(from_list) == p_key(0.1 + 0.05) == "0.15"


def test_list_is_sorted_and_free_of_duplicates():
    assert parse_probabilities("0.2, 0,0.1,0.10") == (0.0, 0.1, 0.2)


def test_single_value_range():
    assert parse_probabilities("0.3:0.3:0.1") == (0.3,)


def test_p_key_is_canonical_text():
    assert p_key(0) == "0"
    assert p_key(-0.0) == "0"
    assert p_key(1) == "1"
    assert p_key("0.50") == "0.5"
    assert p_key(1e-9) == "0.000000001"
    with pytest.raises(ConfigError, match="not a finite number"):
        p_key(float("nan"))


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("0:0.5", "three numbers"),
        ("a,b", "value 'a' is not a number"),
        ("0:x:0.1", "stop 'x' is not a number"),
        ("0:0.5:0", "step must be positive"),
        ("0.5:0:0.1", "below start"),
        ("0:0.5:0.3", "not start 0 plus a whole number of steps"),
        ("0,1.5", "outside"),
        ("", "empty"),
        ("0,,1", "empty item"),
        ("nan", "not a finite number"),
    ],
)
def test_bad_p_is_refused_with_a_message_naming_the_problem(text, message):
    with pytest.raises(ConfigError, match=message) as info:
        parse_probabilities(text)
    assert "--p" in str(info.value)


def test_agents_are_parsed_in_order_without_duplicates():
    assert parse_agents("adaptive, Compliant,adaptive") == ("adaptive", "compliant")
    assert parse_agents("compliant,nonadaptive,adaptive") == PAPER_VARIANTS


def test_unknown_agent_is_refused_naming_it_and_the_choices():
    with pytest.raises(ConfigError, match=r"unknown agent 'coward'; choose from compliant"):
        parse_agents("adaptive,coward")


def test_worlds_all_and_unknown():
    available = ("oreschu", "monster")
    assert parse_worlds("all", available) == available
    assert parse_worlds("monster", available) == ("monster",)
    with pytest.raises(ConfigError, match="unknown world 'reschu'"):
        parse_worlds("reschu", available)


def test_world_seed_is_shared_by_all_agents_and_probabilities():
    grid = Grid(("oreschu", "monster"), PAPER_VARIANTS, (0.0, 0.25, 0.5), 4, base_seed=7)
    seeds = {}
    for spec in grid.specs():
        seeds.setdefault((spec.world, spec.episode), set()).add(spec.seed)
    assert all(len(s) == 1 for s in seeds.values())
    distinct = {next(iter(s)) for s in seeds.values()}
    assert len(distinct) == 8  # different episodes and worlds get different maps


def test_world_seed_depends_on_base_seed_world_and_episode_only():
    assert world_seed(0, "oreschu", 3) == world_seed(0, "oreschu", 3)
    assert world_seed(0, "oreschu", 3) != world_seed(1, "oreschu", 3)
    assert world_seed(0, "oreschu", 3) != world_seed(0, "monster", 3)
    assert 0 <= world_seed(0, "oreschu", 3) < 2**63


def test_world_seed_is_pinned_across_versions():
    # Changing the derivation would silently change every stored experiment.
    assert world_seed(0, "oreschu", 0) == 6518746248236947820


def test_a_wider_grid_reuses_the_seeds_of_the_narrower_one():
    narrow = {s.key: s.seed for s in Grid(("oreschu",), ("adaptive",), (0.1,), 3).specs()}
    wide = {s.key: s.seed for s in Grid(("oreschu",), PAPER_VARIANTS, (0.0, 0.1), 10).specs()}
    assert all(wide[key] == seed for key, seed in narrow.items())


def test_grid_size_and_paper_grid():
    assert len(paper_grid()) == 6600
    assert len(list(paper_grid().specs())) == 6600
    grid = Grid(("oreschu",), ("adaptive", "compliant"), (0.0, 0.5), 3)
    assert len(grid) == len(list(grid.specs())) == 12


@pytest.mark.parametrize("episodes", [0, -1, 2.5, True])
def test_grid_refuses_a_bad_episode_count(episodes):
    with pytest.raises(ConfigError, match="--episodes"):
        Grid(("oreschu",), ("adaptive",), (0.0,), episodes)
