"""The online decision cost of an R-HTN agent on IPC HDDL problems with directives.

For each problem, three figures side by side in one run:

- **offline**: ``rhtn.find_plan`` on the compiled problem (no directives), in
  microseconds per action of the plan;
- **online, no directives**: an Adaptive agent deciding action by action (Algorithm 1),
  in microseconds per decision;
- **online, with a directive**: the same agent with the directive ``avoid`` below, in
  microseconds per decision and per *refused* decision (one that met a D-discrepancy and
  backtracked into its decomposition with :mod:`rhtn.rebel.plan_repair`).

The directive is written here, not taken from the benchmark set: a rover never stands
at the problem's waypoint ``--avoid`` (default ``waypoint2``). The IPC files are only
read from ``../shared/hddl/ipc-total-order`` (or ``$RHTN_HDDL_BENCHMARKS``), never
copied. Timings are the best of ``--repeat`` runs; the machine's load is printed.

    .venv/bin/python benchmarks/bench_act.py --domain Rover-GTOHP --problems p01 p02 p03
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import rhtn
from rhtn.hddl.world import load_world
from rhtn.rebel.decision import ACTED

DIRECTIVE = """(define (directives bench) (:domain {domain})
  (:directive avoid
    :parameters (?r - rover)
    :condition (at ?r {waypoint})
    :description "a rover never stands at {waypoint}"))
"""


def benchmarks_root() -> Path:
    """Where the IPC total-order benchmarks are (``$RHTN_HDDL_BENCHMARKS`` overrides)."""
    env = os.environ.get("RHTN_HDDL_BENCHMARKS")
    if env:
        return Path(env)
    return Path(__file__).resolve().parents[1] / ".." / "shared" / "hddl" / "ipc-total-order"


def online(world: Any, max_ticks: int) -> tuple[list[float], list[float], dict[str, int]]:
    """Every decision's seconds, the refused ones' seconds, and what the agent achieved."""
    agent = rhtn.Agent(world.domain, rhtn.Adaptive(), name="rover")
    state = world.initial_state()
    times: list[float] = []
    refused: list[float] = []
    counts = {"achieved": 0, "abandoned": 0, "failed": 0, "actions": 0}
    clock = time.perf_counter
    for task in world.top_tasks():
        agent.assign([task])
        for _ in range(max_ticks):
            start = clock()
            decision = agent.decide(state)
            spent = clock() - start
            times.append(spent)
            if decision.refused:
                refused.append(spent)
            if decision.status != ACTED:
                key = {"idle": "achieved"}.get(decision.status, decision.status)
                counts[key] += 1
                break
            state = world.domain.apply(state, decision.action)
            counts["actions"] += 1
            if agent.idle:
                counts["achieved"] += 1
                break
    return times, refused, counts


def offline(world: Any) -> tuple[float, int]:
    """Seconds for find_plan on the problem's top-level tasks, and the plan's length."""
    start = time.perf_counter()
    plan = rhtn.find_plan(world.domain, world.initial_state(), world.top_tasks())
    return time.perf_counter() - start, len(plan or [])


def main(argv: list[str] | None = None) -> int:
    """Measure each problem and print one Markdown table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--domain", default="Rover-GTOHP")
    parser.add_argument("--problems", nargs="+", default=["p01", "p02", "p03", "p04", "p05"])
    parser.add_argument("--avoid", default="waypoint2", help="the waypoint no rover may enter")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--max-ticks", type=int, default=500)
    args = parser.parse_args(argv)
    folder = benchmarks_root() / args.domain
    if not folder.is_dir():
        print(f"skipped: {folder} is absent (set RHTN_HDDL_BENCHMARKS)", file=sys.stderr)
        return 0
    print(f"load: {os.getloadavg()[0]:.2f} {os.getloadavg()[1]:.2f} (1, 5 min)")
    print("| problem | plan actions | offline us/action | online us/decision (no D) "
          "| online us/decision (D) | us/refused decision | refused | achieved/abandoned/failed |")
    print("| --- | ---: | ---: | ---: | ---: | ---: | ---: | --- |")
    with tempfile.TemporaryDirectory() as tmp:
        directives = Path(tmp) / "directives.hddl"
        for name in args.problems:
            problem = folder / f"{name}.hddl"
            domain = folder / "domain.hddl"
            plain = load_world(domain, problem)
            directives.write_text(DIRECTIVE.format(domain=plain.domain.name,
                                                   waypoint=args.avoid))
            guarded = load_world(domain, problem, directives)
            best: dict[str, float] = {}
            for _ in range(args.repeat):
                seconds, length = offline(plain)
                best["off"] = min(best.get("off", 1e9), seconds / max(length, 1))
                times, _, _ = online(plain, args.max_ticks)
                best["on"] = min(best.get("on", 1e9), sum(times) / len(times))
                times, refused, counts = online(guarded, args.max_ticks)
                best["d"] = min(best.get("d", 1e9), sum(times) / len(times))
                if refused:
                    best["r"] = min(best.get("r", 1e9), sum(refused) / len(refused))
            refused_us = f"{best['r'] * 1e6:.0f}" if "r" in best else "-"
            print(f"| {name} | {length} | {best['off'] * 1e6:.0f} | {best['on'] * 1e6:.0f} "
                  f"| {best['d'] * 1e6:.0f} | {refused_us} | {len(refused)} "
                  f"| {counts['achieved']}/{counts['abandoned']}/{counts['failed']} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
