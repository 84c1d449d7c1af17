"""``rhtn reproduce``: the paper's whole experiment, then its figures and the report."""

from __future__ import annotations

import argparse

from rhtn.cli.sweep import add_backend_arguments, describe

HELP = (
    "run the paper's experiment (both worlds, 3 agents, 11 p, 100 episodes: 6,600 "
    "episodes), then draw the figures and write DIR/REPORT.md"
)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The options of ``rhtn reproduce``."""
    parser.add_argument(
        "--out", default="results", metavar="DIR", help="results directory (default results)"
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
    print(describe_report(write_report(args.out)))
    return 0
