"""The shared HTN domain: reach with navigate_distant and navigate_close, and the repair."""

from __future__ import annotations

from rhtn import find_plan
from rhtn.worlds import from_ascii
from rhtn.worlds.navigation import (
    format_navigation_task,
    navigate_close,
    navigate_distant,
    safe_steps,
)

OPEN = """
.  .  .  .
.  S0 .  .
.  .  .  .
a  .  .  b
"""


def test_navigate_distant_steps_vertically_first_then_reaches_again():
    world = from_ascii("oreschu", OPEN, goals={0: "b"})
    assert navigate_distant(world.state, 0, 1) == [("down", 0), ("reach", 0, 1)]
    assert navigate_close(world.state, 0, 1) is None


def test_navigate_close_is_the_one_step_onto_an_adjacent_goal():
    world = from_ascii("oreschu", OPEN)
    near = world.state.moved(0, (0, 2))
    assert navigate_close(near, 0, 0) == [("down", 0)]
    assert navigate_distant(near, 0, 0) is None


def test_the_offline_plan_is_a_shortest_path_reducing_the_larger_distance_first():
    world = from_ascii("oreschu", OPEN, goals={0: "b"})
    plan = find_plan(world.domain, world.state, [("reach", 0, 1)])
    # From (1, 1) to (3, 3): a tie goes vertical, then the larger distance each time.
    assert plan == [("down", 0), ("right", 0), ("down", 0), ("right", 0)]


def test_the_offline_plan_under_step_order_vertical_is_vertical_first():
    world = from_ascii("oreschu", OPEN, goals={0: "b"}, step_order="vertical")
    plan = find_plan(world.domain, world.state, [("reach", 0, 1)])
    assert plan == [("down", 0), ("down", 0), ("right", 0), ("right", 0)]


def test_moves_off_the_grid_are_not_applicable():
    world = from_ascii("oreschu", OPEN)
    corner = world.state.moved(0, (0, 0))
    assert world.domain.apply(corner, ("up", 0)) is None
    assert world.domain.apply(corner, ("left", 0)) is None
    assert world.domain.apply(corner, ("right", 0)).cells == ((1, 0),)


def test_goals_are_shown_by_colour_name():
    assert format_navigation_task(("reach", 3, 0)) == "reach(3, pink)"
    assert format_navigation_task(("reach", 3, 5)) == "reach(3, yellow)"
    assert format_navigation_task(("down", 3)) == "down(3)"


def test_safe_steps_are_the_on_grid_moves_that_violate_no_directive():
    picture = """
    S0 #  #
    .  #  #
    a  .  .
    """
    world = from_ascii("oreschu", picture)
    assert [task for task, _ in safe_steps(world.domain, world.state, 0)] == [("down", 0)]


def test_a_repair_after_navigate_close_keeps_heading_for_the_goal():
    # a is adjacent but under the zone: the detour is followed by reach again.
    picture = """
    S0 #a #
    .  #  #
    b  .  .
    """
    # Under SPEC v2's default the agent would abandon a covered destination instead.
    world = from_ascii("oreschu", picture, abandon_covered_goal=False)
    from rhtn import Adaptive, Agent

    agent = Agent(world.domain, Adaptive(), name=0, tasks=[("reach", 0, 0)])
    decision = agent.decide(world.state, tick=1)
    assert decision.action == ("down", 0)
    assert decision.events[0].note == "2 steps from pink, the only safe move"
    assert agent.tasks == [("reach", 0, 0)]


def test_a_move_is_clear_as_many_actions_ahead_as_reachs_route_from_it_stays_clear():
    from rhtn.worlds.navigation import clear_depth

    picture = """
    S0 .  .
    .  .  .
    .  .  .
    #  #  .
    #  #  .
    a  .  .
    """
    world = from_ascii("oreschu", picture)
    down = world.domain.apply(world.state, ("down", 0))
    right = world.domain.apply(world.state, ("right", 0))
    assert clear_depth(world.domain, down, 0, (0, 5), 3) == 2
    assert clear_depth(world.domain, right, 0, (0, 5), 3) == 3
    assert clear_depth(world.domain, right, 0, (0, 5), 9) == 3


def test_a_stop_is_flagged_on_its_abandonment_and_a_goal_given_up_is_not():
    from rhtn import Nonadaptive
    from rhtn.worlds.navigation import BOXED_IN, stop_for_conflict
    from rhtn.worlds.oreschu import Oreschu

    domain = Oreschu().domain
    stop = stop_for_conflict(domain, [])
    assert (stop.note, stop.stop) == (BOXED_IN, True)
    assert not Nonadaptive().respond(domain, None, None, []).stop
