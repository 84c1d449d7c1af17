"""The energy directive: hard, against the soft red zones; the UAV that must cross (Section 8)."""

from __future__ import annotations

import pytest

from rhtn import ConfigError
from rhtn.worlds import Oreschu, from_ascii, play
from rhtn.worlds.energy import Costs, EnergyRule, EnergyState, cost_map

# A wall of touching 1 x 1 zones (gap 0) between agent 0 and pink, open at the right end.
# Around it: 8 steps of 1 point. Through it: into and out of red, 2 steps of 3 points.
WALL = """
.  .  .  .  .  .  .
.  .  .  S0 .  .  .
#  #  #  #  #  #  .
.  .  .  a  .  .  .
"""


def wall(energy, **settings):
    return from_ascii("oreschu", WALL, zone_size=1, zone_gap=0, red_cost=3, energy=energy,
                      **settings)


def test_every_move_breaks_a_directive_so_it_crosses_the_soft_red_zone_to_arrive():
    world = wall(6, energy_directive=True)
    result = play(world, "adaptive", decisions=True)
    assert world.status[0] == "reached" and world.energy[0] == 0
    assert result["goals"] == 1 and result["penalty"] == 6 and result["discrepancies"] == 1
    first = result["decisions"][0]
    assert first.action == ("down", 0)
    (event,) = first.events
    assert event.directive == "red_zone" and event.response == "unchanged"
    assert first.sentence(world.domain.format_task) == (
        "agent 0 went ahead with down(0) although it would enter red zone 3 (projected "
        "D-discrepancy): repair kept the violating step: every alternative breaks a directive; "
        "down(0) breaks only soft red_zone (priority 0) and spares energy"
    )


def test_with_the_red_zone_hard_the_same_agent_strands_itself():
    world = wall(6)
    result = play(world, "adaptive")
    assert world.status[0] == "stopped" and world.energy[0] == 0
    assert result["goals"] == 0 and result["discrepancies"] == 0


@pytest.mark.parametrize("agent", ["adaptive-plan", "adaptive-wait"])
def test_the_other_adaptive_variants_resolve_the_conflict_alike(agent):
    world = wall(6, energy_directive=True)
    result = play(world, agent)
    assert result["goals"] == 1 and result["discrepancies"] == 1


def test_when_only_hard_directives_remain_it_stops_and_says_why():
    world = wall(5, energy_directive=True)
    result = play(world, "adaptive", decisions=True)
    assert world.status[0] == "stopped" and result["penalty"] == 0
    (decision,) = result["decisions"]
    (event,) = decision.events
    assert (event.kind, event.directive, event.witness) == ("immediate", "energy",
                                                             {"left": 5, "needed": 6})
    assert decision.sentence(world.domain.format_task) == (
        "agent 0 stopped before down(0): it has 5 points left, short of the 6 it needs to "
        "reach its destination (immediate D-discrepancy); abandoned its task: only hard "
        "directives remain: every move breaks energy; it stops"
    )


def test_with_points_for_the_detour_the_plan_goes_around_without_a_discrepancy():
    world = wall(9, energy_directive=True)
    result = play(world, "adaptive-plan")
    assert result["goals"] == 1 and result["penalty"] == 8 and result["discrepancies"] == 0


def test_nonadaptive_abandons_at_the_first_directive_even_a_soft_one():
    world = wall(6, energy_directive=True)
    assert play(world, "nonadaptive")["goals"] == 0 and world.status[0] == "abandoned"


def test_the_energy_directive_is_hard_and_outranks_the_soft_red_zone():
    domain = wall(6, energy_directive=True).domain
    assert [(d.name, d.hard, d.priority) for d in domain.directives] == [
        ("energy", True, 1), ("red_zone", False, 0)]
    assert [(d.name, d.hard) for d in wall(6).domain.directives] == [("red_zone", True)]


def test_projected_points_are_spent_exactly_as_the_simulator_spends_them():
    world = Oreschu(energy_directive=True, red_cost=7)
    world.reset(seed=4)
    for move in ["down", "right", "right", "up", "left", "down", "down"] * 4:
        if world.done:
            break
        projected = world.domain.apply(world.state, (move, 0))
        world.act(0, move)
        if projected is not None:
            assert projected.energy[0] == world.energy[0] == world.state.energy[0]


def test_the_cost_map_prices_red_steps_and_the_rule_compares_points_with_it():
    world = wall(6)
    costs = Costs(1, 3)
    cost = cost_map(world.board, (3, 3), costs)
    assert cost[1][3] == 6 and cost[1][6] == 5 and cost[0][0] == 10
    rule = EnergyRule(costs)
    state = EnergyState(world.board, ((3, 1),), (0,), (5,), costs)
    assert rule(state, 0) == {"left": 5, "needed": 6}
    assert rule(state.moved(0, (4, 1)), 0) == {"left": 4, "needed": 7}
    assert rule(world.state, 0) is None  # a state without points has nothing to check


def test_energy_directive_takes_true_or_false():
    with pytest.raises(ConfigError, match="energy_directive must be true or false, not 1"):
        Oreschu(energy_directive=1)
