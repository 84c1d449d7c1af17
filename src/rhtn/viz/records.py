"""The one trace validator (docs/trace-format.md), and episode traces as pictures read them.

:class:`TraceChecker` checks records one at a time, keeping only what later records are
checked against, so that every reader shares one set of rules: :func:`scan_trace`
streams a file of any size through it (``rhtn explain``), :func:`load_trace` reads a file
of at most :data:`rhtn.limits.MAX_TRACE_BYTES` into an :class:`EpisodeTrace` (``rhtn
replay``, ``rhtn render --from-trace``), and :func:`check_records` checks records from
``run_episode(..., record=True)``. A malformed trace is refused with the line and the
field that is wrong instead of drawing a wrong picture. Records of types the format does
not describe are kept and otherwise ignored: worlds may add their own.
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, NoReturn

from rhtn.limits import MAX_GRID_SIDE, MAX_TRACE_BYTES, MAX_TRACE_DEPTH
from rhtn.rebel.decision import ABANDONED, ACTED, FAILED, IDLE, RESPONSES
from rhtn.rebel.trace import TRACE_VERSION, TraceError, iter_numbered
from rhtn.worlds.simulator import ACTIVE, DEAD, REACHED, STOPPED

# The statuses are the simulator's and the decision's own (one "abandoned" for both).
AGENT_STATUSES = (ACTIVE, REACHED, ABANDONED, STOPPED, DEAD)
DECISION_STATUSES = (ACTED, IDLE, ABANDONED, FAILED)
EVENT_KINDS = ("immediate", "projected")
EVENT_RESPONSES = RESPONSES
EVENT_FIELDS = (
    "kind",
    "directive",
    "witness",
    "violation",
    "action",
    "response",
    "replacement",
    "alternatives",
    "note",
    "overridden_by",
)


@dataclass(frozen=True)
class EpisodeTrace:
    """One episode's records, split by type.

    Attributes:
        episode: the ``episode`` record (the map: size, start, goals, agents).
        ticks: the ``tick`` records in order; ``ticks[0]`` is the state before any move.
        decisions: ``(index, record)`` pairs, ``index`` being the position in ``ticks``
            of the last tick record before the decision: the state it was taken in.
        measures: the final ``measures`` record, or None when the trace has none.
        records: every record, in order, unknown types included.
    """

    episode: dict[str, Any]
    ticks: list[dict[str, Any]]
    decisions: list[tuple[int, dict[str, Any]]] = field(default_factory=list)
    measures: dict[str, Any] | None = None
    records: list[dict[str, Any]] = field(default_factory=list)

    def tick_index(self, tick: int) -> int:
        """The position in :attr:`ticks` of the record whose ``tick`` is ``tick``.

        Raises KeyError when the episode has no such tick.
        """
        for index, record in enumerate(self.ticks):
            if record["tick"] == tick:
                return index
        raise KeyError(tick)

    def paths(self, upto: int) -> dict[Any, list[list[int]]]:
        """Each agent's cells from ``ticks[0]`` to ``ticks[upto]``: the path taken so far."""
        paths: dict[Any, list[list[int]]] = {}
        for record in self.ticks[: upto + 1]:
            for agent in record["agents"]:
                cells = paths.setdefault(agent["id"], [])
                if not cells or cells[-1] != list(agent["cell"]):
                    cells.append(list(agent["cell"]))
        return paths


def load_trace(path: str | Path) -> EpisodeTrace:
    """Read and check a JSON Lines trace file of at most :data:`MAX_TRACE_BYTES`.

    Raises :class:`~rhtn.rebel.trace.TraceError` naming the file, the line and the field
    that is wrong, or the file's size when it is larger than the bound.
    """
    try:
        size = Path(path).stat().st_size
    except OSError as err:
        raise TraceError(f"cannot read trace {path}: {err.strerror}") from None
    if size > MAX_TRACE_BYTES:
        raise TraceError(
            f"{path} is {size / 2**20:.1f} MiB, more than the {MAX_TRACE_BYTES // 2**20} MiB "
            f"a trace may have to be drawn or replayed (rhtn explain reads any size)"
        )
    checker = TraceChecker(str(path))
    collected = _Collected()
    for number, record in iter_numbered(path):
        collected.add(checker.check(record, f"{path}, line {number}"), record, checker)
    checker.finish()
    return collected.trace(checker)


