"""``rhtn act``: run an R-HTN agent online on an HDDL problem, with directives and events.

    rhtn act domain.hddl problem.hddl --directives directives.hddl --events events.hddl
    rhtn act domain.hddl problem.hddl --directives d.hddl --agent nonadaptive --seed 3
    rhtn act domain.hddl problem.hddl --directives d.hddl --lookahead 2 --trace run.jsonl

It prints one sentence per decision that refused, repaired or abandoned, then the
measures (:data:`rhtn.hddl.online.MEASURES`). ``--json`` prints the measures as one JSON
object instead; ``--trace`` writes the JSON Lines trace (decisions, and the facts the
events changed each tick) that ``rhtn explain`` reads; ``--replay`` writes the episode's
timeline page (:mod:`rhtn.viz.timeline`).
"""

from __future__ import annotations

import argparse
import json
from typing import Any

from rhtn.errors import ConfigError, RhtnError
from rhtn.rebel.decision import ABANDONED, FAILED

HELP = "Run an agent online on an HDDL problem with directives and events; print its decisions."

SHOWN = (ABANDONED, FAILED)
"""Decision statuses printed even without a refusal: the ones that drop a task."""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Declare ``rhtn act``'s arguments; ``--agent`` takes the paper's variants."""
    from rhtn.worlds.variants import DEFAULT_VARIANT, PAPER_VARIANTS

    parser.add_argument("domain", metavar="DOMAIN", help="the HDDL domain file")
    parser.add_argument("problem", metavar="PROBLEM", help="the HDDL problem file")
    parser.add_argument("--directives", metavar="FILE", help="the directives file (the set D)")
    parser.add_argument("--events", metavar="FILE", help="the events file (how the world moves)")
    parser.add_argument("--agent", default=DEFAULT_VARIANT, choices=PAPER_VARIANTS,
                        help=f"the agent variant (default {DEFAULT_VARIANT})")
    parser.add_argument("--lookahead", type=int, default=1, metavar="N",
                        help="how many actions ahead the agent checks and repairs (default 1)")
    parser.add_argument("--seed", type=int, default=0, help="seeds the events (default 0)")
    parser.add_argument("--max-ticks", type=int, default=1000, metavar="N",
                        help="the most ticks the episode lasts (default 1000)")
    parser.add_argument("--trace", metavar="FILE", help="write the JSON Lines trace here")
    parser.add_argument("--replay", metavar="FILE.html",
                        help="write the timeline page (decisions and why, facts changed) here")
    parser.add_argument("--json", action="store_true", help="print the measures as JSON only")


def main(args: argparse.Namespace) -> int:
    """Load the world, run the episode, print the sentences and the measures."""
    from rhtn.hddl.online import MEASURES, OnlineEpisode
    from rhtn.hddl.world import load_world
    from rhtn.rebel.trace import TraceWriter
    from rhtn.worlds.variants import variant_named

    if args.lookahead < 1:
        raise ConfigError(f"--lookahead must be a whole number >= 1, not {args.lookahead}")
    if args.max_ticks < 1:
        raise ConfigError(f"--max-ticks must be a whole number >= 1, not {args.max_ticks}")
    if args.trace is not None and args.trace == args.replay:
        raise ConfigError(f"--trace and --replay name one file, {args.trace}")
    if args.seed < 0:
        raise ConfigError(f"--seed must be >= 0, not {args.seed}")
    world = load_world(args.domain, args.problem, args.directives, args.events)
    episode = OnlineEpisode(world, variant_named(args.agent).policy(), lookahead=args.lookahead,
                            seed=args.seed, max_ticks=args.max_ticks)
    fmt = world.domain.format_task
    writer = None
    if args.trace is not None:
        try:
            writer = TraceWriter(args.trace, fmt)
        except OSError as err:
            raise RhtnError(f"cannot write the trace {args.trace}: {err.strerror}") from None
    kept: list[dict[str, Any]] | None = [] if args.replay is not None else None

    def record(item: dict[str, Any]) -> None:
        item = world.named(item)
        if writer is not None:
            writer.write_record(item)
        if kept is not None:
            kept.append(json.loads(json.dumps(item, default=str)))

    try:
        record(episode.episode_record())
        for tick in episode.run():
            record(tick.to_dict() | {"measures": episode.measures()})
            for decision in tick.decisions:
                record(decision.to_dict(fmt))
                if not args.json and (decision.refused or decision.status in SHOWN):
                    print(f"tick {tick.tick}: {decision.sentence(fmt)}")
        measures = episode.measures()
        record({"type": "measures", **measures})
    finally:
        if writer is not None:
            writer.close()
    if kept is not None:
        from rhtn.viz.timeline import write_timeline

        write_timeline(kept, args.replay)
    if args.json:
        print(json.dumps(_result(args, world.name, measures)))
    else:
        print(_table(args, world.name, measures, MEASURES))
    return 0


def _result(args: argparse.Namespace, problem: str, measures: dict[str, int]) -> dict[str, Any]:
    return {"problem": problem, "agent": args.agent, "seed": args.seed,
            "lookahead": args.lookahead, **measures}


def _table(
    args: argparse.Namespace, problem: str, measures: dict[str, int],
    labels: tuple[tuple[str, str], ...],
) -> str:
    head = f"{problem}, {args.agent} agent, lookahead {args.lookahead}, seed {args.seed}"
    width = max(len(label) for _, label in labels)
    return "\n".join([head, *(f"  {label:<{width}}  {measures[key]:>5}"
                              for key, label in labels)])
