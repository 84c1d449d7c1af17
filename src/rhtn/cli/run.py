"""``rhtn run``: play one episode of a world (O-RESCHU, MONSTER, a plugin's) and print its measures.

    rhtn run oreschu --agent adaptive --p 0.2 --seed 7
    rhtn run monster --agent compliant --seed 3 --json --trace episode.jsonl
    rhtn run oreschu --ascii --set energy=50 --set zones=5
    rhtn run oreschu --agent adaptive-plan --lookahead 3 --wind 0.1 --gap 0
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from rhtn.cli.options import add_beyond_paper_options, beyond_paper_options
from rhtn.errors import ConfigError, RhtnError

HELP = "Play one episode of a world with an agent variant and print its measures."


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Declare ``rhtn run``'s arguments: the worlds and variants are the registries'."""
    from rhtn.worlds.patience import DEFAULT_PATIENCE
    from rhtn.worlds.registry import WORLDS
    from rhtn.worlds.variants import ADAPTIVE_WAIT, DEFAULT_VARIANT, VARIANTS

    parser.add_argument("world", choices=tuple(WORLDS), help="the task domain")
    parser.add_argument(
        "--agent", default=DEFAULT_VARIANT, choices=tuple(VARIANTS),
        help=f"the agent variant (default {DEFAULT_VARIANT})",
    )
    add_beyond_paper_options(parser)
    parser.add_argument(
        "--patience", type=int, default=None, metavar="TICKS",
        help=f"{ADAPTIVE_WAIT.name}: most ticks it waits beside a covered goal "
        f"(default {DEFAULT_PATIENCE})",
    )
    parser.add_argument(
        "--p", type=float, default=0.0,
        help="probability a hazard respawns at each tick (0-1; default 0)",
    )
    parser.add_argument(
        "--seed", type=int, default=0, help="the episode's seed (>= 0; default 0)"
    )
    parser.add_argument("--json", action="store_true", help="print the measures as one JSON object")
    parser.add_argument("--trace", metavar="FILE", help="write the JSON Lines decision trace here")
    parser.add_argument(
        "--ascii", action="store_true", help="draw the grid as text after every tick"
    )
    parser.add_argument("--replay", metavar="FILE", help="write the browser replay page here")
    parser.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="change a world setting, e.g. --set energy=50 or a reading of docs/worlds.md, "
        "--set step_order=vertical (repeatable; the readings: rhtn ablate --list)",
    )


def main(args: argparse.Namespace) -> int:
    """Run the episode; print the measures as a table or JSON."""
    from rhtn.rebel.trace import TraceWriter
    from rhtn.worlds.ascii import legend, render
    from rhtn.worlds.episode import Episode
    from rhtn.worlds.registry import settings_from_text

    if args.trace and args.replay and Path(args.trace).resolve() == Path(args.replay).resolve():
        raise ConfigError(f"--trace and --replay name the same file {args.trace}")
    settings = settings_from_text(args.world, args.set)
    if "p" in settings:
        raise ConfigError("--set p=...: give the respawn probability with --p")
    options = beyond_paper_options(args.world, args, settings)
    episode = Episode(
        args.world, args.agent, args.p, args.seed, patience=args.patience,
        record=args.replay is not None, **settings, **options,
    )

    def draw(world: Any) -> None:
        if world.tick == 0:
            print(legend(world), end="\n\n")
        print(render(world), end="\n\n", flush=True)

    on_tick = draw if args.ascii else None
    if args.trace is None:
        result = episode.run(on_tick)
    else:
        try:
            writer = TraceWriter(args.trace)
        except OSError as err:
            raise RhtnError(f"cannot write the trace {args.trace}: {err.strerror}") from None
        with writer:
            episode.trace = writer
            result = episode.run(on_tick)
    records = result.pop("records", None)
    if args.replay is not None:
        _write_replay(records or [], args.replay)
        # On stderr under --json, so that stdout stays one JSON object.
        print(f"wrote {args.replay}", file=sys.stderr if args.json else sys.stdout)
    if args.json:
        print(json.dumps(result))
    else:
        print(_table(result, episode, _options_text(args)))
    return 0


def _options_text(args: argparse.Namespace) -> str:
    """The options beyond the paper that were given, as the summary line shows them."""
    shown = []
    if args.lookahead != 1:
        shown.append(f"lookahead {args.lookahead}")
    if args.wind is not None:
        shown.append(f"wind {args.wind:g}")
    if args.gap is not None:
        shown.append(f"gap {args.gap}")
    if getattr(args, "energy_directive", False):
        shown.append("energy directive")
    return "".join(f", {part}" for part in shown)


def _write_replay(records: list[dict[str, Any]], path: str) -> None:
    try:
        from rhtn.viz.replay import write_replay
    except ImportError as err:
        raise RhtnError(f"--replay needs rhtn.viz.replay, which cannot be loaded: {err}") from None
    try:
        write_replay(records, path)
    except OSError as err:
        raise RhtnError(f"cannot write the replay page {path}: {err.strerror}") from None


def _table(result: dict[str, Any], episode: Any, options: str = "") -> str:
    """The measures as a small aligned table, with each measure's bound where it has one.

    ``options`` ends the summary line: the options beyond the paper that were given.
    """
    from rhtn.worlds.registry import world_named

    world = episode.world
    measures = world_named(world.name).measures
    bounds = {m.key: m.bound_of(world.config) for m in measures if m.bound is not None}
    head = (
        f"{result['domain']}, {result['agent']} agent, p {result['p']:g}, seed {result['seed']}"
        f"{options}"
    )
    keys = [k for k in result if k not in ("domain", "agent", "p", "seed")]
    width = max(len(k) for k in keys)
    lines = [head]
    for key in keys:
        bound = f" of {bounds[key]}" if key in bounds else ""
        lines.append(f"  {key:<{width}}  {result[key]:>4}{bound}")
    return "\n".join(lines)
