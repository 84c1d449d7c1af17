"""The agent variants by name, their options, and lookahead in a world."""

from __future__ import annotations

import pytest

from rhtn import Adaptive, ConfigError, Nonadaptive
from rhtn.worlds import from_ascii, play, run_episode
from rhtn.worlds.strategies import GreedyRepair, PlanRepair, WaitRepair
from rhtn.worlds.variants import CAREFUL, EXTENDED, VARIANTS, choose, variant_named


def test_every_variant_is_known_by_name_and_plays_an_episode():
    assert list(VARIANTS) == ["compliant", "nonadaptive", "adaptive", "adaptive-plan",
                              "adaptive-wait"]
    for name in VARIANTS:
        result = run_episode("oreschu", name, 0.2, 3)
        assert result["agent"] == name
        if name in CAREFUL:
            assert result["discrepancies"] == 0


def test_an_unknown_variant_and_a_misplaced_patience_are_refused():
    with pytest.raises(ConfigError, match="unknown agent 'brave'; choose a variant: compliant"):
        variant_named("brave")
    with pytest.raises(ConfigError, match="patience is an option of adaptive-wait, not of "
                                          "adaptive-plan"):
        variant_named("adaptive-plan", patience=3)
    with pytest.raises(ConfigError, match="patience must be a whole number >= 0, not -1"):
        variant_named("adaptive-wait", patience=-1)


def test_a_variant_holds_its_policy_and_repair_as_objects():
    assert CAREFUL == ("nonadaptive", "adaptive", "adaptive-plan", "adaptive-wait")
    assert EXTENDED == ("adaptive-plan", "adaptive-wait")
    assert variant_named("adaptive-plan").repair == PlanRepair()
    assert variant_named("adaptive-wait", patience=7).repair == WaitRepair(7) != WaitRepair(8)
    assert variant_named("adaptive-wait", patience=7).policy is Adaptive


def test_an_agent_argument_is_a_name_a_policy_class_or_a_policy():
    chosen = choose("adaptive-plan", lookahead=3)
    assert (chosen.name, chosen.policy, chosen.strategy.repair, chosen.strategy.lookahead) == (
        "adaptive-plan", Adaptive(), PlanRepair(), 3)
    assert choose(Nonadaptive).policy == Nonadaptive() == choose(Nonadaptive()).policy
    assert choose(Adaptive()).strategy.repair == GreedyRepair()
    with pytest.raises(ConfigError, match=r"a policy is a name \(compliant, .*\), a Policy "
                                          r"subclass or a Policy instance, not 3"):
        choose(3)  # type: ignore[arg-type]


def test_lookahead_below_one_is_refused_before_the_episode_starts():
    with pytest.raises(ConfigError, match="lookahead must be a whole number >= 1, not 0"):
        run_episode("oreschu", "adaptive", lookahead=0)


# Zone 0 lies three steps down agent 0's route to pink (vertical distance first).
# These maps were drawn for SPEC v1's readings (vertical step first; an Adaptive
# agent does not abandon a covered destination), which their decisions pin.
V1 = {"step_order": "vertical", "abandon_covered_goal": False}

AHEAD = """
S0 .  .  .
.  .  .  .
.  .  .  .
#  #  .  .
#  #  .  .
a  .  .  .
"""


def test_lookahead_3_refuses_a_move_in_a_world_that_lookahead_1_accepts():
    near = from_ascii("oreschu", AHEAD, **V1)
    result = play(near, "nonadaptive", decisions=True)
    assert [d.action for d in result["decisions"][:2]] == [("down", 0), ("down", 0)]
    assert near.state.cells[0] == (0, 2) and near.status[0] == "abandoned"

    far = from_ascii("oreschu", AHEAD, **V1)
    result = play(far, "nonadaptive", lookahead=3, decisions=True)
    (refusal,) = result["decisions"]
    assert refusal.status == "abandoned" and far.state.cells[0] == (0, 0)
    (event,) = refusal.events
    assert (event.depth, event.trigger, event.action) == (3, ("down", 0), ("down", 0))
    assert "(projected D-discrepancy, 3 actions ahead at down(0))" in refusal.sentence()


def test_the_greedy_repair_looking_3_ahead_turns_away_early_to_a_clear_move():
    world = from_ascii("oreschu", AHEAD, **V1)
    first = play(world, "adaptive", lookahead=3, decisions=True)["decisions"][0]
    assert first.action == ("right", 0)
    assert first.events[0].note == "6 steps from pink, clear 3 actions ahead"
    # One action ahead, down is accepted.
    world = from_ascii("oreschu", AHEAD, **V1)
    assert play(world, "adaptive", decisions=True)["decisions"][0].action == ("down", 0)


def test_the_plan_looking_3_ahead_spells_out_its_detour_and_arrives():
    world = from_ascii("oreschu", AHEAD, **V1)
    result = play(world, "adaptive-plan", lookahead=3, decisions=True)
    assert result["goals"] == 1 and result["penalty"] == 9 and result["discrepancies"] == 0
    (event,) = result["decisions"][0].events
    assert event.tasks == (("down", 0), ("down", 0), ("right", 0), ("right", 0),
                           ("reach", 0, 0))
    # Its repaired plan is clear all the way: no other decision meets a discrepancy.
    assert [d.tick for d in result["decisions"] if d.events] == [1]
