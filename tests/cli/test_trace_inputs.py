"""One trace validator for explain, replay and render --from-trace: each refuses the same
malformed traces with exit 2 and one line, and writes nothing."""

from __future__ import annotations

import json

import pytest

from episode_traces import oreschu_records
from rhtn.cli import main

COMMANDS = ("explain", "replay", "render")


def _argv(command, trace, tmp_path):
    if command == "explain":
        return ["explain", str(trace)]
    if command == "replay":
        return ["replay", str(trace), "--out", str(tmp_path / "page.html")]
    return ["render", "--from-trace", str(trace), "--out", str(tmp_path / "map.png")]


def _lines(mutate=None):
    records = oreschu_records()
    if mutate is not None:
        mutate(records)
    return [json.dumps(r) for r in records]


def _refused(command, tmp_path, capsys, lines, message):
    trace = tmp_path / "t.jsonl"
    trace.write_text("\n".join(lines) + "\n", encoding="utf-8")
    before = sorted(p.name for p in tmp_path.iterdir())
    capsys.readouterr()
    assert main(_argv(command, trace, tmp_path)) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1 and "Traceback" not in err
    assert message in err, err
    assert sorted(p.name for p in tmp_path.iterdir()) == before  # nothing written


def _set(index, **fields):
    return lambda rs: rs[index].update(fields)


CASES = [
    (lambda rs: rs[0].pop("agents"), "field 'agents' is missing"),
    (lambda rs: rs[0].pop("width"), "field 'width' is missing"),
    (lambda rs: rs[1].pop("hazards"), "tick record: field 'hazards' is missing"),
    (_set(0, width="abc"), "field 'width' must be an integer from 1 to 1000, got \"abc\""),
    (_set(0, width=-5), "field 'width' must be an integer from 1 to 1000, got -5"),
    (_set(0, width=100_000), "field 'width' must be an integer from 1 to 1000, got 100000"),
    (_set(0, start=[1e9, 0]), "field 'start' must be [x, y] inside the"),
    (_set(0, start=[10**9, 0]), "field 'start' must be [x, y] inside the"),
    (_set(0, goals=None), "field 'goals' must be a list, got null"),
    (_set(0, domain="chess"), "field 'domain' names no known world: \"chess\""),
    (_set(0, version=99), "field 'version' is 99: this rhtn reads trace version 1"),
    (_set(0, p=float("nan")), "field 'p' must be a finite number, got nan"),  # a NaN literal
]


@pytest.mark.parametrize("command", COMMANDS)
@pytest.mark.parametrize(("mutate", "message"), CASES)
def test_every_reader_refuses_the_same_malformed_trace(command, mutate, message, tmp_path, capsys):
    _refused(command, tmp_path, capsys, _lines(mutate), message)


@pytest.mark.parametrize("command", COMMANDS)
@pytest.mark.parametrize("where", [0, 1])
def test_a_line_nested_100000_deep_is_refused_without_a_recursion_error(
    command, where, tmp_path, capsys
):
    lines = _lines()
    lines.insert(where, '{"type": "note", "x": ' + "[" * 100_000 + "]" * 100_000 + "}")
    _refused(command, tmp_path, capsys, lines, f"line {where + 1}: nested too deeply")


@pytest.mark.parametrize("command", COMMANDS)
def test_a_record_nested_past_the_depth_bound_is_refused(command, tmp_path, capsys):
    lines = _lines()
    lines.insert(1, '{"type": "note", "x": ' + "[" * 40 + "]" * 40 + "}")
    _refused(command, tmp_path, capsys, lines, "nests lists and objects more than 32 deep")


@pytest.mark.parametrize("command", ["replay", "render"])
def test_a_trace_larger_than_the_bound_is_refused_before_it_is_read(
    command, tmp_path, capsys, monkeypatch
):
    monkeypatch.setattr("rhtn.viz.records.MAX_TRACE_BYTES", 1024)
    _refused(command, tmp_path, capsys, _lines(), "more than the 0 MiB a trace may have")


def test_explain_streams_a_trace_larger_than_the_bound(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr("rhtn.viz.records.MAX_TRACE_BYTES", 1024)
    trace = tmp_path / "t.jsonl"
    trace.write_text("\n".join(_lines()) + "\n", encoding="utf-8")
    assert main(["explain", str(trace)]) == 0
    assert capsys.readouterr().out.startswith("episode: oreschu")


@pytest.mark.parametrize("command", COMMANDS)
def test_a_valid_trace_is_read_by_every_reader(command, tmp_path, capsys):
    trace = tmp_path / "t.jsonl"
    trace.write_text("\n".join(_lines()) + "\n", encoding="utf-8")
    assert main(_argv(command, trace, tmp_path)) == 0


def test_render_refuses_a_trace_too_wide_to_draw_at_this_cell_size(tmp_path, capsys):
    lines = _lines(_set(0, width=1000, height=1000))
    _refused("render", tmp_path, capsys, lines, "the picture would be 24000 x 24000 pixels")


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--cell-px", "100000"], "the picture would be 2000000 x 2000000 pixels"),
        (["--set", "width=100000"], "oreschu: width must be an integer from 1 to 1000"),
    ],
)
def test_render_refuses_a_picture_too_large_before_playing(argv, message, tmp_path, capsys):
    assert main(["render", "oreschu", *argv, "--out", str(tmp_path / "m.png")]) == 2
    assert message in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []
