"""``rhtn ablate``: the paper's grid once per reading of docs/worlds.md, claims per replicate.

    rhtn ablate                       # both worlds, 5 replicates, into results/ablation
    rhtn ablate --world oreschu --replicates 3 --out abl
    rhtn ablate --list                # every reading, its values and what the paper says
"""

from __future__ import annotations

import argparse

from rhtn.cli.sweep import add_backend_arguments, backend_options, describe

HELP = (
    "Rerun the paper's grid once per value of every reading of docs/worlds.md (one "
    "setting changed from the defaults at a time), plus semantics v1's values together and "
    "semantics v2's defaults, each on R replicate seed sets; write DIR/ABLATION.md, "
    "DIR/ablation.csv and DIR/ablation.png."
)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The options of ``rhtn ablate``."""
    from rhtn.lab.replicates import DEFAULT_REPLICATES
    from rhtn.worlds.registry import WORLDS

    parser.add_argument(
        "--world", default="all",
        help=f"{', '.join(WORLDS)}, a comma-separated list, or all (default)",
    )
    parser.add_argument(
        "--replicates", type=int, default=DEFAULT_REPLICATES, metavar="R",
        help=f"replicate seed sets per arm (default {DEFAULT_REPLICATES}); replicate r uses "
        "base seed --seed + r",
    )
    parser.add_argument(
        "--out", default="results/ablation", metavar="DIR",
        help="the ablation directory, one results folder per arm (default results/ablation, "
        "which rhtn report results links to)",
    )
    parser.add_argument(
        "--list", action="store_true",
        help="print every reading (its setting in each world, values with the default first, "
        "what it does and what the paper says) and exit",
    )
    add_backend_arguments(parser)


def list_readings() -> str:
    """Every reading of docs/worlds.md as text, for ``--list``."""
    from rhtn.worlds.readings import READINGS

    def text(value: object) -> str:
        return ("true" if value else "false") if isinstance(value, bool) else str(value)

    lines = []
    for reading in READINGS:
        where = ", ".join(f"{world}: {name}" for world, name in reading.worlds.items())
        values = ", ".join(text(v) for v in reading.values)
        lines += [
            f"{reading.name} ({where})",
            f"  values: {values} (default first: semantics v2's)",
            f"  {reading.help}",
            f"  the paper: {reading.text}",
        ]
    return "\n".join(lines)


def main(args: argparse.Namespace) -> int:
    """Run every arm on every replicate (resuming what is stored), then write the ablation."""
    if args.list:
        print(list_readings())
        return 0
    from rhtn.lab.ablation import run_ablation, write_ablation
    from rhtn.lab.grid import parse_worlds
    from rhtn.lab.replicates import check_replicates

    worlds = parse_worlds(args.world)
    replicates = check_replicates(args.replicates)

    def done(arm: object, r: int, result: object) -> None:
        print(f"{getattr(arm, 'name', arm)}, replicate {r}: {describe(result)}", flush=True)

    run_ablation(
        args.out,
        worlds=worlds,
        replicates=replicates,
        base_seed=args.seed,
        on_done=done,
        **backend_options(args),
    )
    command = f"rhtn ablate --world {','.join(worlds)} --replicates {replicates}"
    report, table, figure, results = write_ablation(args.out, replicates, worlds, command)
    done_arms = {r.arm.name for r in results}
    print(f"{report}\n{table}\n{figure}")
    for result in results:
        print(f"{result.arm.name}: {result.reproduced} of {result.tested} claims reproduced")
    from rhtn.lab.ablation import ablation_arms

    for arm in ablation_arms(worlds):
        if arm.name not in done_arms:
            print(f"{arm.name}: not run")
    return 0
