"""Patience (adaptive-wait): wait beside a covered goal, within a bound of ticks."""

from __future__ import annotations

from rhtn.worlds import from_ascii, play
from rhtn.worlds.patience import DEFAULT_PATIENCE, ticks_left, waiting_cells, with_patience

# Pink is the top-left cell of zone 0. Reach brings agent 0 to (2, 3), beside pink, where
# its step right would enter the zone.
# These maps were drawn for SPEC v1's readings (vertical step first; an Adaptive
# agent does not abandon a covered destination), which their decisions pin.
V1 = {"step_order": "vertical", "abandon_covered_goal": False}

COVERED = """
S0 .  .  .  .  .
.  .  .  .  .  .
.  .  .  .  .  .
.  .  .  #a #  .
.  .  .  #  #  .
.  .  .  .  .  .
"""


def walk(agent, patience=None, **settings):
    """Play COVERED with ``agent``; the world, agent 0's cells tick by tick, the result."""
    world = from_ascii("oreschu", COVERED, **V1, **settings)
    path = []
    result = play(world, agent, patience=patience, decisions=True,
                  on_tick=lambda w: path.append(w.state.cells[0]))
    return world, path, result


def test_the_patient_agent_waits_beside_its_covered_goal_and_steps_in_once_the_zone_moves():
    world, path, result = walk("adaptive-wait", p=0.3, seed=1)
    # Seed 1: zone 0 respawns onto (3, 2), still covering pink, then onto (4, 2).
    assert path == [(0, 0), (0, 1), (0, 2), (0, 3), (1, 3), (2, 3), (2, 3), (3, 3)]
    assert world.status[0] == "reached"
    assert result["goals"] == 1 and result["penalty"] == 6 and result["discrepancies"] == 0
    wait = result["decisions"][5]
    assert wait.action == ("stay", 0)
    assert wait.sentence(world.domain.format_task) == (
        "agent 0 refused right(0): it would enter red zone 0 (projected D-discrepancy); took "
        "stay(0) instead, pink is inside red zone 0: it waits beside it for the red zone to "
        f"move ({DEFAULT_PATIENCE - 1} of {DEFAULT_PATIENCE} ticks of patience left)"
    )


def test_when_its_patience_runs_out_it_abandons_the_goal_and_keeps_its_points():
    # p > 0 but tiny: the zone stays where it is while the agent waits.
    world, path, result = walk("adaptive-wait", p=1e-9, patience=3)
    assert path[-5:] == [(2, 3)] * 5  # arrived, then three waits and the abandonment
    stays = [d for d in result["decisions"] if d.action == ("stay", 0)]
    assert len(stays) == 3
    last = result["decisions"][-1]
    assert last.status == "abandoned"
    assert last.events[0].note == "waited 3 ticks beside pink; red zone 0 still covers it"
    assert world.status[0] == "abandoned" and world.energy[0] == 38 - 5


def test_without_respawns_there_is_nothing_to_wait_for_it_stops_as_adaptive_plan():
    world, _, result = walk("adaptive-wait", p=0.0)
    assert world.status[0] == "stopped"
    assert result["decisions"][-1].events[0].note == (
        "pink is inside red zone 0, so no safe path reaches it; it stops"
    )


def test_on_the_same_episode_adaptive_plan_stops_and_adaptive_circles():
    world, _, _ = walk("adaptive-plan", p=0.3, seed=1)
    assert world.status[0] == "stopped"
    _, path, result = walk("adaptive", p=0.3, seed=1)
    assert (2, 2) in path and result["goals"] == 1 and result["penalty"] == 8


# Pink is in the grid's corner under zone 0, which zone 1 touches (gap 0): no free cell
# is beside pink, so the nearest free cells, two steps away, are where to wait.
CORNER = """
S0 .  .  .  .
.  .  .  .  .
.  .  .  .  .
.  #  #  #  #
.  #  #  #a #
"""


def test_with_no_free_cell_beside_the_goal_it_waits_on_the_nearest_one():
    world = from_ascii("oreschu", CORNER, **V1, zone_gap=0, p=1e-9)
    assert waiting_cells(world.board, (0, 0), (3, 4)) == [(3, 2)]
    result = play(world, "adaptive-wait", patience=1, decisions=True)
    assert world.state.cells[0] == (3, 2) and world.status[0] == "abandoned"
    assert [d.action for d in result["decisions"]].count(("stay", 0)) == 1


def test_the_ticks_left_ride_at_the_end_of_the_task_list():
    tasks = [("right", 0), ("reach", 0, 0), ("patience", 0, 4)]
    assert ticks_left(tasks, 0, 20) == 4 and ticks_left(tasks[:2], 0, 20) == 20
    assert with_patience(tasks[1:], 0, 3) == [("reach", 0, 0), ("patience", 0, 3)]