def scan_trace(path: str | Path) -> Iterator[tuple[int, dict[str, Any]]]:
    """Yield ``(line number, record)`` of a trace file of any size, each checked in turn.

    Memory stays bounded by one record: nothing but what later checks need is kept.
    Besides a world's trace, this reads a trace of a domain of one's own, which starts
    with :func:`rhtn.rebel.trace.header_record` (no map, no tick records needed).
    Raises :class:`~rhtn.rebel.trace.TraceError` at the first wrong record (after
    yielding the ones before it) and at the end for a world's trace with no tick record.
    """
    checker = TraceChecker(str(path), drawable=False)
    for number, record in iter_numbered(path):
        checker.check(record, f"{path}, line {number}")
        yield number, record
    checker.finish()


def check_records(
    records: Sequence[Any], *, source: str | None = None, lines: Sequence[int] | None = None
) -> EpisodeTrace:
    """Check ``records`` against docs/trace-format.md and split them by type.

    ``lines`` gives each record's line number in ``source`` (for messages); without it a
    record is named by its position, counting from 1.

    Raises :class:`~rhtn.rebel.trace.TraceError` on the first wrong record, e.g.
    ``"t.jsonl, line 3: tick record: field 'agents[1].cell' must be [x, y] inside the
    6 x 6 grid, got [7, 2]"``.
    """

    def where(i: int) -> str:
        place = f"line {lines[i]}" if lines is not None else f"record {i + 1}"
        return f"{source}, {place}" if source else place

    checker = TraceChecker(source)
    collected = _Collected()
    for i, record in enumerate(records):
        collected.add(checker.check(record, where(i)), record, checker)
    checker.finish()
    return collected.trace(checker)


class TraceChecker:
    """Checks the records of one trace in order, against docs/trace-format.md.

    Call :meth:`check` on each record, then :meth:`finish`. Only the episode record and
    the last tick number are kept, so a trace of any length is checked in bounded memory.
    ``drawable`` False also accepts a trace of a domain of one's own (its header has no
    map): only its decisions are checked, for ``rhtn explain``.
    """

    def __init__(self, source: str | None = None, *, drawable: bool = True) -> None:
        self.source = source
        self.drawable = drawable
        self.plain = False
        self.episode: dict[str, Any] | None = None
        self.ticks = 0
        self.last_tick: int | None = None
        self.measures = False
        self.records = 0

    def check(self, record: Any, where: str) -> str:
        """Check the next record (``where`` names it in messages); returns its type.

        Raises:
            TraceError: naming ``where``, the record's type and the field that is wrong.
        """
        first = self.records == 0
        self.records += 1
        if not isinstance(record, dict) or not isinstance(record.get("type"), str):
            raise TraceError(f"{where}: a trace record is a JSON object with a string 'type'")
        kind = record["type"]
        check = _Check(where, kind)
        if first and kind != "episode":
            raise TraceError(f"{where}: the first record must be the episode record, not {kind!r}")
        _check_values(check, record)  # depth and NaN first: later checks may recurse
        if kind == "episode":
            if self.episode is not None:
                raise TraceError(f"{where}: a second episode record (one trace, one episode)")
            self.plain = "hazard_kind" not in record and "width" not in record
            if self.plain and self.drawable:
                raise TraceError(
                    f"{where}: a trace of domain {_show(record.get('domain', '?'))} has no "
                    f"map to draw; only a world's trace (rhtn run --trace) can be replayed or "
                    f"rendered, and rhtn explain reads this one"
                )
            if self.plain:
                _check_header(check, record)
            else:
                _check_episode(check, record)
            self.episode = record
        elif kind == "tick" and self.plain and not _is_timeline(self.episode):
            check.fail("tick", "comes in a world's trace only, not after a plain header")
        elif kind == "tick":
            assert self.episode is not None
            if self.plain:
                _check_timeline_tick(check, record)
            else:
                _check_tick(check, record, self.episode)
            if self.last_tick is None and record["tick"] != 0:
                check.fail("tick", f"must be 0 in the first tick record, got {record['tick']!r}")
            if self.last_tick is not None and record["tick"] <= self.last_tick:
                check.fail("tick", f"must grow: {record['tick']} after {self.last_tick}")
            self.last_tick = record["tick"]
            self.ticks += 1
        elif kind == "decision":
            assert self.episode is not None
            _check_decision(check, record, None if self.plain else self.episode)
        elif kind == "measures":
            if self.measures:
                raise TraceError(f"{where}: a second measures record (it comes once, last)")
            self.measures = True
        return kind

    def finish(self) -> None:
        """Refuse a trace that ended without any record or without a tick record."""
        if not self.records:
            raise TraceError(f"{self.source or 'the trace'}: no records (an empty trace)")
        if not self.ticks and not self.plain:
            raise TraceError(
                f"{self.source or 'the trace'}: no tick record, so there is nothing to draw"
            )


