"""``rhtn reproduce``: the paper's whole experiment on R replicate seed sets, then its
figures and the report."""

from __future__ import annotations

import argparse

from rhtn.cli.sweep import (
    add_backend_arguments,
    add_set_argument,
    backend_options,
    describe,
    set_overrides,
)

HELP = (
    "Run the paper's experiment (both worlds, 3 agents, 11 p, 100 episodes: 6,600 "
    "episodes) on R replicate seed sets (default 5), then draw the figures and write "
    "DIR/REPORT.md with each claim's 'holds in k of R'; --extended adds the variants and "
    "options beyond the paper."
)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The options of ``rhtn reproduce``."""
    from rhtn.lab.extended import ARMS
    from rhtn.lab.replicates import DEFAULT_REPLICATES
    from rhtn.worlds.variants import EXTENDED

    beyond = ", ".join([*EXTENDED, *(arm.title for arm in ARMS if arm.overrides())])
    parser.add_argument(
        "--out", default="results", metavar="DIR", help="results directory (default results)"
    )
    parser.add_argument(
        "--replicates",
        type=int,
        default=DEFAULT_REPLICATES,
        metavar="R",
        help=f"independent seed sets to test every claim on (default {DEFAULT_REPLICATES}); "
        "replicate r uses base seed --seed + r and is stored in DIR/replicates/replicate-r "
        "(replicate 0 in DIR itself, which the figures show); a claim is reproduced when "
        "it holds in at least four fifths of them, rounded up (4 of 5)",
    )
    parser.add_argument(
        "--extended",
        action="store_true",
        help=f"also run every variant and option beyond the paper ({beyond}) on the "
        "paper's grid into DIR/extended, time their decisions, and add a 'Beyond the "
        "paper' section to the report",
    )
    add_set_argument(parser)
    add_backend_arguments(parser)


def main(args: argparse.Namespace) -> int:
    """Sweep the paper's grid on every replicate (resuming what is stored), then report."""
    from rhtn.cli.report import describe_report
    from rhtn.extras import require
    from rhtn.lab.grid import paper_grid
    from rhtn.lab.replicates import check_replicates, run_replicates
    from rhtn.lab.report import write_report
    from rhtn.worlds.registry import PAPER_WORLDS

    # Before any episode: the figures come last, and a sweep of hours should not end in this.
    require("plot", "rhtn reproduce (its figures)")
    if args.backend == "ray":
        require("ray", "--backend ray")
    replicates = check_replicates(args.replicates)
    overrides = set_overrides(PAPER_WORLDS, args.set)

    def done(r: int, result: object) -> None:
        print(f"replicate {r} (base seed {args.seed + r}): {describe(result)}", flush=True)

    run_replicates(
        paper_grid,
        args.out,
        replicates,
        base_seed=args.seed,
        on_done=done,
        **backend_options(args),
        overrides=overrides,
    )
    if args.extended:
        from rhtn.lab.extended import ARMS, run_extended, time_decisions

        extended = run_extended(
            args.out,
            args.seed,
            **backend_options(args),
        )
        for arm, finished in zip(ARMS, extended, strict=True):
            print(f"{arm.label}: {describe(finished)}")
        print(f"decision times (a separate serial pass): {time_decisions(args.out, args.seed)}")
    files = write_report(args.out, replicates=replicates)
    print(describe_report(files))
    print(files.headline())
    return 0
