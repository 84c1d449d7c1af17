"""The painter draws a tick as the paper's figures do; colours are checked cell by cell."""

from __future__ import annotations

import numpy as np
import pytest

from episode_traces import (
    GOALS,
    PATHS,
    ZONE_CELLS,
    disc_colours,
    dominant_colour,
    monster_records,
    oreschu_records,
)
from rhtn.viz.painter import paint
from rhtn.viz.palette import darker, hex_to_rgb, lighter, rgb
from rhtn.viz.records import check_records

PINK = hex_to_rgb(GOALS[0]["color"])
GREEN = hex_to_rgb(GOALS[1]["color"])
C = 24


@pytest.fixture(scope="module")
def trace():
    return check_records(oreschu_records())


def picture(trace, tick, *, paths=True, cell_px=C):
    return paint(
        trace.episode,
        trace.ticks[tick],
        paths=trace.paths(tick) if paths else None,
        cell_px=cell_px,
    )


def test_picture_is_an_rgb_array_of_the_grid_times_the_cell_size(trace):
    image = picture(trace, 0)
    assert image.shape == (6 * C, 6 * C, 3)
    assert image.dtype == np.uint8
    assert picture(trace, 0, cell_px=10).shape == (60, 60, 3)


def test_a_wide_map_is_wider_than_tall(trace):
    episode = dict(trace.episode, width=8, height=5)
    tick = dict(trace.ticks[0], hazards=[], agents=[])
    episode["start"] = [0, 0]
    assert paint(episode, tick, cell_px=C).shape == (5 * C, 8 * C, 3)


def test_every_cell_of_the_red_zone_is_red(trace):
    image = picture(trace, 0)
    for cell in ZONE_CELLS:
        assert dominant_colour(image, cell, C) == rgb("zone")
    assert dominant_colour(image, (4, 2), C) == rgb("background")


def test_each_destination_has_its_own_colour(trace):
    image = picture(trace, 0)
    assert dominant_colour(image, (1, 0), C) == PINK
    assert dominant_colour(image, (4, 1), C) == GREEN


def test_start_cell_is_labelled_with_the_agents_on_it(trace):
    at_start = picture(trace, 0)
    later = picture(trace, 3)
    assert dominant_colour(at_start, (2, 5), C) == rgb("start")
    # "2s" and "s" are different labels: the cell's pixels differ, its colour does not.
    assert dominant_colour(later, (2, 5), C) == rgb("start")
    box = (slice(5 * C, 6 * C), slice(2 * C, 3 * C))
    assert not np.array_equal(at_start[box], later[box])


def test_an_agent_is_a_disc_in_its_goals_colour(trace):
    image = picture(trace, 3)
    assert disc_colours(image, (1, 3), C) == {PINK}  # agent 0, bound for pink
    assert disc_colours(image, (4, 4), C) == {GREEN}  # agent 1, bound for green


def test_agents_move_between_ticks(trace):
    before, after = picture(trace, 1), picture(trace, 2)
    assert disc_colours(after, (1, 4), C) == {PINK}
    assert PINK not in disc_colours(before, (1, 4), C)


def test_the_path_taken_so_far_is_drawn_in_a_darker_goal_colour(trace):
    image = picture(trace, 3)
    colours = {tuple(int(v) for v in p) for p in image[4 * C : 5 * C, 1 * C : 3 * C].reshape(-1, 3)}
    assert darker(PINK) in colours  # agent 0 went (2,4) -> (1,4)
    assert darker(GREEN) in colours
    untouched = picture(trace, 3, paths=False)
    assert darker(PINK) not in {tuple(int(v) for v in p) for p in untouched.reshape(-1, 3)}


def test_an_agent_on_its_destination_shows_on_top_of_it(trace):
    image = picture(trace, 6)
    assert disc_colours(image, (1, 0), C) == {PINK}
    assert (image[0 * C : 1 * C, 1 * C : 2 * C] == rgb("agent_edge")).all(axis=2).any()


