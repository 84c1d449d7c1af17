"""Worlds as text: building a world from a drawn map, and drawing one."""

from __future__ import annotations

import pytest

from rhtn.errors import ConfigError
from rhtn.worlds import Monster, Oreschu, from_ascii, render
from rhtn.worlds.ascii import legend


def test_a_drawn_map_sets_up_the_world_it_shows():
    world = from_ascii("oreschu", """
    S0 .  b
    .  #  #
    .  #a #
    """, energy=9)
    assert isinstance(world, Oreschu)
    board = world.board
    assert (board.width, board.height, board.start) == (3, 3, (0, 0))
    assert board.goal_cells == ((1, 2), (2, 0))
    assert board.hazards == [(1, 1)]
    assert world.state.cells == ((0, 0),) and world.state.goals == (0,)
    assert world.energy == [9] and world.config.zones == 1 and world.config.destinations == 2


def test_hazard_cells_are_cut_into_squares_numbered_in_reading_order():
    world = from_ascii("oreschu", """
    S0 .  .  .  #  #
    .  .  .  .  #  #
    #  #  .  .  .  .
    #  #  .  .  .  a
    """)
    assert world.board.hazards == [(4, 0), (0, 2)]
    assert world.board.hazard_of((1, 3)) == 1


@pytest.mark.parametrize(
    ("picture", "message"),
    [
        ("S0 # .\n.  . a", "do not make a 2 x 2 square"),
        ("S0 . a\n.  ?  .", r"unknown mark '\?'"),
        ("S0 . a\n. .", "map row 1 has 2 cells, row 0 has 3"),
        ("S0 . a\n.  0 .", "agent 0 is already drawn"),
        ("S1 . a\n.  . .", "agents must be numbered digits from 0"),
        ("S0 # # . . .\n.  # # . . .\n.  . . # # a\n. . . # # .", "closer than zone_gap=1"),
    ],
)
def test_a_bad_drawing_is_refused_saying_what_is_wrong(picture, message):
    with pytest.raises(ConfigError, match=message):
        from_ascii("oreschu", picture)


def test_settings_drawn_by_the_map_cannot_also_be_passed():
    with pytest.raises(ConfigError, match="zones comes from the map"):
        from_ascii("oreschu", "S0 a", zones=3)


def test_a_monster_map_has_one_npc_and_gold_by_letter():
    world = from_ascii("monster", """
    S0 .  a
    .  #  #
    b  #  #
    """, goals={0: "b"})
    assert isinstance(world, Monster)
    assert world.state.goals == (1,) and world.coins == [5, 5]
    with pytest.raises(ConfigError, match="one NPC"):
        from_ascii("monster", "S0 1 a")


def test_render_draws_agents_hazards_goals_and_the_start():
    world = from_ascii("oreschu", """
    S01 .  b
    .   #  #
    .   #a #
    """, goals={0: "a", 1: "b"})
    world.act(1, "down")
    lines = render(world).splitlines()
    assert lines[:3] == ["0 . b", "1 # #", ". A #"]
    assert lines[3] == "tick 0  goals 0  discrepancies 0  penalty 1"
    assert lines[4] == "agent 0: active at (0, 0) -> pink, 38 points"
    assert "a pink  b brown" in legend(world)


def test_render_shows_monsters_and_empties_collected_gold():
    world = from_ascii("monster", """
    S0 a  b
    .  #  #
    .  #  #
    """, goals={0: "b"})
    world.act(0, "right")
    grid = render(world).splitlines()[:3]
    assert grid == ["S 0 b", ". M M", ". M M"]
