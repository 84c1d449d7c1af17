"""Palette colours parse, and goal colours come from the trace when they are colours."""

from __future__ import annotations

import pytest

from rhtn.viz.palette import GOAL_FALLBACK, PALETTE, goal_rgb, hex_to_rgb, rgb, text_on


def test_hex_colours_parse_in_long_and_short_form():
    assert hex_to_rgb("#ff8000") == (255, 128, 0)
    assert hex_to_rgb("#f80") == (255, 136, 0)


@pytest.mark.parametrize("bad", ["ff8000", "#ff80", "#gg0000", "red", ""])
def test_anything_but_a_hex_colour_is_refused(bad):
    with pytest.raises(ValueError):
        hex_to_rgb(bad)


def test_every_palette_entry_is_a_colour():
    for name in PALETTE:
        assert len(rgb(name)) == 3


def test_goal_colour_is_the_traces_css_colour():
    assert goal_rgb("#2e7d32", 5) == (46, 125, 50)
    assert goal_rgb("orange", 0) == (255, 165, 0)


def test_goal_colour_falls_back_by_index_when_it_is_not_a_colour():
    assert goal_rgb("</script>", 1) == hex_to_rgb(GOAL_FALLBACK[1])
    assert goal_rgb(None, len(GOAL_FALLBACK)) == hex_to_rgb(GOAL_FALLBACK[0])


def test_labels_are_black_on_light_and_white_on_dark():
    assert text_on((255, 255, 0)) == (0, 0, 0)
    assert text_on((26, 35, 126)) == (255, 255, 255)
