"""Repair strategies: validated values, one domain per strategy and world."""

from __future__ import annotations

import pytest

from rhtn import ConfigError
from rhtn.worlds import Oreschu
from rhtn.worlds.strategies import GreedyRepair, PlanRepair, Strategy, WaitRepair


def test_the_default_strategy_is_the_papers_repair_one_action_ahead():
    assert Strategy() == Strategy(GreedyRepair(), 1)
    world = Oreschu()
    assert world.domain_for(Strategy()) is world.domain


def test_each_strategy_gets_its_own_domain_once():
    world = Oreschu()
    plan = world.domain_for(Strategy(PlanRepair()))
    assert plan is world.domain_for(Strategy(PlanRepair())) and plan is not world.domain
    wait = world.domain_for(Strategy(WaitRepair(patience=3)))
    assert wait.is_action("stay") and not plan.is_action("stay")


def test_a_bad_strategy_is_refused_by_name():
    with pytest.raises(ConfigError, match="lookahead must be a whole number >= 1, not 0"):
        Strategy(lookahead=0)
    with pytest.raises(ConfigError, match="patience must be a whole number >= 0, not -2"):
        WaitRepair(patience=-2)


def test_a_trace_records_the_lookahead_and_a_repairs_own_settings():
    assert Strategy().agent_options() == {}
    assert Strategy(PlanRepair(), 3).agent_options() == {"lookahead": 3}
    assert Strategy(WaitRepair(5)).agent_options() == {"lookahead": 1, "patience": 5}
