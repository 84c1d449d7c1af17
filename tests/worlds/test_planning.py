"""The plan-based repair (adaptive-plan): shortest safe paths, no oscillation, boxed-in stops."""

from __future__ import annotations

from rhtn import Agent
from rhtn.worlds import from_ascii, play
from rhtn.worlds.planning import (
    UNREACHABLE,
    compound_rest,
    descend,
    route_is_clear,
    safe_distances,
)
from rhtn.worlds.variants import choose

# Agent 0 stands in a pocket of 1 x 1 zones touching each other (gap 0); pink is below
# the pocket's floor. Down is blocked; up is the only safe move, and from there reach
# steps straight back down into the pocket.
# These maps were drawn for SPEC v1's readings (vertical step first; an Adaptive
# agent does not abandon a covered destination), which their decisions pin.
V1 = {"step_order": "vertical", "abandon_covered_goal": False}

POCKET = """
.  .  .  .  .
.  #  .  #  .
.  #  S0 #  .
.  #  #  #  .
.  .  a  .  .
"""


def pocket(**settings):
    return from_ascii("oreschu", POCKET, **V1, zone_size=1, zone_gap=0, **settings)


def test_the_greedy_repair_oscillates_between_two_cells_until_its_points_run_out():
    world = pocket(energy=12)
    path = []
    result = play(world, "adaptive", on_tick=lambda w: path.append(w.state.cells[0]))
    assert path == [(2, 2), (2, 1)] * 6 + [(2, 2)]
    assert world.status[0] == "stopped" and world.energy[0] == 0
    assert result["goals"] == 0 and result["penalty"] == 12 and result["discrepancies"] == 0


def test_the_plan_based_repair_reaches_the_goal_on_the_same_map():
    world = pocket(energy=12)
    path = []
    result = play(world, "adaptive-plan", decisions=True,
                  on_tick=lambda w: path.append(w.state.cells[0]))
    assert path == [(2, 2), (2, 1), (2, 0), (1, 0), (0, 0), (0, 1), (0, 2), (0, 3), (0, 4),
                    (1, 4), (2, 4)]
    assert world.status[0] == "reached"
    assert result["goals"] == 1 and result["penalty"] == 10 and result["discrepancies"] == 0
    # One repair: the path is spelled out until reach's own route (down column 0) is clear.
    (repaired,) = [d for d in result["decisions"] if d.events]
    event = repaired.events[0]
    assert event.replacement == ("up", 0)
    assert event.tasks == (("up", 0), ("up", 0), ("left", 0), ("left", 0), ("reach", 0, 0))
    assert repaired.sentence(world.domain.format_task) == (
        "agent 0 refused down(0): it would enter red zone 5 (projected D-discrepancy); took "
        "up(0) instead, on a shortest safe path to pink (10 steps); then up(0), left(0), "
        "left(0), from where reach's own route is clear"
    )


# The paper's straight-behind-a-zone map: greedy's up ties left and right and wins.
STRAIGHT_BELOW = """
.  .  .  .
.  S0 .  .
.  #  #  .
.  #  #  .
.  .  .  .
.  a  .  .
"""


def test_behind_a_zone_the_plan_takes_the_first_move_of_a_shortest_path_and_hands_back():
    world = from_ascii("oreschu", STRAIGHT_BELOW, **V1, energy=6)
    plan = choose("adaptive-plan")
    agent = Agent(world.domain_for(plan.strategy), plan.policy, name=0,
                  tasks=[("reach", 0, 0)])
    decision = agent.decide(world.state, tick=1)
    assert decision.action == ("left", 0)
    # From (0, 1) reach goes straight down column 0: nothing more to spell out.
    assert agent.tasks == [("reach", 0, 0)]
    assert decision.events[0].alternatives == ((("up", 0), 8), (("left", 0), 6),
                                               (("right", 0), 8))
    assert play(world, "adaptive-plan")["goals"] == 1


# A room of touching 1 x 1 zones (gap 0) holds agent 0; pink is outside. Reach's first
# step stays in the room, its second would enter a zone.
ROOM = """
.  .  .  .  .  .
.  #  #  #  .  .
.  #  S0 #  .  .
.  #  .  #  .  a
.  #  #  #  .  .
"""


def test_an_agent_boxed_in_stops_and_its_decision_says_so():
    world = from_ascii("oreschu", ROOM, **V1, zone_size=1, zone_gap=0)
    result = play(world, "adaptive-plan", decisions=True)
    assert world.status[0] == "stopped" and world.state.cells[0] == (2, 3)
    assert result["ticks"] == 2 and result["penalty"] == 1 and result["discrepancies"] == 0
    last = result["decisions"][-1]
    assert last.status == "abandoned"
    assert last.events[0].note == "boxed in: no safe path to pink; it stops"
    assert "boxed in" in last.sentence()


def test_the_greedy_repair_wanders_in_the_room_until_its_points_run_out():
    world = from_ascii("oreschu", ROOM, **V1, zone_size=1, zone_gap=0, energy=7)
    result = play(world, "adaptive")
    assert world.status[0] == "stopped" and world.energy[0] == 0
    assert result["goals"] == 0 and result["penalty"] == 7


# Four zones in a pinwheel around agent 0: every move enters one.
PINWHEEL = """
.  #  #  .  .  .
.  #  #  #  #  .
#  #  S0 #  #  .
#  #  #  #  .  .
.  .  #  #  .  a
"""


def test_with_no_clean_move_at_all_the_plan_stops_boxed_in_at_once():
    world = from_ascii("oreschu", PINWHEEL, **V1, zone_gap=0)
    result = play(world, "adaptive-plan", decisions=True)
    assert world.status[0] == "stopped" and result["ticks"] == 1
    assert result["decisions"][0].events[0].note == "boxed in: no safe path to pink; it stops"


# Pink lies under zone 0 and zones never move (p = 0): no safe path reaches it.
COVERED = """
S0 .  .  .  .
.  .  .  .  .
.  .  .  #a #
.  .  .  #  #
"""


def test_a_covered_goal_has_no_safe_path_and_the_decision_says_what_covers_it():
    world = from_ascii("oreschu", COVERED, **V1)
    result = play(world, "adaptive-plan", decisions=True)
    assert world.status[0] == "stopped"
    assert result["decisions"][-1].events[0].note == (
        "pink is inside red zone 0, so no safe path reaches it; it stops"
    )


def test_safe_distances_go_around_hazards_and_a_covered_target_is_no_target():
    world = pocket()
    dist = safe_distances(world.board, [(2, 4)])
    assert dist[2][2] == 10 and dist[0][2] == 8 and dist[1][1] == UNREACHABLE
    assert descend(dist, (2, 2)) == ["up", "up", "left", "left", "down", "down", "down",
                                     "down", "right", "right"]
    covered = from_ascii("oreschu", COVERED, **V1)
    assert all(d == UNREACHABLE for row in safe_distances(covered.board, [(3, 2)]) for d in row)


def test_reachs_own_route_is_clear_only_when_no_hazard_lies_on_it():
    board = pocket().board
    assert not route_is_clear(board, (2, 0), (2, 4), "vertical")
    assert route_is_clear(board, (0, 0), (2, 4), "vertical")


def test_an_earlier_plans_steps_are_dropped_and_reach_kept():
    tasks = [("up", 0), ("left", 0), ("left", 0), ("reach", 0, 3), ("patience", 0, 4)]
    assert compound_rest(tasks, 0, 3) == [("reach", 0, 3), ("patience", 0, 4)]
    assert compound_rest([("down", 0)], 0, 3) == [("reach", 0, 3)]
