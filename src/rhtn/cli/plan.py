"""``rhtn plan DOMAIN PROBLEM``: solve an HDDL problem, print the plan in the IPC 2020 format.

    rhtn plan domain.hddl p01.hddl                       # the plan on stdout
    rhtn plan domain.hddl p01.hddl --out p01.plan        # ... or in a file
    rhtn plan domain.hddl p01.hddl --time-limit 10 --json

Exit status: 0 with a plan, 1 when the search space is exhausted (no plan), 3 when the
time limit runs out, 2 on bad input (one line on stderr). A search that takes over a
second says so on stderr while it runs. ``--json`` prints one JSON object instead:
``status``, ``actions``, ``plan`` (the IPC text), ``expansions``, ``load_seconds``,
``search_seconds``.
"""

from __future__ import annotations

import argparse
import json
import sys
import threading
import time
from pathlib import Path
from typing import Any

from rhtn.errors import ConfigError

HELP = "Solve an HDDL problem and print the plan in the IPC 2020 format (exit 0 solved)."

EXIT_SOLVED = 0
EXIT_NO_PLAN = 1
EXIT_TIMEOUT = 3

_PROGRESS_AFTER = 1.0
_PROGRESS_EVERY = 5.0


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Declare ``rhtn plan``'s arguments."""
    parser.add_argument("domain", metavar="DOMAIN", help="the HDDL domain file")
    parser.add_argument("problem", metavar="PROBLEM", help="the HDDL problem file")
    parser.add_argument("--time-limit", type=float, default=None, metavar="S",
                        help="give up after S seconds, reading included (exit 3)")
    parser.add_argument("--out", metavar="FILE", default=None,
                        help="write the plan to FILE instead of stdout")
    parser.add_argument("--json", action="store_true",
                        help="print one JSON object (status, actions, plan, timings)")
    parser.add_argument("--no-dejavu", action="store_true",
                        help="do not prune a recursive task met again in the same state")
    parser.add_argument("--no-failure-memo", action="store_true",
                        help="do not remember where a recursive task's search failed")


def main(args: argparse.Namespace) -> int:
    """Plan, print or write the result, and return the exit status."""
    from rhtn.hddl.plan_writer import plan_text
    from rhtn.hddl.problem import load
    from rhtn.hddl.search import SOLVED, TIMEOUT, UNSOLVABLE, solve

    limit = args.time_limit
    if limit is not None and not limit > 0:
        raise ConfigError(f"--time-limit must be a positive number of seconds, not {limit}")
    started = time.perf_counter()
    problem = load(args.domain, args.problem, dejavu=not args.no_dejavu,
                   failure_memo=not args.no_failure_memo)
    load_seconds = time.perf_counter() - started
    remaining = None if limit is None else max(limit - load_seconds, 1e-3)
    with _Progress(started):
        outcome = solve(problem, time_limit=remaining)
    text = plan_text(problem, outcome.decomposition) if outcome.decomposition else ""
    if outcome.status == SOLVED and args.out is not None:
        _write(Path(args.out), text)
    if args.json:
        plan = outcome.decomposition.plan if outcome.decomposition else []
        report: dict[str, Any] = {
            "status": outcome.status,
            "actions": [problem.name_task(a) for a in plan],
            "plan": text,
            "expansions": outcome.expansions,
            "load_seconds": round(load_seconds, 4),
            "search_seconds": round(outcome.seconds, 4),
        }
        print(json.dumps(report))
    elif outcome.status == SOLVED:
        if args.out is None:
            sys.stdout.write(text)
        else:
            actions = len(outcome.decomposition.plan) if outcome.decomposition else 0
            print(f"solved: {actions} actions in {outcome.seconds:.2f} s, written to {args.out}")
    elif outcome.status == UNSOLVABLE:
        print(f"no plan: the search space is exhausted after {outcome.seconds:.2f} s",
              file=sys.stderr)
    else:
        print(f"no plan within the time limit of {limit} s "
              f"({outcome.expansions} expansions)", file=sys.stderr)
    if outcome.status == SOLVED:
        return EXIT_SOLVED
    return EXIT_TIMEOUT if outcome.status == TIMEOUT else EXIT_NO_PLAN


def _write(path: Path, text: str) -> None:
    """Write the plan whole or not at all: a temporary file renamed into place."""
    tmp = path.with_name(path.name + ".tmp")
    try:
        tmp.write_text(text, encoding="utf-8")
        tmp.replace(path)
    except OSError as err:
        raise ConfigError(f"cannot write the plan to {path}: {err.strerror or err}") from None


class _Progress:
    """Prints a progress line on stderr once a search has run a second, then every 5 s."""

    def __init__(self, started: float) -> None:
        self.started = started
        self.done = threading.Event()
        self.thread = threading.Thread(target=self._run, daemon=True)

    def __enter__(self) -> _Progress:
        self.thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self.done.set()
        self.thread.join()

    def _run(self) -> None:
        wait = _PROGRESS_AFTER
        while not self.done.wait(wait):
            elapsed = time.perf_counter() - self.started
            print(f"rhtn plan: searching, {elapsed:.0f} s so far", file=sys.stderr, flush=True)
            wait = _PROGRESS_EVERY
