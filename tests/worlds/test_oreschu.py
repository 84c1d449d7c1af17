"""O-RESCHU's rules, one hand-drawn scenario each (SPEC section 2)."""

from __future__ import annotations

import pytest

from rhtn import Adaptive, Agent, Nonadaptive
from rhtn.worlds import Oreschu, from_ascii, play
from rhtn.worlds.oreschu import in_red_zone

# Agent 0 walks right along the top, then down through the zone and out of it onto a.
THROUGH_THE_ZONE = """
S0 .  .  .
.  #  #  .
.  #  #  .
.  a  .  .
"""


def test_a_step_between_plain_cells_costs_one_point():
    world = from_ascii("oreschu", THROUGH_THE_ZONE, energy=100)
    world.act(0, "right")
    assert world.state.cells[0] == (1, 0)
    assert (world.energy[0], world.penalty, world.discrepancies) == (99, 1, 0)


def test_a_step_into_within_and_out_of_red_costs_twenty_each():
    world = from_ascii("oreschu", THROUGH_THE_ZONE, energy=100)
    world.act(0, "right")
    world.act(0, "down")  # into red
    assert (world.penalty, world.discrepancies) == (21, 1)
    world.act(0, "down")  # within red
    assert (world.penalty, world.discrepancies) == (41, 2)
    world.act(0, "down")  # out of red, onto a
    assert (world.penalty, world.discrepancies) == (61, 2)
    assert world.energy[0] == 39
    assert world.status[0] == "reached" and world.reached == 1


def test_points_stop_at_zero_the_agent_stops_and_the_full_cost_counts():
    world = from_ascii("oreschu", THROUGH_THE_ZONE, energy=25)
    world.act(0, "right")
    world.act(0, "down")  # 24 - 20 = 4 left
    world.act(0, "down")  # 4 - 20: 0 left, but 20 more penalty
    assert world.energy[0] == 0
    assert world.penalty == 41
    assert world.status[0] == "stopped"
    world.act(0, "down")  # a stopped agent no longer moves
    assert world.state.cells[0] == (1, 2) and world.penalty == 41
    assert world.done


def test_stay_and_moves_off_the_grid_change_nothing():
    world = from_ascii("oreschu", THROUGH_THE_ZONE)
    world.act(0, "stay")
    world.act(0, "up")
    world.act(0, "left")
    assert world.state.cells[0] == (0, 0) and world.penalty == 0


def test_an_unknown_move_is_refused_by_name():
    world = from_ascii("oreschu", THROUGH_THE_ZONE)
    with pytest.raises(ValueError, match="unknown move 'jump'"):
        world.act(0, "jump")


# Agent 0 heads down first, then right, to a; the zone sits across its path.
ZONE_IN_THE_WAY = """
S0 .  .  .  .
.  .  .  .  .
#  #  .  .  .
#  #  .  .  .
.  .  .  .  .
.  .  a  .  .
"""


def test_nonadaptive_abandons_in_front_of_a_zone_and_stays_put():
    world = from_ascii("oreschu", ZONE_IN_THE_WAY)
    result = play(world, Nonadaptive(), decisions=True)
    assert world.state.cells[0] == (0, 1)
    assert world.status[0] == "abandoned"
    assert result["discrepancies"] == 0 and result["goals"] == 0 and result["penalty"] == 1
    refusal = result["decisions"][-1]
    assert refusal.status == "abandoned"
    assert refusal.events[0].violation == "it would enter red zone 0"


def test_adaptive_steps_around_a_zone_and_reaches_its_destination():
    world = from_ascii("oreschu", ZONE_IN_THE_WAY)
    path = []
    result = play(world, Adaptive(), on_tick=lambda w: path.append(w.state.cells[0]))
    # Down is refused twice; right is closest each time; then down the free column.
    assert path == [(0, 0), (0, 1), (1, 1), (2, 1), (2, 2), (2, 3), (2, 4), (2, 5)]
    assert result["goals"] == 1 and result["discrepancies"] == 0 and result["penalty"] == 7
    assert world.status[0] == "reached"


# The paper's Section 6 example: agent 3 is told (down(3), reach(3, pink)); down enters
# the zone; A(s) = {up, left, right}; left is closest to pink (9 steps against 11).
AGENT_3 = """
S012 b  c  d  .  .  .  .  .  .  .  .
.    .  .  .  .  .  .  .  .  .  .  .
.    .  .  .  .  .  .  .  .  .  .  .
.    .  .  .  .  .  .  .  .  .  .  .
.    .  .  .  .  .  .  .  .  .  .  .
.    .  .  .  .  .  .  .  .  .  3  .
.    .  .  .  .  .  .  .  .  .  #  #
.    .  .  .  .  .  .  .  .  .  #  #
.    .  .  .  .  .  .  .  .  .  .  .
.    .  .  .  .  .  .  .  .  .  .  .
.    .  .  .  .  a  .  .  .  .  .  .
"""


def test_adaptive_agent_3_replaces_down_by_left_as_in_the_paper():
    world = from_ascii("oreschu", AGENT_3, goals={3: "a"})
    agent = Agent(world.domain, Adaptive(), name=3, tasks=[("down", 3), ("reach", 3, 0)])
    decision = agent.decide(world.state, tick=1)
    assert decision.action == ("left", 3)
    event = decision.events[0]
    assert event.kind == "projected" and event.witness == 0
    assert [(task, d) for task, d in event.alternatives] == [
        (("up", 3), 11), (("left", 3), 9), (("right", 3), 11)
    ]
    assert agent.explain(decision) == (
        "agent 3 refused down(3): it would enter red zone 0 (projected D-discrepancy); "
        "took left(3) instead, 9 steps from pink instead of 11"
    )
    assert agent.tasks == [("reach", 3, 0)]


