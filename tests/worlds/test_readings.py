"""SPEC section 5's readings: each parameter changes the behaviour it names, on small maps."""

from __future__ import annotations

import pytest

from rhtn import find_plan
from rhtn.errors import ConfigError
from rhtn.worlds import Monster, Oreschu, from_ascii, play
from rhtn.worlds.readings import READINGS, reading_named, v1_settings, world_readings
from rhtn.worlds.registry import make_config, settings_from_text

# The agent stands left of a zone, its destination straight beyond it on the same row.
BESIDE = """
.  .  .  .  .
S0 #  #  .  a
.  #  #  .  .
.  .  .  .  .
"""

OPEN = """
S0 .  .  .
.  .  .  .
.  .  .  a
"""


def actions(world, agent="adaptive", **options):
    """The actions (or None for an abandonment) of agent 0's decisions over the episode."""
    result = play(world, agent, decisions=True, **options)
    return [d.action and d.action[0] for d in result["decisions"] if d.agent == 0], result


def test_step_order_larger_walks_along_the_zones_edge_and_arrives():
    moves, result = actions(from_ascii("oreschu", BESIDE))
    # Blocked, it steps up, then keeps to the zone's top edge (the larger distance is
    # the horizontal one) and comes down past its corner.
    assert moves == ["up", "right", "right", "right", "down", "right"]
    assert result["goals"] == 1 and result["penalty"] == 6


def test_step_order_vertical_swings_back_and_forth_until_its_points_run_out():
    moves, result = actions(from_ascii("oreschu", BESIDE, step_order="vertical"))
    assert moves[:6] == ["up", "down", "up", "down", "up", "down"]
    assert set(moves) == {"up", "down"} and len(moves) == 38
    assert result["goals"] == 0 and result["penalty"] == 38


def test_step_order_horizontal_keeps_to_the_row_until_the_column_is_done():
    moves, result = actions(from_ascii("oreschu", BESIDE, step_order="horizontal"))
    assert moves == ["up", "right", "right", "right", "right", "down"]
    assert result["goals"] == 1


@pytest.mark.parametrize(
    ("order", "plan"),
    [
        ("larger", ["right", "down", "right", "down", "right"]),
        ("vertical", ["down", "down", "right", "right", "right"]),
        ("horizontal", ["right", "right", "right", "down", "down"]),
        ("alternate", ["down", "right", "down", "right", "right"]),
    ],
)
def test_each_step_order_is_a_different_shortest_path(order, plan):
    world = from_ascii("oreschu", OPEN, step_order=order)
    found = find_plan(world.domain, world.state, [("reach", 0, 0)])
    assert [step for step, _ in found] == plan


def test_step_order_random_is_a_shortest_path_drawn_per_seed_and_the_same_for_a_seed():
    paths = set()
    for seed in range(12):
        world = from_ascii("oreschu", OPEN, step_order="random", seed=seed)
        moves, result = actions(world, "compliant")
        assert result["goals"] == 1 and len(moves) == 5  # always a shortest path
        again, _ = actions(from_ascii("oreschu", OPEN, step_order="random", seed=seed),
                           "compliant")
        assert again == moves
        paths.add(tuple(moves))
    assert len(paths) > 2


# The destination a lies under the zone; the way there is clear until its last step.
COVERED = """
S0 .  .  .  .
.  .  .  .  .
.  .  .  #a #
.  .  .  #  #
"""


def test_abandon_covered_goal_waits_until_a_repair_is_needed_then_abandons():
    world = from_ascii("oreschu", COVERED)
    result = play(world, "adaptive", decisions=True)
    decisions = result["decisions"]
    # It walks while no repair is needed, although its destination is covered all along.
    assert [d.status for d in decisions[:-1]] == ["acted"] * (len(decisions) - 1)
    last = decisions[-1]
    assert last.status == "abandoned"
    assert last.events[-1].note == "its destination pink lies inside red zone 0"
    assert world.state.cells[0] in ((2, 2), (3, 1)) and world.status[0] == "abandoned"


