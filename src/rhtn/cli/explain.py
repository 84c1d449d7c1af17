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
from typing import Any, NoReturn

from rhtn.rebel.trace import TraceError, iter_numbered

HELP = "Explain an episode trace: each refusal and repair, tick by tick, as one sentence."

EVENT_KINDS = ("immediate", "projected")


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

    Raises :class:`~rhtn.rebel.trace.TraceError` naming the file and line that break the
    format: the first record must be an ``episode``, decisions need an integer ``tick``,
    a ``sentence`` and a list of ``events``, ticks an integer ``tick``.
    """
    refusals = 0
    ticks = 0
    measures: dict[str, Any] | None = None
    for number, record in _records(Path(path)):
        kind = record["type"]
        if kind == "episode":
            yield _episode_line(record)
        elif kind == "decision":
            _check_decision(path, number, record)
            if record["events"] or every_decision:
                refusals += bool(record["events"])
                yield f"tick {record['tick']}: {record['sentence']}"
        elif kind == "tick":
            if type(record.get("tick")) is not int:
                _fail(path, number, "a 'tick' record needs an integer 'tick'")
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


def _records(path: Path) -> Iterator[tuple[int, dict[str, Any]]]:
    """The trace's records with their line numbers, the 'episode' record first."""
    seen = False
    for number, record in iter_numbered(path):
        if not seen and record["type"] != "episode":
            _fail(
                path, number,
                f"the first record must be the 'episode' record, not {record['type']!r}",
            )
        seen = True
        yield number, record
    if not seen:
        raise TraceError(f"{path}: empty trace: no 'episode' record")


def _check_decision(path: str | Path, number: int, record: dict[str, Any]) -> None:
    if type(record.get("tick")) is not int:
        _fail(path, number, "a 'decision' record needs an integer 'tick'")
    if not isinstance(record.get("sentence"), str):
        _fail(path, number, "a 'decision' record needs a 'sentence' string")
    events = record.get("events")
    if not isinstance(events, list):
        _fail(path, number, "a 'decision' record needs a list of 'events'")
    for index, event in enumerate(events):
        if not isinstance(event, dict) or event.get("kind") not in EVENT_KINDS:
            _fail(
                path, number,
                f"event {index} of the decision needs a 'kind' of immediate or projected",
            )


def _episode_line(record: dict[str, Any]) -> str:
    parts = [str(record.get("domain", "?")), f"{record.get('agent', '?')} agent"]
    if "p" in record:
        parts.append(f"p {record['p']}")
    if "seed" in record:
        parts.append(f"seed {record['seed']}")
    return "episode: " + ", ".join(parts)


def _fail(path: str | Path, number: int, what: str) -> NoReturn:
    raise TraceError(f"{path}, line {number}: {what}")
