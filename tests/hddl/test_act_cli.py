"""``rhtn act``: the sentences, the measures, the trace and the timeline page, and bad input."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from rhtn.cli import main
from rhtn.rebel.trace import read_trace
from rhtn.viz.timeline import timeline_html

EXAMPLES = Path(__file__).parents[2] / "examples" / "hddl"


def act(capsys: pytest.CaptureFixture[str], example: str, *options: str) -> tuple[int, str]:
    folder = EXAMPLES / example
    code = main(["act", str(folder / "domain.hddl"), str(folder / "problem.hddl"),
                 "--directives", str(folder / "directives.hddl"),
                 "--events", str(folder / "events.hddl"), *options])
    out, err = capsys.readouterr()
    return code, out + err


def test_adaptive_trucks_go_round_the_flooded_town(capsys):
    code, out = act(capsys, "trucks", "--seed", "1")
    assert code == 0
    lines = out.splitlines()
    assert lines[0] == (
        "tick 1: agent adaptive refused drive(truck-0, depot, north): it would violate "
        "avoid-flooded (never drive a truck into a flooded town): truck-0 at north, which is "
        "flooded (projected D-discrepancy); took drive(truck-0, depot, south) instead, the 2nd "
        "alternative tried, get-to(truck-0, harbour) by step-toward"
    )
    assert "two-parcels, adaptive agent, lookahead 1, seed 1" in lines
    assert any(line.split() == ["top-level", "tasks", "achieved", "2"] for line in lines)


def test_json_measures_of_the_three_agents(capsys):
    results = {}
    for agent in ("compliant", "nonadaptive", "adaptive"):
        code, out = act(capsys, "trucks", "--seed", "1", "--agent", agent, "--json")
        assert code == 0
        results[agent] = json.loads(out)
    assert results["compliant"] | {} == {
        "problem": "two-parcels", "agent": "compliant", "seed": 1, "lookahead": 1,
        "achieved": 2, "abandoned": 0, "failed": 0, "discrepancies": 2, "actions": 8,
        "ticks": 8,
    }
    assert (results["nonadaptive"]["abandoned"], results["nonadaptive"]["discrepancies"]) == (2, 0)
    assert (results["adaptive"]["achieved"], results["adaptive"]["discrepancies"]) == (2, 0)


def test_the_recovery_task_takes_the_uav_out_of_the_red_zone(capsys):
    code, out = act(capsys, "uavs")
    assert code == 0
    assert out.startswith(
        "tick 1: agent adaptive stopped before fly(hawk, n1, n2): it violates avoid-red-zones "
        "(never fly into a red zone): hawk over n1, a red zone (immediate D-discrepancy); took "
        "fly(hawk, n1, base) instead, recovering with escape(hawk, n1)"
    )


def test_the_trace_carries_decisions_and_the_facts_changed(capsys, tmp_path):
    trace = tmp_path / "run.jsonl"
    page = tmp_path / "run.html"
    code, _ = act(capsys, "trucks", "--seed", "1", "--trace", str(trace), "--replay", str(page))
    assert code == 0
    records = read_trace(trace)
    assert records[0]["type"] == "episode" and records[0]["world"] == "hddl"
    ticks = [r for r in records if r["type"] == "tick"]
    assert ticks[1]["changed"] == ["(flooded north)"]
    refused = [r for r in records if r["type"] == "decision" and r["events"]]
    assert refused[0]["events"][0]["alternatives"] == [
        [["drive", "truck-0", "depot", "north"], "avoid-flooded"],
        [["drive", "truck-0", "depot", "south"], "safe"],
    ]
    assert records[-1] == {"type": "measures", "achieved": 2, "abandoned": 0, "failed": 0,
                           "discrepancies": 0, "actions": 8, "ticks": 8}
    html = page.read_text()
    assert html == timeline_html(records)
    assert "<summary>agent adaptive refused drive(truck-0, depot, north)" in html
    assert '<span class="fact">(flooded north)</span>' in html


def test_explain_and_replay_read_the_trace(capsys, tmp_path):
    trace = tmp_path / "run.jsonl"
    act(capsys, "trucks", "--seed", "1", "--trace", str(trace))
    assert main(["explain", str(trace)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0] == "episode: trucks, adaptive agent, seed 1"
    assert lines[1].startswith("tick 1: agent adaptive refused drive(truck-0, depot, north)")
    assert lines[-1].startswith("2 refusals and repairs in 7 ticks; measures: achieved 2")
    page = tmp_path / "run.html"
    assert main(["replay", str(trace), "--out", str(page)]) == 0
    assert capsys.readouterr().out.strip() == f"wrote {page} (a timeline: 2 D-discrepancy events)"
    assert page.read_text() == timeline_html(read_trace(trace))


@pytest.mark.parametrize(("options", "message"), [
    (["--lookahead", "0"], "rhtn act: error: --lookahead must be a whole number >= 1, not 0"),
    (["--max-ticks", "0"], "rhtn act: error: --max-ticks must be a whole number >= 1, not 0"),
    (["--seed", "-1"], "rhtn act: error: --seed must be >= 0, not -1"),
])
def test_bad_options_exit_2_with_one_line(capsys, options, message):
    code, out = act(capsys, "trucks", *options)
    assert code == 2 and out.strip() == message


def test_a_bad_directives_file_is_named_with_its_line(capsys, tmp_path):
    bad = tmp_path / "d.hddl"
    bad.write_text("(define (directives d) (:domain trucks)\n(:directive x :condition (wet)))")
    folder = EXAMPLES / "trucks"
    code = main(["act", str(folder / "domain.hddl"), str(folder / "problem.hddl"),
                 "--directives", str(bad)])
    err = capsys.readouterr().err
    assert code == 2
    assert err.strip() == (
        f"rhtn act: error: {bad}:2: directive 'x', :condition: undeclared predicate 'wet'"
    )


def test_a_missing_file_is_one_line(capsys, tmp_path):
    folder = EXAMPLES / "trucks"
    code = main(["act", str(folder / "domain.hddl"), str(tmp_path / "nope.hddl")])
    assert code == 2
    assert "nope.hddl: cannot read the file" in capsys.readouterr().err
