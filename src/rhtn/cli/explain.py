"""``rhtn explain TRACE``: every D-discrepancy of an episode, tick by tick, one sentence each.

    rhtn run oreschu --p 0.2 --seed 7 --trace episode.jsonl
    rhtn explain episode.jsonl

The sentences are the decision records' own (``docs/trace-format.md``), e.g. ``tick 3:
agent 0 refused down(0): it would enter red zone 2 (projected D-discrepancy); took
left(0) instead, 20 steps from orange instead of 22``. A trace that does not follow the
format is refused with its file, line and what is wrong (exit status 2).

Compliant's D-discrepancies show as ignored; decisions whose repair kept the violating
step are listed first; runs of like decisions of one agent on consecutive ticks read as
one line (``--all`` prints every decision). Any trace ``rhtn.TraceWriter`` wrote, of any
domain, can be read.
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from rhtn.rebel.decision import IGNORED, KEPT_VIOLATION, UNCHANGED

HELP = (
    "Explain an episode trace: each D-discrepancy met (refused, repaired or ignored), "
    "tick by tick, as one sentence."
)

def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Declare ``rhtn explain``'s arguments."""
    parser.add_argument("trace", metavar="TRACE", help="a JSON Lines trace (rhtn run --trace)")
    parser.add_argument(
        "--all", action="store_true",
        help="every decision, one line each: not only D-discrepancies, and runs not grouped",
    )


def main(args: argparse.Namespace) -> int:
    """Print the explanation of the trace."""
    # Read the whole trace first: a malformed one prints nothing but the error.
    lines = list(explain(args.trace, every_decision=args.all))
    print("\n".join(lines))
    return 0


@dataclass
class _Line:
    """One decision to explain, or a run of like ones by one agent over consecutive ticks."""

    tick: int | None
    agent: Any
    key: tuple[Any, ...] | None
    sentence: str
    last: int | None = None
    count: int = 1

    def text(self) -> str:
        if self.count == 1:
            return f"{_when(self.tick)}: {self.sentence}"
        return (
            f"ticks {self.tick}-{self.last}, {self.count} times: {self.sentence} "
            f"(the first; --all shows each)"
        )


def explain(path: str | Path, *, every_decision: bool = False) -> Iterator[str]:
    """The lines ``rhtn explain`` prints for the trace at ``path``.

    The episode line comes first, then every decision in which a repair kept the step
    that breaks a directive (marked "repair kept the violating step"), then the
    decisions that met a D-discrepancy, tick by tick. Runs of decisions by one agent
    on consecutive ticks that met the same directives with the same responses to the
    same action are grouped into one line, unless ``every_decision``, which prints
    every decision on its own line. A summary closes.

    The trace is streamed through the validator that ``replay`` and ``render`` use
    (:func:`rhtn.viz.records.scan_trace`), so a file of any size is read in bounded
    memory. Raises :class:`~rhtn.rebel.trace.TraceError` naming the file, the line and
    the field that break docs/trace-format.md.
    """
    from rhtn.viz.records import scan_trace

    refusals = ignored = 0
    ticks = 0
    measures: dict[str, Any] | None = None
    head: list[str] = []
    kept: list[str] = []
    lines: list[_Line] = []
    runs: dict[str, _Line] = {}
    for _, record in scan_trace(path):
        kind = record["type"]
        if kind == "episode":
            head.append(_episode_line(record))
        elif kind == "decision":
            events = record["events"]
            if not events and not every_decision:
                continue
            tick = record["tick"]
            if any(e.get("response") == IGNORED for e in events):
                ignored += 1
            if any(e.get("response") != IGNORED for e in events):
                refusals += 1
            if any(_kept_violation(e) for e in events):
                kept.append(f"{_when(tick)}: {record['sentence']}")
            key = None if every_decision or not events else _run_key(events)
            run = runs.get(_agent_key(record["agent"]))
            if (key is not None and run is not None and run.key == key
                    and isinstance(tick, int) and run.last == tick - 1):
                run.last, run.count = tick, run.count + 1
                continue
            line = _Line(tick, record["agent"], key, record["sentence"], tick)
            lines.append(line)
            runs[_agent_key(record["agent"])] = line
        elif kind == "tick":
            ticks = record["tick"]
        elif kind == "measures":
            measures = record
    yield from head
    if kept:
        many = "s" if len(kept) != 1 else ""
        yield f"{len(kept)} decision{many} where the {KEPT_VIOLATION}, breaking a directive:"
        yield from (f"  {line}" for line in kept)
    yield from (line.text() for line in lines)
    if ticks == 0 and measures is None and not lines:
        yield "no tick was played"
    yield _summary(refusals, ignored, ticks, measures)


def _summary(refusals: int, ignored: int, ticks: int, measures: dict[str, Any] | None) -> str:
    noun = "refusal or repair" if refusals == 1 else "refusals and repairs"
    summary = f"{refusals} {noun}"
    if ignored:
        summary += (
            f", {ignored} decision{'s' if ignored != 1 else ''} that ignored a D-discrepancy"
        )
    summary += f" in {ticks} ticks"
    if measures is not None:
        shown = {k: v for k, v in measures.items() if k not in _EPISODE_KEYS}
        summary += "; measures: " + ", ".join(f"{k} {v}" for k, v in shown.items())
    return summary


def _when(tick: int | None) -> str:
    return "no tick" if tick is None else f"tick {tick}"


def _agent_key(agent: Any) -> str:
    return json.dumps(agent, sort_keys=True, default=str)


def _run_key(events: list[dict[str, Any]]) -> tuple[Any, ...]:
    """What makes decisions alike: each event's directive, kind, response and action."""
    return tuple(
        (e.get("directive"), e.get("kind"), e.get("response"), json.dumps(e.get("action")))
        for e in events
    )


def _kept_violation(event: dict[str, Any]) -> bool:
    """True for an event whose repair kept the violating step (older traces: by its fields)."""
    if "kept_violation" in event:
        return event["kept_violation"] is True
    return event.get("response") == UNCHANGED and event.get("kind") == "projected"


_EPISODE_KEYS = ("type", "domain", "agent", "p", "seed", "ticks")


def _episode_line(record: dict[str, Any]) -> str:
    parts = [str(record.get("domain", "a domain of its own"))]
    if "agent" in record:
        parts.append(f"{record['agent']} agent")
    if "p" in record:
        parts.append(f"p {record['p']}")
    if "seed" in record:
        parts.append(f"seed {record['seed']}")
    return "episode: " + ", ".join(parts)