def test_destination_under_a_zone_stays_visible_inset():
    trace = check_records(oreschu_records())
    episode = dict(trace.episode)
    episode["goals"] = [dict(GOALS[0], cell=[2, 2]), GOALS[1]]
    image = paint(episode, trace.ticks[0], cell_px=C)
    assert image[2 * C + 2, 2 * C + 2].tolist() == list(rgb("zone"))
    assert image[2 * C + C // 2, 2 * C + C // 2].tolist() == list(PINK)


def test_monsters_and_gold_cells_have_their_colours():
    trace = check_records(monster_records())
    first = paint(trace.episode, trace.ticks[0], cell_px=C)
    last = paint(trace.episode, trace.ticks[-1], cell_px=C)
    for cell in ((3, 1), (4, 1), (3, 2), (4, 2)):
        assert dominant_colour(first, cell, C) == rgb("monster")
    gold = hex_to_rgb("#ffd700")
    assert dominant_colour(first, (0, 0), C) == gold
    # Collected: the cell pales; the NPC (now bound for gold cell 1, grey) stands on it.
    assert lighter(gold) in {tuple(int(v) for v in p) for p in last[0:C, 0:C].reshape(-1, 3)}
    assert disc_colours(last, (0, 0), C) == {hex_to_rgb("#9e9e9e")}


def test_a_colour_that_is_not_one_falls_back_instead_of_failing(trace):
    episode = dict(trace.episode)
    episode["goals"] = [dict(GOALS[0], color="url(javascript:alert(1))"), GOALS[1]]
    image = paint(episode, trace.ticks[0], cell_px=C)
    assert dominant_colour(image, (1, 0), C) == hex_to_rgb("#ff69b4")  # fallback 0: pink


def test_cells_too_small_for_a_label_are_refused(trace):
    with pytest.raises(ValueError, match="cell_px"):
        picture(trace, 0, cell_px=4)


def test_paths_follow_the_hand_checked_route(trace):
    assert trace.paths(6) == {a: [list(c) for c in cells] for a, cells in PATHS.items()}
    assert trace.paths(0) == {0: [[2, 5]], 1: [[2, 5]]}


def test_a_zone_over_the_start_shows_around_it(trace):
    tick = dict(trace.ticks[0], hazards=[{"id": 1, "cell": [2, 4], "size": 2}])
    image = paint(trace.episode, tick, cell_px=C)
    assert dominant_colour(image, (2, 5), C) == rgb("zone")
    assert image[5 * C + C // 2, 2 * C + C // 6 + 2].tolist() == list(rgb("start"))
    assert image[5 * C + 2, 2 * C + 2].tolist() == list(rgb("zone"))


def test_five_agents_sharing_a_cell_still_paint_at_the_smallest_cell_size():
    import rhtn

    records = rhtn.run_episode("oreschu", "adaptive", 0.0, 1, record=True)["records"]
    episode, tick = records[0], dict(records[1])
    corner = [0, 0] if episode["start"] != [0, 0] else [19, 19]
    tick["agents"] = [dict(a, cell=corner) for a in tick["agents"]]
    image = paint(episode, tick, cell_px=8)
    assert image.shape == (episode["height"] * 8, episode["width"] * 8, 3)


def test_agents_sharing_a_cell_show_as_one_full_disc_with_a_count_badge(trace):
    tick = dict(trace.ticks[0])
    tick["agents"] = [dict(a, cell=[5, 3]) for a in tick["agents"]]  # both on a free cell
    image = paint(trace.episode, tick, cell_px=C)
    assert disc_colours(image, (5, 3), C) == {PINK}  # agent 0's disc, full size
    r = max(4.0, C * 0.22)
    badge = (round(3 * C + r * 0.3), round(6 * C - r))  # inside the badge, beside its "2"
    assert tuple(image[badge[0], badge[1]]) == rgb("badge")
    alone = dict(tick, agents=tick["agents"][:1])
    assert tuple(paint(trace.episode, alone, cell_px=C)[badge[0], badge[1]]) != rgb("badge")
