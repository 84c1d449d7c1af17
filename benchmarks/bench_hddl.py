"""rhtn on the IPC total-order HTN benchmarks: every problem, a hard time limit, plans verified.

Every problem of ``../shared/hddl/ipc-total-order`` (or ``$RHTN_HDDL_BENCHMARKS``), domain
by domain, smallest problem file first, is planned by ``rhtn plan --json`` in its own
subprocess: the planner is given the time limit (its own clock: reading and search, as
``rhtn plan --time-limit`` counts it) and is killed 5 s after it. A problem is solved
when ``rhtn plan`` exits 0 with a plan; the table also counts the plans that came within
the limit by the wall clock from the start of the subprocess (Python's start included),
which on a loaded machine is the stricter figure. Every plan is then checked by ``rhtn
verify`` (untimed). One CSV row a problem (domain, problem, size, status, seconds (wall),
plan_length, verified, the planner's own load_seconds, search_seconds and expansions,
note) is written as soon as the problem is done, so an interrupted run keeps what it
measured; the per-domain table (problems, solved, solved within the limit by the wall
clock, median and max wall time of the solved ones, verified, HyperTensioN's solved
count from issue 11) is printed at the end as Markdown.

    .venv/bin/python benchmarks/bench_hddl.py --jobs 2 --time-limit 10 --out hddl.csv
    .venv/bin/python benchmarks/bench_hddl.py --domains Rover-GTOHP Transport
    .venv/bin/python benchmarks/bench_hddl.py --summarize hddl.csv   # the table again

Statuses: ``solved`` (a plan, exit 0), ``failed`` (search space exhausted, exit 1),
``timeout`` (exit 3, or killed), ``error`` (anything else: bad input, a
crash with a traceback; the note keeps the last line of stderr), ``skipped`` (not run:
``--give-up-after`` gave the domain up). ``--give-up-after N`` stops a domain after N
consecutive timeouts, on the grounds that the larger problems after them would time out
too; it is off by default, and the table says when it was used and how many problems it
skipped.
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ThreadPoolExecutor, wait
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from rhtn.hddl.plan_reader import PlanFormatError, read_plan
from rhtn.hddl.suite import (
    HYPERTENSION_SOLVED,
    BenchmarkProblem,
    default_root,
    domains,
    problems,
)

REPO = Path(__file__).resolve().parent.parent

STATUSES = ("solved", "failed", "timeout", "error", "skipped")
PLAN_EXIT = {0: "solved", 1: "failed", 3: "timeout"}
CSV_FIELDS = (
    "domain",
    "problem",
    "size",
    "status",
    "seconds",
    "plan_length",
    "verified",
    "load_seconds",
    "search_seconds",
    "expansions",
    "note",
)
TRACEBACK = "Traceback (most recent call last)"
KILL_GRACE = 5.0  # seconds past the limit before the planner is killed (a loaded start)
VERIFY_TIMEOUT = 300.0  # seconds; verification is not timed, only bounded


@dataclass(frozen=True)
class Outcome:
    """What happened to one problem: one CSV row."""

    domain: str
    problem: str
    size: int
    status: str
    seconds: float | None = None
    plan_length: int | None = None
    verified: str = ""  # "yes", "no" or "" (no plan to verify)
    load_seconds: float | None = None  # the planner's own figures (rhtn plan --json)
    search_seconds: float | None = None
    expansions: int | None = None
    note: str = ""

    def row(self) -> dict[str, str]:
        """The CSV row."""
        return {
            "domain": self.domain,
            "problem": self.problem,
            "size": str(self.size),
            "status": self.status,
            "seconds": "" if self.seconds is None else f"{self.seconds:.3f}",
            "plan_length": "" if self.plan_length is None else str(self.plan_length),
            "verified": self.verified,
            "load_seconds": _text(self.load_seconds),
            "search_seconds": _text(self.search_seconds),
            "expansions": _text(self.expansions),
            "note": self.note,
        }

    @classmethod
    def from_row(cls, row: dict[str, str]) -> Outcome:
        """An outcome read back from a CSV row."""
        return cls(
            domain=row["domain"],
            problem=row["problem"],
            size=int(row["size"]),
            status=row["status"],
            seconds=float(row["seconds"]) if row["seconds"] else None,
            plan_length=int(row["plan_length"]) if row["plan_length"] else None,
            verified=row["verified"],
            load_seconds=_number(row.get("load_seconds"), float),
            search_seconds=_number(row.get("search_seconds"), float),
            expansions=_number(row.get("expansions"), int),
            note=row.get("note", ""),
        )


def _text(value: float | None) -> str:
    """A CSV cell: empty for ``None``."""
    return "" if value is None else str(value)


def _number(cell: str | None, kind: Callable[[str], Any]) -> Any:
    """A CSV cell read back: ``None`` when empty."""
    return kind(cell) if cell else None


def rhtn_command(*args: str) -> list[str]:
    """The command line running ``rhtn ARGS`` on this checkout's code."""
    return [sys.executable, "-m", "rhtn", *args]


