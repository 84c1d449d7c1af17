"""``rhtn explain``: refusals and repairs tick by tick; malformed traces are refused."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from episode_traces import oreschu_records
from rhtn.cli import main


def _trace(tmp_path, *argv):
    path = tmp_path / "t.jsonl"
    assert main(["run", *argv, "--trace", str(path), "--json"]) == 0
    return path


def test_every_refusal_and_repair_is_one_sentence_with_its_tick(tmp_path, capsys):
    path = _trace(tmp_path, "oreschu", "--p", "0.2", "--seed", "7")
    capsys.readouterr()
    assert main(["explain", str(path)]) == 0
    out = capsys.readouterr().out.splitlines()
    records = [json.loads(line) for line in path.read_text().splitlines()]
    explained = [r for r in records if r["type"] == "decision" and r["events"]]
    assert out[0] == "episode: oreschu, adaptive agent, p 0.2, seed 7"
    assert out[1:-1] == [f"tick {r['tick']}: {r['sentence']}" for r in explained]
    assert out[1].startswith("tick 3: agent 2 refused down(2): it would enter red zone")
    assert out[-1].startswith(f"{len(explained)} refusals and repairs in ")
    assert "measures: goals" in out[-1]


def test_all_prints_every_decision(tmp_path, capsys):
    path = _trace(tmp_path, "monster", "--seed", "1")
    capsys.readouterr()
    assert main(["explain", str(path), "--all"]) == 0
    out = capsys.readouterr().out.splitlines()
    decisions = [line for line in path.read_text().splitlines() if '"decision"' in line]
    assert len(out) == len(decisions) + 2
    assert out[1].startswith("tick 1: agent 0 ")


def test_a_nonadaptive_abandonment_is_explained(tmp_path, capsys):
    path = _trace(tmp_path, "oreschu", "--agent", "nonadaptive", "--seed", "7")
    capsys.readouterr()
    main(["explain", str(path)])
    out = capsys.readouterr().out
    assert "abandoned its task" in out


_EPISODE = json.dumps(oreschu_records()[0])
_TICK = json.dumps(oreschu_records()[1])


@pytest.mark.parametrize(
    ("lines", "message"),
    [
        (["{not json"], "line 1: not valid JSON"),
        (['{"type": "tick", "tick": 0}'], "line 1: the first record must be the episode"),
        ([_EPISODE, "[1, 2]"], "line 2: a trace record is a JSON object"),
        ([_EPISODE, _TICK, '{"type": "decision", "tick": "3"}'],
         "line 3: decision record: field 'tick' must be an integer >= 0 or null"),
        ([_EPISODE, "", _TICK, '{"type": "decision", "tick": 3, "agent": 0, "status": "acted",'
          ' "action": null, "sentence": "x"}'],
         "line 4: decision record: field 'events' is missing"),
        ([_EPISODE, '{"type": "tick", "tick": null}'],
         "line 2: tick record: field 'tick' must be an integer >= 0, got null"),
        ([_EPISODE], "no tick record"),
        ([], "empty trace"),
    ],
)
def test_a_malformed_trace_exits_2_naming_file_line_and_fault(tmp_path, lines, message):
    path = tmp_path / "bad.jsonl"
    path.write_text("".join(line + "\n" for line in lines))
    proc = subprocess.run([sys.executable, "-m", "rhtn", "explain", str(path)],
                          capture_output=True, text=True)
    assert proc.returncode == 2 and proc.stdout == ""
    assert proc.stderr.count("\n") == 1 and message in proc.stderr and str(path) in proc.stderr


def test_a_missing_trace_exits_2(tmp_path):
    proc = subprocess.run([sys.executable, "-m", "rhtn", "explain", str(tmp_path / "no.jsonl")],
                          capture_output=True, text=True)
    assert proc.returncode == 2 and "cannot read trace" in proc.stderr
