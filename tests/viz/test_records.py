"""Traces are checked against docs/trace-format.md; a wrong one names its line and field."""

from __future__ import annotations

import json
import math

import pytest

from episode_traces import LAST_TICK, monster_records, oreschu_records
from rhtn.rebel.trace import TraceError
from rhtn.viz.records import check_records, load_trace


def write(path, records, *, blank_after=None):
    lines = [json.dumps(r) for r in records]
    if blank_after is not None:
        lines.insert(blank_after, "")
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def test_hand_drawn_traces_are_valid_and_split_by_type():
    trace = check_records(oreschu_records())
    assert [t["tick"] for t in trace.ticks] == list(range(LAST_TICK + 1))
    assert len(trace.decisions) == 2 * LAST_TICK
    assert trace.measures == {"type": "measures", "goals": 2, "discrepancies": 0, "penalty": 12}
    assert check_records(monster_records()).episode["hazard_kind"] == "monster"


def test_a_decision_belongs_to_the_tick_record_before_it():
    trace = check_records(oreschu_records())
    index, record = next((i, r) for i, r in trace.decisions if r["events"])
    assert record["tick"] == 2 and record["agent"] == 0
    assert index == 1  # taken in the state of tick record 1, before the move of tick 2


def test_unknown_record_types_are_kept_and_ignored():
    records = oreschu_records()
    records.insert(2, {"type": "note", "text": "a world's own record"})
    trace = check_records(records)
    assert len(trace.ticks) == LAST_TICK + 1
    assert trace.records[2]["type"] == "note"


def test_a_trace_file_reads_back_with_blank_lines_skipped(tmp_path):
    path = write(tmp_path / "t.jsonl", oreschu_records(), blank_after=3)
    trace = load_trace(path)
    assert trace.ticks[-1]["tick"] == LAST_TICK


def test_a_wrong_field_is_named_with_its_file_line(tmp_path):
    records = oreschu_records()
    records[1]["agents"][1]["cell"] = [7, 2]
    path = write(tmp_path / "t.jsonl", records, blank_after=1)
    with pytest.raises(TraceError) as err:
        load_trace(path)
    message = str(err.value)
    assert message == (
        f"{path}, line 3: tick record: field 'agents[1].cell' must be [x, y] inside the "
        f"6 x 6 grid, got [7, 2]"
    )


def test_records_without_a_file_are_named_by_position():
    records = oreschu_records()
    del records[0]["width"]
    with pytest.raises(TraceError, match=r"^record 1: episode record: field 'width' is missing$"):
        check_records(records)


def test_a_line_that_is_not_json_is_named(tmp_path):
    path = tmp_path / "t.jsonl"
    path.write_text(json.dumps(oreschu_records()[0]) + "\n{not json\n", encoding="utf-8")
    with pytest.raises(TraceError, match=r"line 2: not valid JSON"):
        load_trace(path)


def mutate(index, change):
    records = oreschu_records()
    change(records[index] if index is not None else records)
    return records


def _decision_with_events(records):
    return next(r for r in records if r["type"] == "decision" and r["events"])


@pytest.mark.parametrize(
    ("records", "message"),
    [
        (mutate(None, lambda rs: rs.pop(0)), "record 1: the first record must be the episode"),
        (mutate(None, lambda rs: rs.insert(3, rs[0])), "record 4: a second episode record"),
        (mutate(0, lambda r: r.update(height=0)), "'height' must be an integer from 1 to 1000"),
        (mutate(0, lambda r: r.update(seed=True)), "field 'seed' must be an integer, got true"),
        (mutate(0, lambda r: r.update(start=[1])), "field 'start' must be [x, y]"),
        (mutate(0, lambda r: r["goals"][1].pop("color")), "field 'goals[1].color' is missing"),
        (mutate(0, lambda r: r.update(agents=[])), "field 'agents' must list at least one agent"),
        (mutate(0, lambda r: r["agents"][1].update(id=0)), "'agents[1].id' repeats agent id 0"),
        (mutate(0, lambda r: r["agents"][0].update(goal=2)), "must index the episode's 2 goals"),
        (mutate(1, lambda r: r.update(tick=1)), "field 'tick' must be 0 in the first tick record"),
        (mutate(4, lambda r: r.update(tick=0)), "field 'tick' must grow: 0 after 0"),
        (mutate(1, lambda r: r["hazards"][0].pop("size")), "'hazards[0].size' is missing"),
        (mutate(1, lambda r: r["agents"][0].update(id=9)), "'agents[0].id' names no agent"),
        (mutate(1, lambda r: r["agents"][0].update(status="asleep")), "must be one of active,"),
        (mutate(1, lambda r: r["agents"][0].update(energy="x")), "energy' must be a number"),
        (mutate(1, lambda r: r.update(gold=[5])), "field 'gold' must hold one count per goal"),
        (mutate(1, lambda r: r.pop("measures")), "tick record: field 'measures' is missing"),
        (mutate(2, lambda r: r.update(agent="zed")), "field 'agent' names no agent"),
        (mutate(2, lambda r: r.update(status="won")), "field 'status' must be one of acted,"),
        (mutate(2, lambda r: r.update(action="up")), "field 'action' must be a task"),
        (mutate(2, lambda r: r.update(sentence=None)), "field 'sentence' must be a string"),
        (
            mutate(None, lambda rs: _decision_with_events(rs)["events"][0].pop("response")),
            "decision record: field 'events[0].response' is missing",
        ),
        (
            mutate(None, lambda rs: _decision_with_events(rs)["events"][0].update(kind="late")),
            "field 'events[0].kind' must be one of immediate, projected",
        ),
        (
            mutate(1, lambda r: r["measures"].update(penalty=math.nan)),
            "field 'measures.penalty' must be a finite number, got nan",
        ),
        (
            mutate(None, lambda rs: rs.insert(1, [1, 2])),
            "record 2: a trace record is a JSON object",
        ),
        (mutate(None, lambda rs: rs.append(rs[-1])), "a second measures record"),
        ([], "no records"),
        (oreschu_records()[:1], "no tick record"),
    ],
)
def test_malformed_traces_are_refused_with_what_is_wrong(records, message):
    with pytest.raises(TraceError) as err:
        check_records(records)
    assert message in str(err.value)


def test_a_trace_of_ones_own_domain_is_refused_with_what_reads_it(tmp_path):
    from rhtn.rebel.decision import Decision
    from rhtn.rebel.trace import TraceWriter
    from rhtn.viz.records import load_trace

    path = tmp_path / "own.jsonl"
    with TraceWriter(path, domain="corridor") as writer:
        writer.write(Decision("robot", "acted", ("right",), tick=0))
    with pytest.raises(TraceError, match=r'line 1: a trace of domain "corridor" has no map to '
                                         r"draw; .*rhtn explain reads this one"):
        load_trace(path)