# a is straight below: up, left and right all end 6 steps away; up wins the tie.
STRAIGHT_BELOW = """
.  .  .  .
.  S0 .  .
.  #  #  .
.  #  #  .
.  .  .  .
.  a  .  .
"""


def test_adaptive_breaks_ties_in_the_order_up_down_left_right():
    world = from_ascii("oreschu", STRAIGHT_BELOW)
    agent = Agent(world.domain, Adaptive(), name=0, tasks=[("reach", 0, 0)])
    decision = agent.decide(world.state, tick=1)
    assert decision.action == ("up", 0)
    assert decision.events[0].note == (
        "5 steps from pink, as close as left(0) and first in the order up, down, left, right"
    )


def test_adaptive_straight_behind_a_zone_goes_up_and_down_until_its_points_run_out():
    # A consequence of SPEC's tie order with vertical-first steps, pinned here: the
    # detour up is as close as left or right, so the agent never gets around.
    world = from_ascii("oreschu", STRAIGHT_BELOW, energy=6)
    path = []
    result = play(world, Adaptive(), on_tick=lambda w: path.append(w.state.cells[0]))
    assert path == [(1, 1), (1, 0), (1, 1), (1, 0), (1, 1), (1, 0), (1, 1)]
    assert world.status[0] == "stopped" and result["goals"] == 0
    assert result["discrepancies"] == 0 and result["penalty"] == 6


# Compliant walked into the zone: standing inside it is an immediate D-discrepancy.
INSIDE = """
S  .  .  .
.  0# #  .
.  #  #  .
.  .  .  a
"""


def test_adaptive_inside_a_zone_steps_out_towards_its_goal():
    world = from_ascii("oreschu", INSIDE)
    agent = Agent(world.domain, Adaptive(), name=0, tasks=[("reach", 0, 0)])
    decision = agent.decide(world.state, tick=1)
    first = decision.events[0]
    assert first.kind == "immediate" and first.violation == "it is inside red zone 0"
    # Down and right stay in the zone; up and left both end 5 steps from a: up.
    assert first.replacement == ("up", 0)
    assert [task for task, _ in first.alternatives] == [("up", 0), ("left", 0)]
    assert decision.action == ("up", 0)
    assert decision.sentence().startswith(
        "agent 0 stopped before down(0): it is inside red zone 0 (immediate D-discrepancy); "
        "took up(0) instead"
    )


# Four zones touching a pinwheel around agent 0 (no gap rule): every move enters one.
BOXED_IN = """
.  #  #  .  .  .
.  #  #  #  #  .
#  #  S0 #  #  .
#  #  #  #  .  .
.  .  #  #  .  a
"""


def test_adaptive_with_no_safe_move_stops():
    world = from_ascii("oreschu", BOXED_IN, zone_gap=0)
    result = play(world, Adaptive(), decisions=True)
    assert world.status[0] == "stopped"
    assert result["decisions"][0].events[0].note == "no safe move: boxed in"
    assert result["ticks"] == 1 and result["discrepancies"] == 0


def test_zone_zero_is_a_violation_too():
    world = from_ascii("oreschu", INSIDE)
    witness = in_red_zone(world.state, 0)
    assert witness == 0 and witness


def test_a_respawning_zone_never_lands_on_an_agent():
    # Agents on three corners of a 4 x 4 grid: five of the eight new places avoid them.
    picture = """
    S0 b  .  1
    .  #  #  .
    .  #  #  .
    2  .  c  a
    """
    landed = set()
    for seed in range(40):
        world = from_ascii("oreschu", picture, seed=seed, p=1.0)
        world.end_tick()
        assert world.board.hazards[0] != (1, 1)
        assert not set(world.board.cells_of(0)) & set(world.state.cells)
        landed.add(world.board.hazards[0])
    assert landed == {(1, 0), (0, 1), (2, 1), (1, 2), (2, 2)}


def test_respawns_keep_the_gap_rule_and_avoid_every_agent():
    world = Oreschu(p=0.5, energy=1000)
    world.reset(seed=3)
    moved = 0
    for _ in range(60):
        before = list(world.board.hazards)
        world.step(["down", "right", "up", "left", "stay"])
        board = world.board
        for k, corner in enumerate(board.hazards):
            assert corner is not None
            board.lift(k)
            assert board.fits(*corner), f"zone {k} at {corner} breaks the gap rule"
            if corner != before[k]:
                moved += 1
                assert board.fits(*corner, protected=world.state.cells), (k, corner)
            board.put(k, *corner)
    assert moved > 100


def test_same_seed_same_map_for_every_agent_variant():
    maps = []
    for agent in ("compliant", "nonadaptive", "adaptive"):
        world = Oreschu()
        world.reset(seed=11)
        maps.append((world.board.start, world.board.goal_cells, tuple(world.board.hazards),
                     world.state.goals, agent))
    assert maps[0][:4] == maps[1][:4] == maps[2][:4]


def test_the_episode_ends_at_the_tick_cap():
    world = Oreschu(max_ticks=3, energy=1000)
    world.reset(seed=0)
    while not world.done:
        world.step(["stay"] * 5)
    assert world.tick == 3


def test_each_agent_gets_a_different_destination_and_starts_on_the_start_cell():
    world = Oreschu()
    state = world.reset(seed=5)
    assert len(set(state.goals)) == 5
    assert set(state.cells) == {world.board.start}
    assert world.board.start not in world.board.goal_cells
    assert world.board.hazard_of(world.board.start) is None
