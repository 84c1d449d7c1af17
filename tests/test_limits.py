"""The bounds of rhtn.limits: budgets checked by type and value, image sizes refused early."""

from __future__ import annotations

import pytest

from rhtn.errors import ConfigError
from rhtn.limits import (
    MAX_GIF_PIXELS,
    MAX_IMAGE_PIXELS,
    check_image_size,
    check_max_expansions,
    check_time_limit,
)


@pytest.mark.parametrize("bad", [-1, 0, 1.5, True, False, "10", float("nan"), [3]])
def test_an_expansion_budget_must_be_a_whole_number_of_at_least_one(bad):
    with pytest.raises(ConfigError, match="max_expansions must be a whole number >= 1"):
        check_max_expansions(bad)


def test_an_expansion_budget_of_none_means_no_bound_and_a_whole_number_passes():
    assert check_max_expansions(None) is None
    assert check_max_expansions(10) == 10


@pytest.mark.parametrize("bad", [0, -0.5, float("nan"), float("inf"), True, "1"])
def test_a_time_limit_must_be_a_finite_positive_number_of_seconds(bad):
    with pytest.raises(ConfigError, match="time_limit must be a"):
        check_time_limit(bad)


def test_a_time_limit_of_none_means_no_bound_and_an_int_becomes_a_float():
    assert check_time_limit(None) is None
    assert check_time_limit(2) == 2.0


def test_a_picture_beyond_the_pixel_bound_is_refused_naming_the_cell_size():
    with pytest.raises(ConfigError, match=r"2000000 x 2000000 pixels .*--cell-px 100000"):
        check_image_size(20, 20, 100_000)


def test_a_gif_beyond_the_bound_of_all_frames_is_refused():
    side = int((MAX_IMAGE_PIXELS // 4) ** 0.5)
    check_image_size(side, side, 2)  # one frame fits
    frames = MAX_GIF_PIXELS // (4 * side * side) + 1
    with pytest.raises(ConfigError, match=f"GIF would hold {frames} frames"):
        check_image_size(side, side, 2, frames=frames)
