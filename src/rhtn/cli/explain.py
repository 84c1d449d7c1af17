"""``rhtn explain TRACE``: every refusal and repair of an episode, tick by tick, one sentence each.

    rhtn run oreschu --p 0.2 --seed 7 --trace episode.jsonl
    rhtn explain episode.jsonl

The sentences are the decision records' own (``docs/trace-format.md``), e.g. ``tick 3:
agent 0 refused down(0): it would enter red zone 2 (projected D-discrepancy); took
left(0) instead, 20 steps from orange instead of 22``. A trace that does not follow the
format is refused with its file, line and what is wrong (exit status 2).
"""

from __future__ import annotations

import argparse
from collections.abc import Iterator
from pathlib import Path
from typing import Any

HELP = "Explain an episode trace: each refusal and repair, tick by tick, as one sentence."

def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Declare ``rhtn explain``'s arguments."""
    parser.add_argument("trace", metavar="TRACE", help="a JSON Lines trace (rhtn run --trace)")
    parser.add_argument(
        "--all", action="store_true", help="every decision, not only refusals and repairs"
    )


def main(args: argparse.Namespace) -> int:
    """Print the explanation of the trace."""
    # Read the whole trace first: a malformed one prints nothing but the error.
    lines = list(explain(args.trace, every_decision=args.all))
    print("\n".join(lines))
    return 0


def explain(path: str | Path, *, every_decision: bool = False) -> Iterator[str]:
    """The lines ``rhtn explain`` prints for the trace at ``path``.

    The trace is streamed through the validator that ``replay`` and ``render`` use
    (:func:`rhtn.viz.records.scan_trace`), so a file of any size is read in bounded
    memory. Raises :class:`~rhtn.rebel.trace.TraceError` naming the file, the line and
    the field that break docs/trace-format.md.
    """
    from rhtn.viz.records import scan_trace

    refusals = 0
    ticks = 0
    measures: dict[str, Any] | None = None
    for _, record in scan_trace(path):
        kind = record["type"]
        if kind == "episode":
            yield _episode_line(record)
        elif kind == "decision":
            if record["events"] or every_decision:
                refusals += bool(record["events"])
                yield f"tick {record['tick']}: {record['sentence']}"
        elif kind == "tick":
            ticks = record["tick"]
        elif kind == "measures":
            measures = record
    if ticks == 0 and measures is None and refusals == 0:
        yield "no tick was played"
    noun = "refusal or repair" if refusals == 1 else "refusals and repairs"
    summary = f"{refusals} {noun} in {ticks} ticks"
    if measures is not None:
        shown = {k: v for k, v in measures.items() if k not in _EPISODE_KEYS}
        summary += "; measures: " + ", ".join(f"{k} {v}" for k, v in shown.items())
    yield summary


_EPISODE_KEYS = ("type", "domain", "agent", "p", "seed", "ticks")


def _episode_line(record: dict[str, Any]) -> str:
    parts = [str(record.get("domain", "?")), f"{record.get('agent', '?')} agent"]
    if "p" in record:
        parts.append(f"p {record['p']}")
    if "seed" in record:
        parts.append(f"seed {record['seed']}")
    return "episode: " + ", ".join(parts)
