"""``rhtn replay``: a trace file in, one self-contained HTML page out; bad traces refused."""

from __future__ import annotations

import json

import pytest

from episode_traces import oreschu_records
from rhtn.cli import main
from rhtn.worlds import run_episode


def write_trace(path, records):
    path.write_text("".join(json.dumps(r) + "\n" for r in records), encoding="utf-8")
    return path


def one_error_line(capsys):
    err = capsys.readouterr().err
    assert err.count("\n") == 1, err
    return err


def test_replay_writes_one_self_contained_page(tmp_path, capsys):
    trace = write_trace(tmp_path / "episode.jsonl", oreschu_records())
    out = tmp_path / "page.html"
    assert main(["replay", str(trace), "--out", str(out)]) == 0
    assert capsys.readouterr().out == f"wrote {out} (6 ticks, 3 D-discrepancy events)\n"
    html = out.read_text(encoding="utf-8")
    assert html.startswith("<!DOCTYPE html>")
    assert '<script type="application/json" id="rhtn-trace">' in html
    assert "took right(1) instead, 3 steps from green" in html


def test_replay_page_defaults_to_the_trace_name_with_html(tmp_path, capsys):
    trace = write_trace(tmp_path / "episode.jsonl", oreschu_records())
    assert main(["replay", str(trace)]) == 0
    assert (tmp_path / "episode.html").exists()


def test_replay_reads_a_trace_written_by_rhtn_run(tmp_path):
    trace = tmp_path / "run.jsonl"
    run_episode("oreschu", "adaptive", 0.2, 7, trace=trace)
    assert main(["replay", str(trace), "--out", str(tmp_path / "run.html")]) == 0
    assert "refused" in (tmp_path / "run.html").read_text(encoding="utf-8")


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (lambda rs: rs[0].pop("start"), "line 1: episode record: field 'start' is missing"),
        (
            lambda rs: rs[3]["events"].append({"kind": "projected"}),
            "line 4: decision record: field 'events[0].directive' is missing",
        ),
        (
            lambda rs: rs[4]["hazards"][0].update(cell=[5, 6]),
            "line 5: tick record: field 'hazards[0].cell' must be [x, y] inside the 6 x 6 grid",
        ),
    ],
)
def test_a_malformed_trace_is_refused_with_its_line_and_field(tmp_path, capsys, change, message):
    records = oreschu_records()
    change(records)
    trace = write_trace(tmp_path / "bad.jsonl", records)
    assert main(["replay", str(trace), "--out", str(tmp_path / "bad.html")]) == 2
    err = one_error_line(capsys)
    assert err.startswith(f"rhtn replay: error: {trace}, {message}")
    assert not (tmp_path / "bad.html").exists()


def test_a_line_that_is_not_json_is_refused(tmp_path, capsys):
    trace = tmp_path / "bad.jsonl"
    trace.write_text(json.dumps(oreschu_records()[0]) + '\n{"type": "tick",\n')
    assert main(["replay", str(trace)]) == 2
    assert f"{trace}, line 2: not valid JSON" in one_error_line(capsys)


def test_a_missing_trace_is_refused(tmp_path, capsys):
    assert main(["replay", str(tmp_path / "nowhere.jsonl")]) == 2
    assert "cannot read trace" in one_error_line(capsys)


def test_the_page_never_overwrites_its_trace(tmp_path, capsys):
    trace = write_trace(tmp_path / "episode.html", oreschu_records())
    assert main(["replay", str(trace)]) == 2
    assert "would overwrite the trace itself" in one_error_line(capsys)
    assert trace.read_text().startswith('{"type": "episode"')