def test_without_abandon_covered_goal_the_agent_repairs_and_stays_near_the_covered_goal():
    world = from_ascii("oreschu", COVERED, abandon_covered_goal=False, energy=12)
    result = play(world, "adaptive", decisions=True)
    assert "abandoned" not in [d.status for d in result["decisions"]]
    assert world.status[0] == "stopped" and result["goals"] == 0  # its points ran out


def test_abandon_covered_goal_does_not_abandon_a_goal_that_is_free():
    # A repair is needed at once (the zone blocks the row), but the destination is free.
    _, result = actions(from_ascii("oreschu", BESIDE))
    assert result["goals"] == 1


def test_in_monster_abandon_covered_goal_is_the_coward_and_off_it_fights_for_nothing():
    picture = """
    S0 .  .  b
    .  .  #a #
    .  .  #  #
    """
    coward = from_ascii("monster", picture, goals={0: "a"})
    result = play(coward, "adaptive", decisions=True)
    (gives_up,) = [d for d in result["decisions"] if d.status == "abandoned"]
    assert gives_up.events[-1].note == "its gold cell pink holds monster 0"
    brave = from_ascii("monster", picture, goals={0: "a"}, abandon_covered_goal=False,
                       max_ticks=10)
    result = play(brave, "adaptive", decisions=True)
    assert "abandoned" not in [d.status for d in result["decisions"]]


# Two 1 x 1 zones: the step down is blocked, and up and left are equally close.
TIE = """
.  S0 .  .
.  .  #  .
.  #  .  .
.  .  .  a
"""


def tie_world(**settings):
    return from_ascii("oreschu", TIE, zone_size=1, zone_gap=0, **settings)


def test_repair_ties_decide_between_equally_close_safe_moves():
    assert actions(tie_world())[0][:2] == ["down", "up"]
    assert actions(tie_world(repair_ties="left-right-up-down"))[0][:2] == ["down", "left"]
    seen = {actions(tie_world(repair_ties="random", seed=s))[0][1] for s in range(12)}
    assert seen == {"up", "left"}


def test_repair_no_reversal_never_steps_straight_back_where_it_came_from():
    # Down onto (1, 1), blocked below: by default it goes back up (and swings), forbidden
    # that it goes left.
    moves, _ = actions(tie_world())
    assert moves[:4] == ["down", "up", "down", "up"]
    moves, _ = actions(tie_world(repair_no_reversal=True))
    assert moves[:2] == ["down", "left"]


def test_repair_stay_waits_when_no_safe_move_gets_closer():
    moves, result = actions(from_ascii("oreschu", BESIDE, repair_stay=True, max_ticks=5))
    assert moves == ["stay"] * 5
    assert result["penalty"] == 0


def test_repair_stay_still_steps_when_a_safe_move_gets_closer():
    picture = """
    S0 .  .
    #  #  .
    #  #  .
    .  .  a
    """
    # Blocked below; right gets one step closer, which beats staying at the same distance.
    moves, result = actions(from_ascii("oreschu", picture, repair_stay=True))
    assert moves == ["right", "right", "down", "down", "down"] and result["goals"] == 1


# A wall of 1 x 1 zones open at the right: Manhattan ties left and right, the path does not.
WALL = """
.  .  S0 .  .
#  #  #  #  .
.  .  .  .  .
.  .  a  .  .
"""


def test_repair_distance_path_goes_round_the_open_end():
    def wall(**settings):
        return from_ascii("oreschu", WALL, zone_size=1, zone_gap=0, **settings)

    assert actions(wall())[0][0] == "left"
    moves, result = actions(wall(repair_distance="path"))
    assert moves[0] == "right" and result["goals"] == 1


def test_respawn_timing_before_moves_the_zones_before_the_first_move():
    after = from_ascii("oreschu", BESIDE, p=1.0)
    before = from_ascii("oreschu", BESIDE, p=1.0, respawn_timing="before")
    assert after.board.hazards == [(1, 1)]
    assert before.board.hazards != [(1, 1)]


