"""``rhtn render``: pictures of a played or a recorded episode, and one-line errors."""

from __future__ import annotations

import json

import numpy as np
import pytest
from PIL import Image

from episode_traces import LAST_TICK, ZONE_CELLS, dominant_colour, oreschu_records
from rhtn.cli import main
from rhtn.viz.palette import rgb
from rhtn.worlds import run_episode


@pytest.fixture
def trace_file(tmp_path):
    path = tmp_path / "episode.jsonl"
    path.write_text("".join(json.dumps(r) + "\n" for r in oreschu_records()), encoding="utf-8")
    return path


def one_error_line(capsys):
    err = capsys.readouterr().err
    assert err.count("\n") == 1, err
    return err


def test_render_draws_a_played_episode_at_the_asked_tick(tmp_path, capsys):
    out = tmp_path / "map.png"
    assert (
        main(
            [
                "render",
                "oreschu",
                "--agent",
                "adaptive",
                "--p",
                "0.2",
                "--seed",
                "7",
                "--tick",
                "4",
                "--out",
                str(out),
            ]
        )
        == 0
    )
    assert f"wrote {out} (tick 4 of" in capsys.readouterr().out
    with Image.open(out) as image:
        assert image.size == (20 * 24, 20 * 24 + 36)
        pixels = np.asarray(image.convert("RGB"))
    # The same episode, recorded: the cells of the red zones at tick 4 are red in the picture.
    records = run_episode("oreschu", "adaptive", 0.2, 7, record=True)["records"]
    tick = next(r for r in records if r["type"] == "tick" and r["tick"] == 4)
    agents = {tuple(a["cell"]) for a in tick["agents"]}
    goals = {tuple(g["cell"]) for g in records[0]["goals"]}
    goals.add(tuple(records[0]["start"]))  # drawn inset over a zone: tests/viz checks it
    for hazard in tick["hazards"]:
        x, y = hazard["cell"]
        for cell in ((x, y), (x + 1, y), (x, y + 1), (x + 1, y + 1)):
            if cell not in agents | goals:
                assert dominant_colour(pixels, cell, 24, top=36) == rgb("zone")


def test_render_writes_a_gif_with_a_frame_per_tick(tmp_path, capsys):
    gif = tmp_path / "episode.gif"
    assert main(["render", "monster", "--seed", "3", "--cell-px", "10", "--gif", str(gif)]) == 0
    ticks = run_episode("monster", "adaptive", 0.0, 3)["ticks"]
    with Image.open(gif) as image:
        assert image.n_frames == ticks + 1  # tick 0, before any move, and one after each tick
        assert image.size == (200, 200 + caption(10))
    assert f"({ticks + 1} frames)" in capsys.readouterr().out


def caption(cell_px):
    from rhtn.viz.images import caption_height

    return caption_height(cell_px)


def test_render_reads_a_recorded_trace(tmp_path, trace_file):
    png, gif = tmp_path / "start.png", tmp_path / "all.gif"
    assert (
        main(
            [
                "render",
                "--from-trace",
                str(trace_file),
                "--tick",
                "0",
                "--out",
                str(png),
                "--gif",
                str(gif),
            ]
        )
        == 0
    )
    pixels = np.asarray(Image.open(png).convert("RGB"))
    for cell in ZONE_CELLS:
        assert dominant_colour(pixels, cell, 24, top=36) == rgb("zone")
    assert dominant_colour(pixels, (2, 5), 24, top=36) == rgb("start")
    assert Image.open(gif).n_frames == LAST_TICK + 1


def test_world_settings_change_like_rhtn_run(tmp_path):
    out = tmp_path / "small.png"
    argv = ["render", "oreschu", "--set", "width=12", "--set", "height=9", "--set", "zones=3"]
    assert main([*argv, "--tick", "0", "--out", str(out)]) == 0
    with Image.open(out) as image:
        assert image.size == (12 * 24, 9 * 24 + 36)


def test_a_tick_beyond_the_end_is_one_clear_error(tmp_path, trace_file, capsys):
    out = tmp_path / "map.png"
    assert main(["render", "--from-trace", str(trace_file), "--tick", "50", "--out", str(out)]) == 2
    assert one_error_line(capsys) == (
        "rhtn render: error: --tick 50 is beyond the episode's end: it ended at tick 6 "
        "(choose 0 to 6)\n"
    )
    assert not out.exists()


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["render", "oreschu"], "nothing to write: give --out FILE.png, --gif FILE.gif or both"),
        (["render", "--out", "x.png"], "give a WORLD to play (oreschu or monster)"),
        (["render", "atlantis", "--out", "x.png"], "unknown world 'atlantis'"),
        (["render", "oreschu", "--agent", "brave", "--out", "x.png"], "unknown agent 'brave'"),
        (["render", "oreschu", "--cell-px", "3", "--out", "x.png"], "--cell-px must be at least 8"),
        (["render", "oreschu", "--tick", "2", "--gif", "x.gif"], "a GIF shows every tick"),
        (["render", "oreschu", "--set", "zonez=3", "--out", "x.png"], "zonez"),
        (["render", "oreschu", "--set", "p=0.3", "--out", "x.png"], "give the respawn probabil"),
        (
            ["render", "--from-trace", "t.jsonl", "--set", "zones=3", "--out", "x.png"],
            "a recorded trace is drawn as it is",
        ),
    ],
)
def test_bad_requests_are_one_line_errors(tmp_path, monkeypatch, capsys, argv, message):
    monkeypatch.chdir(tmp_path)
    assert main(argv) == 2
    assert message in one_error_line(capsys)
    assert list(tmp_path.iterdir()) == []


def test_a_malformed_trace_is_refused_with_its_line_and_field(tmp_path, trace_file, capsys):
    lines = trace_file.read_text().splitlines()
    tick = json.loads(lines[1])
    tick["agents"][0]["status"] = "flying"
    lines[1] = json.dumps(tick)
    trace_file.write_text("\n".join(lines) + "\n")
    assert main(["render", "--from-trace", str(trace_file), "--out", str(tmp_path / "m.png")]) == 2
    assert f"{trace_file}, line 2: tick record: field 'agents[0].status' must be one of" in (
        one_error_line(capsys)
    )
