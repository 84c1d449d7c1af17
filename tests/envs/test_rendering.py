"""The render modes: the shared painter's picture and rhtn run --ascii's text grid."""

from __future__ import annotations

import numpy as np
import pytest

from rhtn.envs.driver import WorldDriver
from rhtn.envs.rendering import RENDER_MODES, check_render_mode, render
from rhtn.viz.painter import paint
from rhtn.worlds.ascii import from_ascii
from rhtn.worlds.ascii import render as text_grid

ONE_UAV = """
S0 . .
.  # #
a  # #
"""


def test_the_two_render_modes_and_none_are_accepted_and_nothing_else():
    assert RENDER_MODES == ("rgb_array", "ansi")
    for mode in (*RENDER_MODES, None):
        assert check_render_mode(mode) == mode
    with pytest.raises(ValueError, match="choose one of rgb_array, ansi or None"):
        check_render_mode("human")


def test_rgb_array_paints_the_current_tick_and_the_path_taken():
    world = from_ascii("oreschu", ONE_UAV)
    driver = WorldDriver(world)
    driver.begin()
    driver.play_tick(["right"])
    picture = render(driver, "rgb_array", 16)
    expected = paint(world.episode_record("env"), world.tick_record(),
                     paths={0: [[0, 0], [1, 0]]}, cell_px=16)
    assert picture.shape == (48, 48, 3) and np.array_equal(picture, expected)


def test_ansi_is_the_text_grid_and_no_mode_is_nothing():
    world = from_ascii("oreschu", ONE_UAV)
    driver = WorldDriver(world)
    driver.begin()
    assert render(driver, "ansi", 16) == text_grid(world) + "\n"
    assert render(driver, None, 16) is None