class _Collected:
    """The records of a checked trace, split by type, to build an :class:`EpisodeTrace`."""

    def __init__(self) -> None:
        self.ticks: list[dict[str, Any]] = []
        self.decisions: list[tuple[int, dict[str, Any]]] = []
        self.measures: dict[str, Any] | None = None
        self.records: list[dict[str, Any]] = []

    def add(self, kind: str, record: dict[str, Any], checker: TraceChecker) -> None:
        self.records.append(record)
        if kind == "tick":
            self.ticks.append(record)
        elif kind == "decision":
            self.decisions.append((max(len(self.ticks) - 1, 0), record))
        elif kind == "measures":
            self.measures = record

    def trace(self, checker: TraceChecker) -> EpisodeTrace:
        assert checker.episode is not None  # finish() passed: there were records
        return EpisodeTrace(
            checker.episode, self.ticks, self.decisions, self.measures, self.records
        )


class _Check:
    """Checks fields of one record; every failure names the record and the field."""

    def __init__(self, where: str, kind: str) -> None:
        self.where = where
        self.kind = kind

    def fail(self, name: str, message: str) -> NoReturn:
        raise TraceError(f"{self.where}: {self.kind} record: field '{name}' {message}")

    def get(self, obj: dict[str, Any], key: str, name: str) -> Any:
        if key not in obj:
            self.fail(name, "is missing")
        return obj[key]

    def obj(self, value: Any, name: str) -> dict[str, Any]:
        if not isinstance(value, dict):
            self.fail(name, f"must be an object, got {_show(value)}")
        return value

    def items(self, value: Any, name: str) -> list[Any]:
        if not isinstance(value, list):
            self.fail(name, f"must be a list, got {_show(value)}")
        return value

    def integer(
        self, value: Any, name: str, low: int | None = None, *, none: bool = False,
        high: int | None = None,
    ) -> None:
        if none and value is None:
            return
        if (
            not _is_int(value)
            or (low is not None and value < low)
            or (high is not None and value > high)
        ):
            wanted = "an integer" if low is None else f"an integer >= {low}"
            if high is not None:
                wanted = f"an integer from {low} to {high}"
            self.fail(name, f"must be {wanted}{' or null' if none else ''}, got {_show(value)}")

    def number(self, value: Any, name: str) -> None:
        if not _is_number(value):
            self.fail(name, f"must be a number, got {_show(value)}")

    def text(self, value: Any, name: str, *, none: bool = False) -> None:
        if not (isinstance(value, str) or (none and value is None)):
            self.fail(name, f"must be a string{' or null' if none else ''}, got {_show(value)}")

    def choice(self, value: Any, name: str, choices: tuple[str, ...]) -> None:
        if value not in choices:
            self.fail(name, f"must be one of {', '.join(choices)}; got {_show(value)}")

    def ident(self, value: Any, name: str) -> None:
        if not (_is_int(value) or isinstance(value, str)):
            self.fail(name, f"must be an integer or a string, got {_show(value)}")

    def cell(self, value: Any, name: str, width: int, height: int) -> None:
        if not (
            isinstance(value, list)
            and len(value) == 2
            and all(_is_int(v) for v in value)
            and 0 <= value[0] < width
            and 0 <= value[1] < height
        ):
            self.fail(
                name, f"must be [x, y] inside the {width} x {height} grid, got {_show(value)}"
            )

    def task(self, value: Any, name: str, *, none: bool = False) -> None:
        if none and value is None:
            return
        if not (isinstance(value, list) and value and isinstance(value[0], str)):
            self.fail(
                name,
                f"must be a task, a list whose first item is its name "
                f'(e.g. ["down", 3]){" or null" if none else ""}, got {_show(value)}',
            )


