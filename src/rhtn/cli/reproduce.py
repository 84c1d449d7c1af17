"""``rhtn reproduce``: the paper's whole experiment, then its figures and the report."""

from __future__ import annotations

import argparse

from rhtn.cli.sweep import add_backend_arguments, describe

HELP = (
    "Run the paper's experiment (both worlds, 3 agents, 11 p, 100 episodes: 6,600 "
    "episodes), then draw the figures and write DIR/REPORT.md; --extended adds the "
    "variants and options beyond the paper."
)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The options of ``rhtn reproduce``."""
    parser.add_argument(
        "--out", default="results", metavar="DIR", help="results directory (default results)"
    )
    parser.add_argument(
        "--extended",
        action="store_true",
        help="also run every variant beyond the paper (adaptive-plan, adaptive-wait, "
        "lookahead 3, wind 0.1) on the paper's grid into DIR/extended, time their "
        "decisions, and add a 'Beyond the paper' section to the report",
    )
    add_backend_arguments(parser)


def main(args: argparse.Namespace) -> int:
    """Sweep the paper's grid (resuming what is stored), then report; returns 0."""
    from rhtn.cli.report import describe_report
    from rhtn.lab.grid import paper_grid
    from rhtn.lab.report import write_report
    from rhtn.lab.sweep import run_sweep

    result = run_sweep(
        paper_grid(args.seed),
        args.out,
        backend=args.backend,
        workers=args.workers,
        ray_address=args.ray_address,
        chunk=args.chunk,
    )
    print(describe(result))
    if args.extended:
        from rhtn.lab.extended import ARMS, run_extended, time_decisions

        extended = run_extended(
            args.out,
            args.seed,
            backend=args.backend,
            workers=args.workers,
            ray_address=args.ray_address,
            chunk=args.chunk,
        )
        for arm, done in zip(ARMS, extended, strict=True):
            print(f"{arm.label}: {describe(done)}")
        print(f"decision times (a separate serial pass): {time_decisions(args.out, args.seed)}")
    print(describe_report(write_report(args.out)))
    return 0
