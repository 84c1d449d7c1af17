"""What each choice of the HDDL compiler buys: the search with one choice turned off at a time.

Run: ``.venv/bin/python benchmarks/bench_hddl_choices.py [--time-limit 10]
[--variants VARIANT ...] [PROBLEM ...]``
where a PROBLEM is ``Domain/problem-file`` under ``../shared/hddl/ipc-total-order`` (or
``$RHTN_HDDL_BENCHMARKS``); without PROBLEM it runs a fixed set of mid-sized problems.
Prints a Markdown table: per problem and variant, the search's seconds and expansions
(``timeout`` when the limit ran out). The variants are :func:`rhtn.hddl.compiler.
compile_problem`'s switches and :func:`rhtn.hddl.problem.build`'s (``goal_order``,
``dead_subtasks``); each problem is read once and compiled once per variant.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

from rhtn.errors import BudgetExceeded
from rhtn.hddl import load
from rhtn.htn.planner import decompose

VARIANTS: dict[str, dict[str, bool]] = {
    "all on": {},
    "no dejavu": {"dejavu": False},
    "no memo": {"memo": False},
    "no failure memo": {"failure_memo": False},
    "no first-action match": {"first_action": False},
    "no static subtask checks": {"static_subtasks": False},
    "no pullup": {"pullup": False},
    "no static predicates": {"static_predicates": False},
    "no static index": {"index_static": False},
    "no goal order": {"goal_order": False},
    "no dead subtasks": {"dead_subtasks": False},
}

DEFAULT_PROBLEMS = (
    "Childsnack/p15.hddl",
    "Transport/pfile10.hddl",
    "Satellite-GTOHP/p10.hddl",
    "Rover-GTOHP/p20.hddl",
    "Depots/p10.hddl",
    "Barman-BDI/pfile10.hddl",
    "Hiking/p05.hddl",
)


def root() -> Path:
    """The benchmark folder: ``$RHTN_HDDL_BENCHMARKS`` or ``../shared/...`` by the repo."""
    env = os.environ.get("RHTN_HDDL_BENCHMARKS")
    if env:
        return Path(env)
    return Path(__file__).resolve().parents[1].parent / "shared" / "hddl" / "ipc-total-order"


def domain_file(problem: Path) -> Path:
    """The problem's domain: ``domain.hddl`` beside it, or ``NAME-domain.hddl``."""
    shared = problem.with_name("domain.hddl")
    return shared if shared.exists() else problem.with_name(f"{problem.stem}-domain.hddl")


def measure(problem: Path, options: dict[str, bool], limit: float) -> str:
    """``seconds / expansions`` of one search, or ``timeout``."""
    compiled = load(domain_file(problem), problem, **options)
    started = time.perf_counter()
    try:
        found = decompose(compiled.domain, compiled.state, compiled.tasks, time_limit=limit)
    except BudgetExceeded as err:
        return f"timeout ({err.expansions:,} exp.)"
    seconds = time.perf_counter() - started
    if found is None:
        return f"no plan, {seconds:.2f} s"
    return f"{seconds:.3f} s, {found.expansions:,} exp."


def main() -> None:
    """Print the table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("problems", nargs="*", default=list(DEFAULT_PROBLEMS))
    parser.add_argument("--time-limit", type=float, default=10.0)
    parser.add_argument("--variants", nargs="+", choices=list(VARIANTS), metavar="VARIANT",
                        default=list(VARIANTS), help="only these columns (default: all)")
    args = parser.parse_args()
    variants = {name: VARIANTS[name] for name in args.variants}
    folder = root()
    if not folder.is_dir():
        sys.exit(f"no IPC benchmarks at {folder} (set RHTN_HDDL_BENCHMARKS)")
    print("| problem | " + " | ".join(variants) + " |")
    print("| --- |" + " --- |" * len(variants))
    for name in args.problems:
        cells = [measure(folder / name, options, args.time_limit) for options in
                 variants.values()]
        print(f"| {name} | " + " | ".join(cells) + " |", flush=True)


if __name__ == "__main__":
    main()