def _check_episode(c: _Check, record: dict[str, Any]) -> None:
    from rhtn.worlds import WORLDS

    version = c.get(record, "version", "version")
    c.integer(version, "version", 1)
    if version != TRACE_VERSION:
        c.fail("version", f"is {version}: this rhtn reads trace version {TRACE_VERSION}")
    for key in ("domain", "agent", "hazard_kind"):
        c.text(c.get(record, key, key), key)
    if record["domain"] not in WORLDS:
        c.fail("domain", f"names no known world: {_show(record['domain'])} (known: "
               f"{', '.join(WORLDS)})")
    c.number(c.get(record, "p", "p"), "p")
    c.integer(c.get(record, "seed", "seed"), "seed")
    if "config" in record:
        c.obj(record["config"], "config")
    width, height = c.get(record, "width", "width"), c.get(record, "height", "height")
    c.integer(width, "width", 1, high=MAX_GRID_SIDE)
    c.integer(height, "height", 1, high=MAX_GRID_SIDE)
    c.cell(c.get(record, "start", "start"), "start", width, height)
    goals = c.items(c.get(record, "goals", "goals"), "goals")
    for g, goal in enumerate(goals):
        name = f"goals[{g}]"
        c.obj(goal, name)
        c.ident(c.get(goal, "id", f"{name}.id"), f"{name}.id")
        c.cell(c.get(goal, "cell", f"{name}.cell"), f"{name}.cell", width, height)
        c.text(c.get(goal, "name", f"{name}.name"), f"{name}.name")
        c.text(c.get(goal, "color", f"{name}.color"), f"{name}.color")
        if "coins" in goal:
            c.integer(goal["coins"], f"{name}.coins", 0)
    agents = c.items(c.get(record, "agents", "agents"), "agents")
    if not agents:
        c.fail("agents", "must list at least one agent")
    seen: set[Any] = set()
    for a, agent in enumerate(agents):
        name = f"agents[{a}]"
        c.obj(agent, name)
        ident = c.get(agent, "id", f"{name}.id")
        c.ident(ident, f"{name}.id")
        if ident in seen:
            c.fail(f"{name}.id", f"repeats agent id {_show(ident)}")
        seen.add(ident)
        c.text(c.get(agent, "name", f"{name}.name"), f"{name}.name")
        _check_goal_index(c, c.get(agent, "goal", f"{name}.goal"), f"{name}.goal", len(goals))


def _check_header(c: _Check, record: dict[str, Any]) -> None:
    """The plain header of a trace of a domain of one's own (no map)."""
    version = c.get(record, "version", "version")
    c.integer(version, "version", 1)
    if version != TRACE_VERSION:
        c.fail("version", f"is {version}: this rhtn reads trace version {TRACE_VERSION}")
    for key in ("domain", "agent"):
        if key in record:
            c.text(record[key], key)


def _is_timeline(episode: dict[str, Any] | None) -> bool:
    """True for the header of an online HDDL episode (``rhtn act``): ticks, but no map."""
    return episode is not None and episode.get("world") == "hddl"


def _check_timeline_tick(c: _Check, record: dict[str, Any]) -> None:
    """A tick of an online HDDL episode: the facts the events changed and the action."""
    c.integer(c.get(record, "tick", "tick"), "tick", 0)
    for k, fact in enumerate(c.items(c.get(record, "changed", "changed"), "changed")):
        c.text(fact, f"changed[{k}]")
    c.task(c.get(record, "action", "action"), "action", none=True)


def _check_goal_index(c: _Check, value: Any, name: str, count: int) -> None:
    c.integer(value, name, 0, none=True)
    if value is not None and value >= count:
        c.fail(name, f"must index the episode's {count} goals, got {value}")


def _check_tick(c: _Check, record: dict[str, Any], episode: dict[str, Any]) -> None:
    width, height = episode["width"], episode["height"]
    c.integer(c.get(record, "tick", "tick"), "tick", 0)
    hazards = c.items(c.get(record, "hazards", "hazards"), "hazards")
    for h, hazard in enumerate(hazards):
        name = f"hazards[{h}]"
        c.obj(hazard, name)
        c.ident(c.get(hazard, "id", f"{name}.id"), f"{name}.id")
        c.cell(c.get(hazard, "cell", f"{name}.cell"), f"{name}.cell", width, height)
        c.integer(c.get(hazard, "size", f"{name}.size"), f"{name}.size", 1)
        if "hp" in hazard:
            c.integer(hazard["hp"], f"{name}.hp", 0)
    known = {agent["id"] for agent in episode["agents"]}
    agents = c.items(c.get(record, "agents", "agents"), "agents")
    for a, agent in enumerate(agents):
        name = f"agents[{a}]"
        c.obj(agent, name)
        ident = c.get(agent, "id", f"{name}.id")
        if ident not in known:
            c.fail(f"{name}.id", f"names no agent of the episode record: {_show(ident)}")
        c.cell(c.get(agent, "cell", f"{name}.cell"), f"{name}.cell", width, height)
        c.choice(c.get(agent, "status", f"{name}.status"), f"{name}.status", AGENT_STATUSES)
        _check_goal_index(
            c, c.get(agent, "goal", f"{name}.goal"), f"{name}.goal", len(episode["goals"])
        )
        for key in ("energy", "hp"):
            if key in agent:
                c.number(agent[key], f"{name}.{key}")
    if "gold" in record:
        gold = c.items(record["gold"], "gold")
        if len(gold) != len(episode["goals"]):
            c.fail(
                "gold", f"must hold one count per goal ({len(episode['goals'])}), got {len(gold)}"
            )
        for g, coins in enumerate(gold):
            c.integer(coins, f"gold[{g}]", 0)
    c.obj(c.get(record, "measures", "measures"), "measures")