def child_environment() -> dict[str, str]:
    """The environment of the subprocesses: this checkout's ``src`` first on the path."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(
        part for part in (str(REPO / "src"), env.get("PYTHONPATH", "")) if part
    )
    return env


def last_line(text: str) -> str:
    """The last non-blank line of ``text`` (where a CLI puts its one-line error)."""
    lines = [line.strip() for line in text.splitlines() if line.strip()]
    return lines[-1][:300] if lines else ""


def run_problem(problem: BenchmarkProblem, time_limit: float, workdir: Path) -> Outcome:
    """Plan ``problem`` in a subprocess, then verify the plan.

    The planner gets the limit itself (``--time-limit``: its own clock, reading included,
    Python's start not) and stops on its own, reporting its expansions; it is killed
    ``KILL_GRACE`` seconds after the limit, wall clock from the start of the subprocess.
    The outcome keeps the wall-clock seconds too, so the table can count the plans that
    came within the limit counting Python's start.
    """
    plan_path = workdir / f"{problem.domain}--{problem.name}.plan"
    files = (str(problem.domain_path), str(problem.problem_path))
    command = rhtn_command("plan", *files, "--time-limit", str(time_limit), "--out", str(plan_path))
    command.append("--json")
    base = Outcome(problem.domain, problem.name, problem.size, status="")
    start = time.perf_counter()
    try:
        done = subprocess.run(
            command,
            capture_output=True,
            text=True,
            timeout=time_limit + KILL_GRACE,
            env=child_environment(),
            check=False,
        )
    except subprocess.TimeoutExpired:
        return replace(base, status="timeout", seconds=time.perf_counter() - start, note="killed")
    seconds = time.perf_counter() - start
    report = _json_report(done.stdout)
    base = replace(
        base,
        load_seconds=report.get("load_seconds"),
        search_seconds=report.get("search_seconds"),
        expansions=report.get("expansions"),
    )
    status = PLAN_EXIT.get(done.returncode, "error")
    if TRACEBACK in done.stderr:
        status = "error"  # an uncaught exception also exits 1: it is not "no plan"
    note = "" if status == "solved" else last_line(done.stderr)
    if status == "solved" and not plan_path.exists():
        status, note = "error", "exit 0 but no plan was written"
    if status != "solved":
        plan_path.unlink(missing_ok=True)
        return replace(base, status=status, seconds=seconds, note=note)
    verified, length, note = verify_plan(problem, plan_path)
    plan_path.unlink(missing_ok=True)
    return replace(
        base, status=status, seconds=seconds, plan_length=length, verified=verified, note=note
    )


def _json_report(stdout: str) -> dict[str, Any]:
    """``rhtn plan --json``'s figures (load and search seconds, expansions), if it printed them."""
    for line in reversed(stdout.splitlines()):
        if line.startswith("{"):
            try:
                report = json.loads(line)
            except ValueError:
                return {}
            return report if isinstance(report, dict) else {}
    return {}


def verify_plan(problem: BenchmarkProblem, plan_path: Path) -> tuple[str, int | None, str]:
    """``rhtn verify`` on the plan: (``"yes"``/``"no"``, plan length, the verdict if not valid)."""
    try:
        length: int | None = len(read_plan(plan_path).actions)
    except PlanFormatError:
        length = None  # rhtn verify says why, below
    command = rhtn_command(
        "verify", str(problem.domain_path), str(problem.problem_path), str(plan_path)
    )
    try:
        done = subprocess.run(
            command,
            capture_output=True,
            text=True,
            timeout=VERIFY_TIMEOUT,
            env=child_environment(),
            check=False,
        )
    except subprocess.TimeoutExpired:
        return "no", length, f"rhtn verify took over {VERIFY_TIMEOUT:.0f} s"
    if done.returncode == 0:
        return "yes", length, ""
    return "no", length, last_line(done.stderr) or last_line(done.stdout)


class Run:
    """One benchmark run: schedules the problems, writes the CSV, reports progress.

    Problems run domain by domain in increasing size, ``jobs`` at a time; with
    ``give_up_after`` a domain stops after that many consecutive timeouts and its
    remaining problems are recorded as ``skipped``.
    """

    def __init__(
        self,
        selected: Sequence[BenchmarkProblem],
        *,
        time_limit: float,
        jobs: int,
        give_up_after: int | None,
        out: Path | None,
    ) -> None:
        self.selected = list(selected)
        self.time_limit = time_limit
        self.jobs = jobs
        self.give_up_after = give_up_after
        self.out = out
        self.outcomes: list[Outcome] = []
        self.streak: dict[str, int] = {}
        self.given_up: set[str] = set()
        self.lock = threading.Lock()

    def execute(self) -> list[Outcome]:
        """Run every selected problem (or skip it); returns the outcomes in completion order."""
        writer_file = self.out.open("w", newline="", encoding="utf-8") if self.out else None
        try:
            writer = csv.DictWriter(writer_file, CSV_FIELDS) if writer_file else None
            if writer:
                writer.writeheader()
                writer_file.flush()  # type: ignore[union-attr]
            with (
                tempfile.TemporaryDirectory(prefix="bench_hddl-") as work,
                ThreadPoolExecutor(self.jobs) as pool,
            ):
                running: set[Future[Outcome]] = set()
                for problem in self.selected:
                    while len(running) >= self.jobs:
                        running = self._collect(running, writer, writer_file)
                    if problem.domain in self.given_up:
                        skipped = Outcome(problem.domain, problem.name, problem.size, "skipped")
                        self._record(skipped, writer, writer_file)
                        continue
                    running.add(pool.submit(run_problem, problem, self.time_limit, Path(work)))
                while running:
                    running = self._collect(running, writer, writer_file)
        finally:
            if writer_file:
                writer_file.close()
        return self.outcomes

    def _collect(
        self, running: set[Future[Outcome]], writer: csv.DictWriter[str] | None, file: object
    ) -> set[Future[Outcome]]:
        """Wait for at least one running problem, record it; returns those still running."""
        finished, still = wait(running, return_when=FIRST_COMPLETED)
        for future in finished:
            self._record(future.result(), writer, file)
        return set(still)

    def _record(self, outcome: Outcome, writer: csv.DictWriter[str] | None, file: object) -> None:
        """Keep the outcome, write its row at once, update the domain's timeout streak."""
        self.outcomes.append(outcome)
        if writer:
            writer.writerow(outcome.row())
            file.flush()  # type: ignore[attr-defined]
        if outcome.status != "skipped":
            streak = self.streak.get(outcome.domain, 0) + 1 if outcome.status == "timeout" else 0
            self.streak[outcome.domain] = streak
            if self.give_up_after is not None and streak >= self.give_up_after:
                if outcome.domain not in self.given_up:
                    print(
                        f"giving up {outcome.domain} after {streak} consecutive timeouts",
                        file=sys.stderr,
                    )
                self.given_up.add(outcome.domain)
        self._progress(outcome)

    def _progress(self, outcome: Outcome) -> None:
        """One line on stderr for a finished problem."""
        count = len(self.outcomes)
        total = len(self.selected)
        text = f"[{count:>{len(str(total))}}/{total}] {outcome.domain} {outcome.problem}: "
        text += outcome.status
        if outcome.seconds is not None:
            text += f" in {outcome.seconds:.2f} s"
        if outcome.status == "solved":
            text += f", {outcome.plan_length} actions, verified {outcome.verified}"
        if outcome.note:
            text += f" ({outcome.note})"
        print(text, file=sys.stderr, flush=True)


def table(
    outcomes: Iterable[Outcome],
    all_domains: Sequence[str],
    give_up_after: int | None,
    time_limit: float,
    sizes: dict[str, int] | None = None,
) -> str:
    """The per-domain Markdown table: problems, solved, median/max time, verified, HyperTensioN.

    "solved" counts ``rhtn plan``'s own verdict within the limit; "wall <= limit" those
    of them whose subprocess, Python's start included, took no longer than the limit.
    ``sizes`` (domain -> its number of problems) counts the problems a run never reached
    as not run.
    """
    by_domain: dict[str, list[Outcome]] = {domain: [] for domain in all_domains}
    for outcome in outcomes:
        by_domain.setdefault(outcome.domain, []).append(outcome)
    header = (
        f"| domain | problems | solved | wall <= {time_limit:g} s | median s | max s | verified "
        "| HyperTensioN | not run |\n"
        "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"
    )
    lines = [header]
    totals = [0, 0, 0, 0, 0, 0]
    for domain, rows in by_domain.items():
        solved = [row for row in rows if row.status == "solved"]
        times = [row.seconds for row in solved if row.seconds is not None]
        verified = sum(row.verified == "yes" for row in solved)
        in_time = sum(t <= time_limit for t in times)
        # A problem of the folder with no row was never reached (a run stopped short).
        total = max(len(rows), (sizes or {}).get(domain, 0))
        not_run = sum(row.status == "skipped" for row in rows) + total - len(rows)
        reference = HYPERTENSION_SOLVED.get(domain)
        median = f"{statistics.median(times):.2f}" if times else "-"
        longest = f"{max(times):.2f}" if times else "-"
        shortfall = " (fewer)" if reference is not None and len(solved) < reference else ""
        lines.append(
            f"| {domain} | {total} | {len(solved)}{shortfall} | {in_time} | {median} | "
            f"{longest} | {verified} | {'-' if reference is None else reference} | "
            f"{not_run or ''} |"
        )
        counts = (total, len(solved), verified, reference or 0, not_run, in_time)
        for index, value in enumerate(counts):
            totals[index] += value
    lines.append(
        f"| **all** | {totals[0]} | {totals[1]} | {totals[5]} | | | {totals[2]} | {totals[3]} | "
        f"{totals[4] or ''} |"
    )
    if give_up_after is not None:
        lines.append("")
        lines.append(
            f"Run with `--give-up-after {give_up_after}`: a domain was given up after "
            f"{give_up_after} consecutive timeouts in increasing size."
        )
    if totals[4]:
        lines.append("")
        lines.append(
            f"'not run': {totals[4]} problems in all were not planned (given up on, or not "
            "reached by a run stopped short); they count as unsolved."
        )
    return "\n".join(lines)


def read_outcomes(path: Path) -> list[Outcome]:
    """The outcomes of an earlier run, from its CSV."""
    with path.open(newline="", encoding="utf-8") as file:
        return [Outcome.from_row(row) for row in csv.DictReader(file)]


def parse_args(argv: Sequence[str] | None) -> argparse.Namespace:
    """The benchmark's command line."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    parser.add_argument("--root", type=Path, help="the benchmark folder (default: ../shared/...)")
    parser.add_argument("--domains", nargs="+", metavar="DOMAIN", help="only these domains")
    parser.add_argument("--time-limit", type=float, default=10.0, help="seconds per problem")
    parser.add_argument("--jobs", type=int, default=2, help="problems run at the same time")
    parser.add_argument("--out", type=Path, help="write the CSV here")
    parser.add_argument(
        "--give-up-after",
        type=int,
        metavar="N",
        help="stop a domain after N consecutive timeouts (off by default)",
    )
    parser.add_argument(
        "--summarize", type=Path, metavar="CSV", help="print the table of an earlier run's CSV"
    )
    args = parser.parse_args(argv)
    if args.jobs < 1 or args.time_limit <= 0:
        parser.error("--jobs must be at least 1 and --time-limit positive")
    if args.give_up_after is not None and args.give_up_after < 1:
        parser.error("--give-up-after must be at least 1")
    return args


def main(argv: Sequence[str] | None = None) -> int:
    """Run the benchmark (or summarize an earlier CSV); returns the exit status."""
    args = parse_args(argv)
    root = args.root or default_root(REPO)
    if args.summarize:
        outcomes = read_outcomes(args.summarize)
        names = sorted({outcome.domain for outcome in outcomes}, key=str.lower)
        sizes = None
        if root.is_dir():
            names = domains(root)
            sizes = {domain: len(problems(root, domain)) for domain in names}
        gave_up = any(outcome.status == "skipped" for outcome in outcomes)
        limit = args.time_limit
        print(table(outcomes, names, args.give_up_after if gave_up else None, limit, sizes))
        return 0
    if not root.is_dir():
        print(
            f"bench_hddl: no benchmark folder at {root} (set --root or $RHTN_HDDL_BENCHMARKS)",
            file=sys.stderr,
        )
        return 2
    available = domains(root)
    chosen = args.domains or available
    unknown = sorted(set(chosen) - set(available))
    if unknown:
        known = ", ".join(available)
        missing = ", ".join(unknown)
        print(f"bench_hddl: unknown domain(s) {missing}; known: {known}", file=sys.stderr)
        return 2
    selected = [problem for domain in chosen for problem in problems(root, domain)]
    load = " ".join(f"{value:.2f}" for value in os.getloadavg())
    print(
        f"bench_hddl: {len(selected)} problems of {len(chosen)} domains, "
        f"{args.time_limit:g} s each, {args.jobs} jobs; load average {load}",
        file=sys.stderr,
    )
    start = time.perf_counter()
    outcomes = Run(
        selected,
        time_limit=args.time_limit,
        jobs=args.jobs,
        give_up_after=args.give_up_after,
        out=args.out,
    ).execute()
    load = " ".join(f"{value:.2f}" for value in os.getloadavg())
    elapsed = time.perf_counter() - start
    print(f"bench_hddl: done in {elapsed:.0f} s; load average {load}", file=sys.stderr)
    print(table(outcomes, chosen, args.give_up_after, args.time_limit))
    return 0


if __name__ == "__main__":
    sys.exit(main())
