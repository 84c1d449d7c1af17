"""JSON Lines traces: writing decisions, reading them back, refusing bad lines."""

import json

import pytest

from rhtn.rebel.decision import Decision
from rhtn.rebel.trace import TraceError, TraceWriter, read_trace


def test_trace_round_trips_decisions_and_records(tmp_path):
    path = tmp_path / "t.jsonl"
    with TraceWriter(path) as writer:
        writer.write_record({"type": "episode", "seed": 7})
        writer.write(Decision(3, "acted", ("up", 3), tick=0))
    records = read_trace(path)
    assert [r["type"] for r in records] == ["episode", "decision"]
    assert records[1]["sentence"] == "agent 3 did up(3)"


def test_reading_a_bad_line_names_the_file_and_line(tmp_path):
    path = tmp_path / "t.jsonl"
    path.write_text(json.dumps({"type": "episode"}) + "\n{oops\n")
    with pytest.raises(TraceError, match=r"t.jsonl, line 2: not valid JSON"):
        read_trace(path)


def test_a_record_without_a_type_is_refused(tmp_path):
    path = tmp_path / "t.jsonl"
    path.write_text("[1, 2]\n")
    with pytest.raises(TraceError, match="line 1: a trace record is a JSON object"):
        read_trace(path)


def test_a_missing_trace_is_a_clear_error(tmp_path):
    with pytest.raises(TraceError, match="cannot read trace"):
        read_trace(tmp_path / "nope.jsonl")


def test_a_trace_that_is_not_utf8_names_the_line(tmp_path):
    path = tmp_path / "t.jsonl"
    path.write_bytes(b'{"type": "episode"}\n\xff\xfe\n')
    with pytest.raises(TraceError, match=r"t.jsonl, line 2: not UTF-8 text"):
        read_trace(path)


def test_a_trace_of_decisions_alone_starts_with_an_episode_header(tmp_path):
    path = tmp_path / "t.jsonl"
    with TraceWriter(path, domain="corridor") as writer:
        writer.write(Decision("robot", "acted", ("right",), tick=0))
        writer.write(Decision("robot", "idle", None, tick=1))
    records = read_trace(path)
    assert records[0] == {"type": "episode", "version": 1, "domain": "corridor"}
    assert [r["type"] for r in records] == ["episode", "decision", "decision"]


def test_an_unterminated_string_reads_without_a_doubled_at(tmp_path):
    path = tmp_path / "t.jsonl"
    path.write_text('{"type": "episode", "domain": "x\n')  # json: "Invalid control character at"
    with pytest.raises(TraceError) as error:
        read_trace(path)
    assert "at at" not in str(error.value)
    assert "not valid JSON (Invalid control character at column 33)" in str(error.value)