def _check_decision(
    c: _Check, record: dict[str, Any], episode: dict[str, Any] | None
) -> None:
    """A decision record; ``episode`` None for a plain header, which lists no agents."""
    c.integer(c.get(record, "tick", "tick"), "tick", 0, none=True)
    agent = c.get(record, "agent", "agent")
    if isinstance(agent, list | dict):
        c.fail("agent", f"must be a name or an id, got {_show(agent)}")
    if episode is not None:
        names = {a["id"] for a in episode["agents"]} | {a["name"] for a in episode["agents"]}
        if agent not in names:
            c.fail("agent", f"names no agent of the episode record: {_show(agent)}")
    c.choice(c.get(record, "status", "status"), "status", DECISION_STATUSES)
    c.task(c.get(record, "action", "action"), "action", none=True)
    if "task" in record:
        c.task(record["task"], "task", none=True)
    if "chain" in record:
        for k, link in enumerate(c.items(record["chain"], "chain")):
            if not (isinstance(link, list) and len(link) == 2):
                c.fail(f"chain[{k}]", f"must be [task, method], got {_show(link)}")
            c.task(link[0], f"chain[{k}][0]")
            c.text(link[1], f"chain[{k}][1]", none=True)
    events = c.items(c.get(record, "events", "events"), "events")
    for e, event in enumerate(events):
        name = f"events[{e}]"
        c.obj(event, name)
        for key in EVENT_FIELDS:
            c.get(event, key, f"{name}.{key}")
        c.choice(event["kind"], f"{name}.kind", EVENT_KINDS)
        c.text(event["directive"], f"{name}.directive")
        c.text(event["violation"], f"{name}.violation")
        c.task(event["action"], f"{name}.action")
        c.choice(event["response"], f"{name}.response", EVENT_RESPONSES)
        c.task(event["replacement"], f"{name}.replacement", none=True)
        c.items(event["alternatives"], f"{name}.alternatives")
        c.text(event["note"], f"{name}.note")
        c.text(event["overridden_by"], f"{name}.overridden_by", none=True)
    c.text(c.get(record, "sentence", "sentence"), "sentence")


def _check_values(c: _Check, record: dict[str, Any]) -> None:
    """Refuse nesting deeper than :data:`MAX_TRACE_DEPTH`, and NaN or infinities anywhere.

    Python reads NaN, but JSON (and the page) cannot. Iterative, so a deep record costs
    no Python stack.
    """
    stack: list[tuple[Any, str, int]] = [(record, "", 1)]
    while stack:
        value, name, depth = stack.pop()
        if isinstance(value, float) and not math.isfinite(value):
            c.fail(name or "(record)", f"must be a finite number, got {value}")
        if isinstance(value, dict | list):
            if depth > MAX_TRACE_DEPTH:
                c.fail(name, f"nests lists and objects more than {MAX_TRACE_DEPTH} deep")
            items = value.items() if isinstance(value, dict) else enumerate(value)
            for key, item in items:
                if isinstance(value, dict):
                    sub = f"{name}.{key}" if name else str(key)
                else:
                    sub = f"{name}[{key}]"
                stack.append((item, sub, depth + 1))


def _is_int(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _is_number(value: Any) -> bool:
    return (isinstance(value, int | float) and not isinstance(value, bool)) and math.isfinite(value)


def _show(value: Any) -> str:
    """A short JSON rendering of a bad value for an error message (one line, bounded)."""
    try:
        text = json.dumps(value, ensure_ascii=True)
    except (TypeError, ValueError):
        text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."
