"""``rhtn render``: draw one tick of an episode as a PNG, or the whole episode as a GIF.

    rhtn render oreschu --agent adaptive --p 0.2 --seed 7 --tick 4 --out map.png
    rhtn render monster --seed 3 --gif episode.gif
    rhtn render oreschu --set width=12 --set height=12 --set zones=4 --out small.png
    rhtn render --from-trace episode.jsonl --tick 0 --out start.png

The pictures are drawn as the paper's Figures 1 and 2: the grid, the red zones (or
monsters), the start cell labelled with the agents on it ("5s"), each destination (or
gold cell) in its own colour, each agent with its id and the path it has taken so far.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING

from rhtn.errors import ConfigError

if TYPE_CHECKING:
    from rhtn.viz.records import EpisodeTrace

HELP = "Draw an episode: one tick as a PNG (--out), the whole episode as a GIF (--gif)."


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Declare ``rhtn render``'s arguments: the worlds and variants are the registries'."""
    from rhtn.worlds.registry import WORLDS
    from rhtn.worlds.variants import DEFAULT_VARIANT, VARIANTS

    parser.add_argument(
        "world", nargs="?", metavar="WORLD",
        help=f"{' or '.join(WORLDS)} (or use --from-trace)",
    )
    parser.add_argument(
        "--agent", default=DEFAULT_VARIANT,
        help=f"{', '.join(VARIANTS)} (default {DEFAULT_VARIANT})",
    )
    parser.add_argument("--p", type=float, default=0.0, help="hazard respawn probability")
    parser.add_argument("--seed", type=int, default=0, help="the episode's seed")
    parser.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="change a world setting, as rhtn run does, e.g. --set energy=50 (repeatable)",
    )
    parser.add_argument(
        "--from-trace",
        metavar="TRACE",
        help="draw the episode of a JSON Lines trace file instead of playing one",
    )
    parser.add_argument(
        "--tick", type=int, default=None, help="the tick --out draws (default: the last one)"
    )
    parser.add_argument("--out", metavar="FILE.png", help="write the tick as a PNG here")
    parser.add_argument("--gif", metavar="FILE.gif", help="write the whole episode as a GIF here")
    parser.add_argument("--cell-px", type=int, default=24, help="pixels per cell (default 24)")
    parser.add_argument(
        "--frame-ms", type=int, default=250, help="milliseconds per GIF frame (default 250)"
    )


def main(args: argparse.Namespace) -> int:
    """Play (or read) the episode, then write the requested pictures."""
    from rhtn.limits import check_image_size
    from rhtn.viz.images import resolve_tick, write_gif, write_png

    if not args.out and not args.gif:
        raise ConfigError("nothing to write: give --out FILE.png, --gif FILE.gif or both")
    if args.cell_px < 8:
        raise ConfigError(f"--cell-px must be at least 8, got {args.cell_px}")
    if args.out and args.gif and _same_file(args.out, args.gif):
        raise ConfigError(f"--out and --gif name the same file {args.out}")
    if args.from_trace and any(
        _same_file(args.from_trace, out) for out in (args.out, args.gif) if out
    ):
        raise ConfigError(f"the picture would overwrite the trace {args.from_trace}")
    trace = _episode(args)
    width, height = trace.episode["width"], trace.episode["height"]
    check_image_size(width, height, args.cell_px, frames=len(trace.ticks) if args.gif else 1)
    if args.out:
        index = resolve_tick(trace, args.tick)
        path = write_png(trace, args.out, tick=trace.ticks[index]["tick"], cell_px=args.cell_px)
        print(f"wrote {path} (tick {trace.ticks[index]['tick']} of {trace.ticks[-1]['tick']})")
    elif args.tick is not None:
        raise ConfigError("--tick chooses the tick of --out; a GIF shows every tick")
    if args.gif:
        path = write_gif(trace, args.gif, cell_px=args.cell_px, frame_ms=args.frame_ms)
        print(f"wrote {path} ({len(trace.ticks)} frames)")
    return 0


def _same_file(a: str, b: str) -> bool:
    return Path(a).resolve() == Path(b).resolve()


def _episode(args: argparse.Namespace) -> EpisodeTrace:
    """The episode to draw: read from --from-trace, or played with ``run_episode``."""
    from rhtn.viz.records import check_records, load_trace

    if args.from_trace:
        if args.world:
            raise ConfigError("give a WORLD to play or --from-trace to read, not both")
        if args.set:
            raise ConfigError("--set changes a world to play; a recorded trace is drawn as it is")
        return load_trace(args.from_trace)
    if not args.world:
        from rhtn.worlds.registry import WORLDS

        raise ConfigError(
            f"give a WORLD to play ({' or '.join(WORLDS)}) or --from-trace TRACE"
        )
    from rhtn.limits import check_image_size
    from rhtn.worlds import run_episode
    from rhtn.worlds.registry import make_config, settings_from_text

    settings = settings_from_text(args.world, args.set)  # the parser rhtn run uses
    if "p" in settings:
        raise ConfigError("--set p=...: give the respawn probability with --p")
    config = make_config(args.world, **settings)
    check_image_size(config.width, config.height, args.cell_px)  # before playing it
    result = run_episode(
        args.world, agent=args.agent, p=args.p, seed=args.seed, record=True, **settings
    )
    return check_records(result["records"], source=f"the {args.world} episode")