def test_zones_avoid_destinations_keeps_every_zone_off_every_destination():
    def covered_ticks(**settings):
        world = Oreschu(width=8, height=8, zones=4, destinations=7, agents=1, p=1.0,
                        **settings)
        count = 0
        for seed in range(10):
            world.reset(seed)
            for _ in range(20):
                board = world.board
                count += sum(board.hazard_of(cell) is not None for cell in board.goal_cells)
                world.step(["stay"])
        return count

    assert covered_ticks() > 0
    assert covered_ticks(zones_avoid_destinations=True) == 0


def test_shared_destinations_lets_two_agents_share_a_destination():
    def shares(**settings):
        world = Oreschu(**settings)
        found = 0
        for seed in range(20):
            goals = world.reset(seed).goals
            found += len(set(goals)) < len(goals)
        return found

    assert shares() == 0
    assert shares(shared_destinations=True) > 0
    make_config("oreschu", destinations=2, shared_destinations=True)  # fewer than agents
    with pytest.raises(ConfigError, match="or set shared_destinations"):
        make_config("oreschu", destinations=2)


def test_separate_starts_gives_each_agent_its_own_start_cell():
    world = Oreschu(separate_starts=True)
    state = world.reset(3)
    assert len(set(state.cells)) == 5
    assert not set(state.cells) & set(world.board.goal_cells)
    assert all(world.board.hazard_of(cell) is None for cell in state.cells)
    assert len(set(Oreschu().reset(3).cells)) == 1


def test_fight_before_gold_decides_whether_a_dying_npc_still_takes_the_gold():
    picture = """
    S0 #a #  b
    .  #  #  .
    """

    def play_out(**settings):
        world = from_ascii("monster", picture, goals={0: "a"}, monster_hit_chance=0.0,
                           **settings)
        return play(world, "compliant")

    first = play_out()
    assert (first["deaths"], first["gold"], first["goals"]) == (1, 0, 0)
    gold_first = play_out(fight_before_gold=False)
    assert (gold_first["deaths"], gold_first["gold"], gold_first["goals"]) == (1, 5, 1)


def test_reassign_abandoned_gold_may_give_an_abandoned_gold_cell_again():
    picture = """
    S0 a  .  b
    .  .  .  .
    """

    def next_goals(**settings):
        seen = set()
        for seed in range(12):
            world = from_ascii("monster", picture, goals={0: "a"}, seed=seed, **settings)
            world.abandon(0)
            seen.add(world.state.goals[0])
        return seen

    assert next_goals() == {1}
    assert next_goals(reassign_abandoned_gold=True) == {0, 1}


def test_every_reading_is_a_validated_setting_with_spec_v2_as_default():
    for world, config_type in (("oreschu", Oreschu.config_type), ("monster", Monster.config_type)):
        defaults = make_config(world)
        for name, reading in world_readings(world).items():
            assert getattr(defaults, name) == reading.default, name
            assert config_type.field_type(name) is type(reading.default), name
            for value in reading.values:
                make_config(world, **{name: value})
    with pytest.raises(ConfigError, match="step_order must be one of larger, vertical"):
        make_config("oreschu", step_order="diagonal")
    with pytest.raises(ConfigError, match="repair_stay must be true or false"):
        make_config("monster", repair_stay="maybe")
    assert settings_from_text("oreschu", ["repair_ties=random", "repair_stay=yes"]) == {
        "repair_ties": "random", "repair_stay": True,
    }


def test_the_registry_names_every_reading_once_with_its_v1_value_and_its_help():
    assert len({r.name for r in READINGS}) == len(READINGS) == 13
    assert v1_settings("oreschu")["step_order"] == "vertical"
    assert v1_settings("oreschu")["abandon_covered_goal"] is False
    assert v1_settings("monster")["abandon_covered_goal"] is True  # the Coward was in v1
    assert reading_named("fight_before_gold").parameter("oreschu") is None
    for reading in READINGS:
        assert reading.help and reading.text
    with pytest.raises(ConfigError, match="unknown reading 'colour'"):
        reading_named("colour")


def test_the_semantics_version_is_in_the_configuration_hash(monkeypatch):
    import rhtn.worlds.config as config

    base = make_config("oreschu").config_hash()
    monkeypatch.setattr(config, "SEMANTICS_VERSION", 1)
    assert make_config("oreschu").config_hash() != base
