"""``rhtn explain``: refusals and repairs tick by tick; malformed traces are refused."""

from __future__ import annotations

import json
import re
import subprocess
import sys

import pytest

from episode_traces import oreschu_records
from rhtn.cli import main
from rhtn.cli.explain import explain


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
    covered = []
    for line in out[1:-1]:
        run = re.match(r"ticks (\d+)-(\d+), (\d+) times: ", line)
        first, last = (int(run[1]), int(run[2])) if run else (int(line.split(":")[0][5:]),) * 2
        assert not run or int(run[3]) == last - first + 1
        covered.append((first, last))
    assert sum(last - first + 1 for first, last in covered) == len(explained)
    assert out[1].startswith("ticks 3-4, 2 times: agent 2 refused down(2): it would enter red zone")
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


def _decision(tick, agent, sentence, *events):
    return {"type": "decision", "tick": tick, "agent": agent, "status": "acted",
            "action": ["left", agent], "sentence": sentence, "events": list(events)}


def _event(directive="avoid", response="repaired", action=("down", 4), kind="projected",
           **more):
    return {"kind": kind, "directive": directive, "witness": True, "violation": "it would",
            "action": list(action), "response": response, "replacement": None,
            "alternatives": [], "note": "", "overridden_by": None, **more}


def _write(tmp_path, *records):
    path = tmp_path / "t.jsonl"
    lines = [{"type": "episode", "version": 1, "domain": "d", "agent": "adaptive"}, *records]
    path.write_text("".join(json.dumps(r) + "\n" for r in lines))
    return path


def test_a_run_of_like_refusals_over_consecutive_ticks_is_one_line(tmp_path):
    path = _write(
        tmp_path,
        *[_decision(t, 4, f"agent 4 refused down(4) at {t}", _event()) for t in range(12, 32)],
        _decision(20, 1, "agent 1 refused up(1)", _event(action=("up", 1))),
        _decision(33, 4, "agent 4 refused down(4) again", _event()),  # tick 32 broke the run
        _decision(34, 4, "agent 4 abandoned", _event(response="abandoned")),
    )
    assert list(explain(path)) == [
        "episode: d, adaptive agent",
        "ticks 12-31, 20 times: agent 4 refused down(4) at 12 (the first; --all shows each)",
        "tick 20: agent 1 refused up(1)",
        "tick 33: agent 4 refused down(4) again",
        "tick 34: agent 4 abandoned",
        "23 refusals and repairs in 0 ticks",
    ]
    every = list(explain(path, every_decision=True))
    assert len(every) == 1 + 23 + 1 and every[1] == "tick 12: agent 4 refused down(4) at 12"


def test_a_repair_that_kept_the_violating_step_is_printed_first(tmp_path):
    path = _write(
        tmp_path,
        _decision(3, 0, "agent 0 refused down(0)", _event()),
        _decision(5, 0, "agent 0 went ahead with down(0) ...: repair kept the violating step",
                  _event(response="unchanged", kept_violation=True)),
    )
    out = list(explain(path))
    assert out[1:3] == [
        "1 decision where the repair kept the violating step, breaking a directive:",
        "  tick 5: agent 0 went ahead with down(0) ...: repair kept the violating step",
    ]
    assert out[3] == "tick 3: agent 0 refused down(0)"


def test_a_compliant_agents_violations_are_explained_as_ignored(tmp_path, capsys):
    path = _trace(tmp_path, "monster", "--agent", "compliant", "--seed", "3", "--p", "0.2")
    capsys.readouterr()
    assert main(["explain", str(path)]) == 0
    out = capsys.readouterr().out.splitlines()
    assert any(line.endswith("ignored: Compliant") for line in out)
    assert re.match(r"0 refusals and repairs, \d+ decisions? that ignored a D-discrepancy",
                    out[-1])


def test_a_trace_of_ones_own_domain_written_by_trace_writer_is_explained(tmp_path):
    import rhtn

    d = rhtn.Domain("corridor")
    d.add_action(lambda s: s + 1, name="right")
    d.add_method("reach", lambda s, g: [("right",), ("reach", g)] if s < g else None)
    d.add_method("reach", lambda s, g: [] if s == g else None)
    d.add_directive(rhtn.Directive("lava", lambda s, agent: s == 2))
    agent = rhtn.Agent(d, "nonadaptive", name="robot", tasks=[("reach", 5)])
    path = tmp_path / "own.jsonl"
    with rhtn.TraceWriter(path, domain="corridor", agent="nonadaptive") as trace:
        for decision in rhtn.run_online(agent, rhtn.SimulatedEnvironment(d, 0)):
            trace.write(decision)
    assert list(explain(path)) == [
        "episode: corridor, nonadaptive agent",
        "tick 1: agent robot refused right(): it would violate lava (projected D-discrepancy); "
        "abandoned its task: it abandons its task and awaits a new one",
        "1 refusal or repair in 0 ticks",
    ]
