"""Repair strategies: validated values, one domain per strategy and world."""

from __future__ import annotations

import pytest

from rhtn import ConfigError
from rhtn.worlds import Oreschu
from rhtn.worlds.strategies import Strategy


def test_the_default_strategy_is_the_papers_repair_one_action_ahead():
    assert Strategy() == Strategy("greedy", 1)
    world = Oreschu()
    assert world.domain_for(Strategy()) is world.domain


def test_each_strategy_gets_its_own_domain_once():
    world = Oreschu()
    plan = world.domain_for(Strategy("plan"))
    assert plan is world.domain_for(Strategy("plan")) and plan is not world.domain
    wait = world.domain_for(Strategy("wait", patience=3))
    assert wait.is_action("stay") and not plan.is_action("stay")


@pytest.mark.parametrize(
    ("fields", "message"),
    [
        ({"repair": "hope"}, "unknown repair 'hope'; choose one of greedy, plan, wait"),
        ({"lookahead": 0}, "lookahead must be a whole number >= 1, not 0"),
        ({"patience": -2}, "patience must be a whole number >= 0, not -2"),
    ],
)
def test_a_bad_strategy_is_refused_by_name(fields, message):
    with pytest.raises(ConfigError, match=message):
        Strategy(**fields)
