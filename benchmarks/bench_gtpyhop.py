"""GTPyhop 2.0.2 against rhtn.gtpyhop on the same problems, in the same run.

Offline: GTPyhop's own blocks-world example domains (blocks_htn, blocks_hgn, blocks_gtn
from gtpyhop-examples, unchanged) plan seeded random blocks-world instances of 10 to
100 blocks, once with GTPyhop 2.0.2 and once with the very same domain modules loaded
through rhtn.gtpyhop. Plans are asserted identical; the figure is time per planned
action, the best of ``--repeat`` runs.

Online: see :func:`online` (O-RESCHU's Adaptive agent, GTPyhop re-planning each tick
against rhtn's online engine).

    .venv/bin/python benchmarks/bench_gtpyhop.py            # everything
    .venv/bin/python benchmarks/bench_gtpyhop.py --offline  # blocks world only
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import io
import os
import random
import statistics
import sys
import time
from collections.abc import Callable
from typing import Any

os.environ.setdefault("GTPYHOP_QUIET", "true")  # GTPyhop prints a banner on import

import gtpyhop
import rhtn.gtpyhop as rg

SIZES = (10, 20, 30, 40, 50, 60, 70, 80, 90, 100)
DOMAINS = {
    # example package: how its problems are posed
    "blocks_htn": lambda goal: [("achieve", goal)],
    "blocks_hgn": lambda goal: [goal],
    "blocks_gtn": lambda goal: [goal],
}
STRATEGIES = ("recursive_dfs", "iterative_dfs_backtracking")


def towers(blocks: list[int], rng: random.Random) -> dict[int, Any]:
    """A random arrangement of ``blocks`` in towers: block -> what it stands on."""
    order = blocks[:]
    rng.shuffle(order)
    stacks: list[list[int]] = []
    for block in order:
        if not stacks or rng.random() < 0.3:
            stacks.append([block])
        else:
            rng.choice(stacks).append(block)
    pos: dict[int, Any] = {}
    for stack in stacks:
        for below, block in zip([None, *stack], stack, strict=False):
            pos[block] = "table" if below is None else below
    return pos


def instance(api: Any, n: int, seed: int) -> tuple[Any, Any]:
    """Blocks-world problem ``(state, multigoal)`` of ``n`` blocks in ``api``'s classes."""
    rng = random.Random(seed * 1000 + n)
    blocks = list(range(1, n + 1))
    pos = towers(blocks, rng)
    state = api.State(f"bw{n}", pos=pos, clear={b: True for b in blocks},
                      holding={"hand": False})
    for below in pos.values():
        if below != "table":
            state.clear[below] = False
    goal = api.Multigoal(f"bw{n}-goal", pos=towers(blocks, rng))
    return state, goal


def best_time(fn: Callable[[], Any], repeat: int) -> tuple[float, Any]:
    """The fastest of ``repeat`` runs of ``fn`` (seconds) and its last result."""
    times, result = [], None
    for _ in range(repeat):
        started = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - started)
    return min(times), result


def load(example: str) -> tuple[Any, Any]:
    """The example package twice: planning with GTPyhop, and with rhtn.gtpyhop."""
    with contextlib.redirect_stdout(io.StringIO()):
        theirs = importlib.import_module(f"gtpyhop.examples.{example}")
        ours = rg.import_unchanged(f"gtpyhop.examples.{example}")
    return theirs.the_domain, ours.the_domain


def offline(repeat: int, sizes: tuple[int, ...], seeds: int) -> list[dict[str, Any]]:
    """Plan every instance with both planners; assert identical plans; time per action."""
    rows = []
    with contextlib.redirect_stdout(io.StringIO()):
        gtpyhop.set_verbose_level(0)
        rg.set_verbose_level(0)
    for example, todo in DOMAINS.items():
        their_domain, our_domain = load(example)
        for n in sizes:
            for seed in range(seeds):
                their_state, their_goal = instance(gtpyhop, n, seed)
                our_state, our_goal = instance(rg, n, seed)
                our_todo, their_todo = todo(our_goal), todo(their_goal)
                ours_t, our_plan = best_time(
                    lambda s=our_state, t=our_todo, d=our_domain: rg.find_plan(s, t, domain=d),
                    repeat)
                row = {"domain": example, "blocks": n, "seed": seed, "actions": len(our_plan),
                       "rhtn": ours_t / len(our_plan)}
                gtpyhop.set_current_domain(their_domain)
                for strategy in STRATEGIES:
                    gtpyhop.set_recursive_planning(strategy)
                    theirs_t, their_plan = best_time(
                        lambda s=their_state, t=their_todo: gtpyhop.find_plan(s, t), repeat)
                    assert their_plan == our_plan, (example, n, seed, strategy)
                    row[strategy] = theirs_t / len(our_plan)
                rows.append(row)
    return rows


def offline_table(rows: list[dict[str, Any]]) -> str:
    """Markdown: per domain and size, microseconds per planned action and the speed-ups."""
    lines = [
        "| domain | blocks | actions (mean) | GTPyhop recursive µs/action | GTPyhop iterative-bt "
        "µs/action | rhtn µs/action | speed-up vs recursive | speed-up vs iterative-bt |",
        "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |",
    ]
    for example in DOMAINS:
        for n in sorted({r["blocks"] for r in rows}):
            group = [r for r in rows if r["domain"] == example and r["blocks"] == n]
            if not group:
                continue
            rec = statistics.fmean(r["recursive_dfs"] for r in group)
            itb = statistics.fmean(r["iterative_dfs_backtracking"] for r in group)
            ours = statistics.fmean(r["rhtn"] for r in group)
            acts = statistics.fmean(r["actions"] for r in group)
            lines.append(f"| {example} | {n} | {acts:.0f} | {rec * 1e6:.1f} | {itb * 1e6:.1f} | "
                         f"{ours * 1e6:.1f} | {rec / ours:.1f}x | {itb / ours:.1f}x |")
    speedups = [r["recursive_dfs"] / r["rhtn"] for r in rows]
    lines.append("")
    lines.append(f"Speed-up per planned action against GTPyhop's recursive strategy over all "
                 f"{len(rows)} problems: min {min(speedups):.1f}x, median "
                 f"{statistics.median(speedups):.1f}x, max {max(speedups):.1f}x.")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> None:
    """Run the benchmark and print Markdown tables for BENCHMARKS.md."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--offline", action="store_true", help="blocks world only")
    parser.add_argument("--online", action="store_true", help="O-RESCHU only")
    parser.add_argument("--repeat", type=int, default=5, help="runs per problem (best taken)")
    parser.add_argument("--seeds", type=int, default=3, help="instances per size")
    parser.add_argument("--sizes", type=int, nargs="*", default=list(SIZES))
    args = parser.parse_args(argv)
    # GTPyhop's recursive strategy recurses once per todo item: 100 blocks need more stack.
    sys.setrecursionlimit(max(sys.getrecursionlimit(), 50_000))
    if not args.online:
        rows = offline(args.repeat, tuple(args.sizes), args.seeds)
        print(offline_table(rows))


if __name__ == "__main__":
    main()
