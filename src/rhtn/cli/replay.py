"""``rhtn replay``: turn an episode trace into one self-contained HTML page.

    rhtn replay episode.jsonl --out episode.html

The page opens from disk with no network: the map on a canvas with play, pause, step
and a tick slider, each agent's path, the measures so far, and every D-discrepancy,
refusal and repair with its sentence; clicking one shows it on the map. The trace of an
online HDDL episode (``rhtn act --trace``) has no map: it gets a timeline page instead
(:mod:`rhtn.viz.timeline`), each refusal with its why and the facts the events changed.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from rhtn.errors import ConfigError

HELP = "Write an episode trace as a self-contained HTML replay page that explains each refusal."


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Declare ``rhtn replay``'s arguments."""
    parser.add_argument("trace", metavar="TRACE", help="a JSON Lines trace (rhtn run --trace)")
    parser.add_argument(
        "--out",
        metavar="FILE.html",
        help="where to write the page (default: TRACE with the suffix .html)",
    )


def main(args: argparse.Namespace) -> int:
    """Check the trace, then write the page."""
    from rhtn.viz.records import load_trace
    from rhtn.viz.replay import write_page

    out = Path(args.out) if args.out else Path(args.trace).with_suffix(".html")
    if out.resolve() == Path(args.trace).resolve():
        raise ConfigError(f"--out {out} would overwrite the trace itself")
    from rhtn.viz.timeline import is_timeline_trace, read_timeline, write_timeline

    if is_timeline_trace(args.trace):  # an online HDDL episode (rhtn act): no map
        records = read_timeline(args.trace)
        write_timeline(records, out)
        refusals = sum(len(r["events"]) for r in records if r["type"] == "decision")
        print(f"wrote {out} (a timeline: {refusals} D-discrepancy events)")
        return 0
    trace = load_trace(args.trace)
    write_page(trace, out)
    events = sum(len(record["events"]) for _, record in trace.decisions)
    print(
        f"wrote {out} ({trace.ticks[-1]['tick']} ticks, {events} D-discrepancy "
        f"event{'s' if events != 1 else ''})"
    )
    return 0
