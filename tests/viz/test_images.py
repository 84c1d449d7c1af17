"""PNG and GIF files: their size, their frame count and the colours of known cells."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

from episode_traces import (
    GOALS,
    LAST_TICK,
    ZONE_CELLS,
    disc_colours,
    dominant_colour,
    oreschu_records,
)
from rhtn.errors import ConfigError
from rhtn.viz.images import caption_height, frame, resolve_tick, write_gif, write_png
from rhtn.viz.palette import hex_to_rgb, rgb
from rhtn.viz.records import check_records

PINK = hex_to_rgb(GOALS[0]["color"])


@pytest.fixture(scope="module")
def trace():
    return check_records(oreschu_records())


def test_caption_strip_height_follows_the_cell_size():
    assert caption_height(24) == 36
    assert caption_height(8) == 32  # the caption's font never goes below 10 px


def test_png_is_the_map_with_a_caption_strip_on_top(tmp_path, trace):
    path = write_png(trace, tmp_path / "map.png", tick=3)
    with Image.open(path) as image:
        assert image.format == "PNG"
        assert image.size == (6 * 24, 6 * 24 + 36)
        pixels = np.asarray(image.convert("RGB"))
    assert tuple(int(v) for v in pixels[5, 5]) == rgb("caption")
    for cell in ZONE_CELLS:
        assert dominant_colour(pixels, cell, 24, top=36) == rgb("zone")
    assert disc_colours(pixels, (1, 3), 24, top=36) == {PINK}  # agent 0 at tick 3
    assert dominant_colour(pixels, (4, 1), 24, top=36) == hex_to_rgb(GOALS[1]["color"])


def test_png_without_caption_is_exactly_the_painted_map(tmp_path, trace):
    path = write_png(trace, tmp_path / "map.png", tick=0, cell_px=30, caption=False)
    with Image.open(path) as image:
        assert image.size == (180, 180)
        pixels = np.asarray(image.convert("RGB"))
    assert np.array_equal(pixels, frame(trace, 0, cell_px=30, caption=False))


def test_png_defaults_to_the_last_tick(tmp_path, trace):
    write_png(trace, tmp_path / "last.png")
    write_png(trace, tmp_path / "six.png", tick=LAST_TICK)
    assert (tmp_path / "last.png").read_bytes() == (tmp_path / "six.png").read_bytes()


def test_gif_has_one_frame_per_tick_of_the_map_size(tmp_path, trace):
    path = write_gif(trace, tmp_path / "episode.gif", frame_ms=100, end_ms=900)
    with Image.open(path) as gif:
        assert gif.format == "GIF"
        assert gif.n_frames == LAST_TICK + 1
        assert gif.size == (144, 144 + 36)
        durations, frames = [], []
        for k in range(gif.n_frames):
            gif.seek(k)
            durations.append(gif.info["duration"])
            frames.append(np.asarray(gif.convert("RGB")))
    assert durations == [100] * LAST_TICK + [900]
    for cell in ZONE_CELLS:  # flat colours survive the GIF palette exactly
        assert dominant_colour(frames[3], cell, 24, top=36) == rgb("zone")
    assert disc_colours(frames[3], (1, 3), 24, top=36) == {PINK}
    assert disc_colours(frames[6], (1, 0), 24, top=36) == {PINK}  # agent 0 reached pink
    assert PINK not in disc_colours(frames[0], (1, 3), 24, top=36)


def test_a_tick_beyond_the_episodes_end_is_refused(trace):
    with pytest.raises(
        ConfigError, match=r"--tick 9 is beyond the episode's end: it ended at tick 6"
    ):
        resolve_tick(trace, 9)
    with pytest.raises(ConfigError, match="0 or more"):
        resolve_tick(trace, -1)
    assert resolve_tick(trace, None) == LAST_TICK


def test_an_unwritable_path_is_a_config_error(tmp_path, trace):
    with pytest.raises(ConfigError, match="cannot write"):
        write_png(trace, tmp_path / "no-such-dir" / "map.png")
