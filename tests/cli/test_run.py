"""``rhtn run``: the measures as a table or JSON, the trace, the ASCII grid, bad arguments."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from rhtn import run_episode
from rhtn.cli import main


def test_the_measures_print_as_a_small_table(capsys):
    assert main(["run", "oreschu", "--agent", "adaptive", "--p", "0.2", "--seed", "7"]) == 0
    out = capsys.readouterr().out.splitlines()
    expected = run_episode("oreschu", "adaptive", 0.2, 7)
    assert out[0] == "oreschu, adaptive agent, p 0.2, seed 7"
    assert [line.split()[0] for line in out[1:]] == ["ticks", "goals", "discrepancies",
                                                     "penalty"]
    assert out[2].split()[1:] == [str(expected["goals"]), "of", "5"]


def test_json_prints_the_run_episode_object(capsys):
    assert main(["run", "monster", "--agent", "compliant", "--seed", "3", "--json"]) == 0
    printed = json.loads(capsys.readouterr().out)
    assert printed == run_episode("monster", "compliant", 0.0, 3)


def test_trace_writes_the_jsonl_trace_ending_with_the_measures(tmp_path, capsys):
    path = tmp_path / "t.jsonl"
    assert main(["run", "oreschu", "--seed", "2", "--p", "0.1", "--json",
                 "--trace", str(path)]) == 0
    printed = json.loads(capsys.readouterr().out)
    lines = [json.loads(line) for line in path.read_text().splitlines()]
    assert lines[0]["type"] == "episode" and lines[-1] == {"type": "measures", **printed}


def test_set_changes_a_world_setting(capsys):
    assert main(["run", "oreschu", "--agent", "compliant", "--json", "--set", "energy=2",
                 "--set", "agents=1", "--set", "destinations=1"]) == 0
    printed = json.loads(capsys.readouterr().out)
    assert printed == run_episode("oreschu", "compliant", energy=2, agents=1, destinations=1)


def test_ascii_draws_the_grid_after_every_tick(capsys):
    assert main(["run", "monster", "--ascii", "--seed", "2", "--json"]) == 0
    out = capsys.readouterr().out
    blocks = out.strip().split("\n\n")
    result = json.loads(blocks[-1].splitlines()[-1])
    assert blocks[0].startswith("legend: ")
    frames = blocks[1:-1]
    assert len(frames) == result["ticks"] + 1
    for tick, frame in enumerate(frames):
        lines = frame.splitlines()
        assert all(len(row.split()) == 20 for row in lines[:20])
        assert lines[20].startswith(f"tick {tick}  goals ")
    first = "".join(frames[0].splitlines()[:20])
    assert "0" in first and "M" in first


def test_replay_writes_the_page(tmp_path, capsys):
    pytest.importorskip("rhtn.viz.replay")
    path = tmp_path / "episode.html"
    assert main(["run", "oreschu", "--seed", "1", "--replay", str(path)]) == 0
    assert path.read_text(encoding="utf-8").lstrip().lower().startswith("<!doctype html")


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["run", "mars"], "invalid choice: 'mars'"),
        (["run", "oreschu", "--agent", "brave"], "invalid choice: 'brave'"),
        (["run", "oreschu", "--p", "1.5"], "p must be a probability from 0 to 1, not 1.5"),
        (["run", "oreschu", "--p", "-0.1"], "p must be a probability from 0 to 1"),
        (["run", "oreschu", "--seed", "-1"], "the seed must be a non-negative integer, not -1"),
        (["run", "oreschu", "--set", "zone=3"], "unknown oreschu setting 'zone'"),
        (["run", "oreschu", "--set", "energy=lots"], "energy takes an integer, not 'lots'"),
        (["run", "oreschu", "--set", "p=0.3"], "give the respawn probability with --p"),
        (["run", "oreschu", "--set", "zones=60"], "cannot fit on a 20 x 20 grid (at most 49"),
        (["run", "oreschu", "--trace", "/no/such/dir/t.jsonl"], "cannot write the trace"),
    ],
)
def test_bad_arguments_exit_2_with_one_line(argv, message):
    proc = subprocess.run([sys.executable, "-m", "rhtn", *argv], capture_output=True, text=True)
    assert proc.returncode == 2
    assert proc.stdout == ""
    assert proc.stderr.count("\n") == 1 and message in proc.stderr
    assert "Traceback" not in proc.stderr


def test_the_variants_and_options_beyond_the_paper_reach_the_episode(capsys):
    argv = ["run", "oreschu", "--agent", "adaptive-wait", "--p", "0.2", "--seed", "1",
            "--lookahead", "2", "--patience", "5", "--wind", "0.1", "--gap", "0", "--json"]
    assert main(argv) == 0
    printed = json.loads(capsys.readouterr().out)
    assert printed == run_episode("oreschu", "adaptive-wait", 0.2, 1, lookahead=2,
                                  patience=5, wind=0.1, zone_gap=0)
    assert main(["run", "oreschu", "--energy-directive", "--seed", "1", "--json"]) == 0
    printed = json.loads(capsys.readouterr().out)
    assert printed == run_episode("oreschu", "adaptive", 0.0, 1, energy_directive=True)


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["run", "oreschu", "--lookahead", "0"], "lookahead must be a whole number >= 1, not 0"),
        (["run", "oreschu", "--wind", "1.5"], "wind must be a probability from 0 to 1"),
        (["run", "oreschu", "--gap", "-1"], "gap must be a whole number >= 0"),
        (["run", "oreschu", "--patience", "3"], "patience is an option of adaptive-wait"),
        (["run", "monster", "--energy-directive"], "--energy-directive is an O-RESCHU option"),
    ],
)
def test_bad_options_beyond_the_paper_exit_2_with_one_line(argv, message, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err


def test_the_trace_and_the_replay_page_in_one_file_are_refused(tmp_path, capsys):
    from rhtn.cli import main

    same = tmp_path / "same.out"
    assert main(["run", "oreschu", "--trace", str(same), "--replay", str(same)]) == 2
    assert "--trace and --replay name the same file" in capsys.readouterr().err
    assert not same.exists()


def test_the_summary_line_names_the_options_beyond_the_paper(capsys):
    assert main(["run", "oreschu", "--agent", "adaptive-plan", "--lookahead", "3",
                 "--wind", "0.1", "--gap", "0", "--seed", "1"]) == 0
    head = capsys.readouterr().out.splitlines()[0]
    assert head == "oreschu, adaptive-plan agent, p 0, seed 1, lookahead 3, wind 0.1, gap 0"


def test_replay_says_what_it_wrote(tmp_path, capsys):
    pytest.importorskip("rhtn.viz.replay")
    page = tmp_path / "ep.html"
    assert main(["run", "monster", "--seed", "1", "--replay", str(page)]) == 0
    out = capsys.readouterr().out.splitlines()
    assert f"wrote {page}" in out and page.exists()
    assert main(["run", "monster", "--seed", "1", "--replay", str(page), "--json"]) == 0
    printed = capsys.readouterr()
    json.loads(printed.out)  # stdout stays one JSON object
    assert printed.err.strip() == f"wrote {page}"


@pytest.mark.parametrize(
    ("command", "options"),
    [("run", ("--agent", "--p", "--seed")), ("sweep", ("--episodes", "--seed", "--p"))],
)
def test_help_shows_the_defaults(command, options, capsys):
    from rhtn.cli import build_parser

    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command").choices[command]
    for action in sub._actions:
        if set(action.option_strings) & set(options):
            assert "default" in (action.help or ""), action.option_strings
