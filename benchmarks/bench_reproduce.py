"""Time the paper's reproduction (6,600 episodes) against the direct-loop floor, same run.

Measures, on the episodes of ``rhtn reproduce`` (both worlds, three agents, 11 p, 100
episodes, base seed 0):

- ``direct loop``: :func:`direct_loop.direct_episode`, the worlds' simulators driven by a
  plain loop with the agents' behaviour written out by hand: the floor;
- ``engine's lower bound``: :func:`engine_bound.bound_episode`, the direct loop deciding
  through the calls no R-HTN agent can skip (the world's methods, actions and directive
  predicates): the least CPU any engine on the same domain could take;
- ``run_episode loop``: :func:`rhtn.run_episode` in a plain loop, no store: the engine;
- ``direct loop, one simulator per cell`` and ``run_episodes loop, one simulator per
  cell``: the same two, each building its world once per cell (world, agent, p) and
  resetting it from each seed (:func:`direct_loop.direct_episodes`,
  :func:`rhtn.worlds.episode.run_episodes`), as the sweep plays its cells;
- ``sweep serial`` / ``sweep 2 workers``: :func:`rhtn.lab.sweep.run_sweep` into a fresh
  results directory: the engine plus chunking, the process pool and SQLite.

Each is timed as wall-clock seconds and as CPU seconds (this process and its children),
each the least over ``--repeat`` runs, the variants taking turns. Run:
``.venv/bin/python benchmarks/bench_reproduce.py``; it prints a Markdown table for
BENCHMARKS.md, whose last two columns are each variant's CPU over the floor's and over
the floor that builds its simulator once per cell.

``--interleaved`` times instead the loops (floor, lower bound, ``run_episode``, and the
two that build their world once per cell) block by block: for each block of 200
episodes in grid order, the variants take turns
``--repeat`` times and the least CPU of each counts; the ratios are of the sums. The
host's speed can drift by tens of percent within a minute, and this keeps the drift
out of the ratios: the figure to compare between two trees, each run in its own
process.

``--paired ROUNDS`` times instead whole runs of the floor, the floor with one simulator
per cell and the serial sweep, once each per round in an order that turns from round to
round, and prints the median over the rounds of each one's CPU ratio to the two floors
(with the least and the most): the sweep's own figure, store included.

``--rows-digest`` only runs a serial sweep of the paper's grid and prints the sha256 of
its stored rows (every column of every row, ordered by key, one ``str(row)`` a line), the
check that a speed change kept every result: BENCHMARKS.md records the digest of the
paper's grid (``af3ba2e7...``).

With ``--end-to-end`` it then times ``rhtn reproduce`` itself, serially, on
``--replicates`` seed sets (default 5, the command's default) into a fresh directory,
against the same replicates' sweeps alone (:func:`rhtn.lab.replicates.run_replicates`,
no report), and a second ``rhtn reproduce`` on the finished directory: the end-to-end /
sweep ratio, and what a rerun costs when nothing changed.
"""

from __future__ import annotations

import argparse
import contextlib
import hashlib
import operator
import os
import resource
import statistics
import sys
import tempfile
import time
from collections.abc import Callable
from itertools import groupby
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from direct_loop import direct_episode, direct_episodes
from engine_bound import bound_episode
from rhtn import run_episode
from rhtn.cli import main as rhtn_main
from rhtn.lab.grid import EpisodeSpec, Grid, paper_grid
from rhtn.lab.replicates import run_replicates
from rhtn.lab.sweep import run_sweep
from rhtn.worlds.episode import run_episodes

_CELL = operator.attrgetter("world", "agent", "p_value")
"""An episode's cell (world, agent, p): what its world is built from."""


def _cpu() -> float:
    """CPU seconds of this process and its waited-for children so far."""
    own = resource.getrusage(resource.RUSAGE_SELF)
    children = resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def _timed(fn: Callable[[], object]) -> tuple[float, float]:
    """(wall seconds, CPU seconds) of one call of ``fn``."""
    cpu, wall = _cpu(), time.perf_counter()
    fn()
    return time.perf_counter() - wall, _cpu() - cpu


def _loop(episode_fn: Callable[..., dict], grid: Grid) -> Callable[[], list[dict]]:
    """A plain serial loop of ``episode_fn`` over every episode of ``grid``."""

    def run() -> list[dict]:
        return [episode_fn(s.world, s.agent, s.p_value, s.seed) for s in grid.specs()]

    return run


def _cells(specs: list[EpisodeSpec]) -> list[tuple[str, str, float, list[int]]]:
    """``specs`` as runs of one cell: ``(world, agent, p, seeds)``, in order, grouped as
    :func:`rhtn.lab.executors.run_chunk` groups a chunk's episodes."""
    return [(world, agent, p, [s.seed for s in run])
            for (world, agent, p), run in groupby(specs, key=_CELL)]


def _cell_loop(episodes_fn: Callable[..., list[dict]], grid: Grid) -> Callable[[], list[dict]]:
    """A serial loop of ``episodes_fn(world, agent, p, seeds)`` over ``grid``'s cells."""
    runs = _cells(list(grid.specs()))

    def run() -> list[dict]:
        return [r for world, agent, p, seeds in runs for r in episodes_fn(world, agent, p, seeds)]

    return run


def _sweep(grid: Grid, backend: str, workers: int) -> Callable[[], object]:
    """A sweep of ``grid`` into a fresh temporary results directory."""

    def run() -> object:
        with tempfile.TemporaryDirectory() as out:
            return run_sweep(grid, out, backend=backend, workers=workers)

    return run


def _replicate_sweeps(replicates: int) -> Callable[[], object]:
    """The sweeps of ``rhtn reproduce``'s replicates alone, serial, into a fresh directory."""

    def run() -> object:
        with tempfile.TemporaryDirectory() as out:
            return run_replicates(paper_grid, out, replicates, backend="serial", workers=1)

    return run


def _reproduce(out: str, replicates: int) -> int:
    """``rhtn reproduce --out OUT --replicates R --backend serial``, its output dropped."""
    argv = ["reproduce", "--out", out, "--replicates", str(replicates), "--backend", "serial"]
    with open(os.devnull, "w") as sink, contextlib.redirect_stdout(sink):
        return rhtn_main(argv)


def end_to_end(replicates: int, repeat: int) -> None:
    """Time reproduce end to end, its sweeps alone, and a rerun; print the table."""
    best: dict[str, tuple[float, float]] = {}

    def keep(name: str, timed: tuple[float, float]) -> None:
        if name not in best or timed[1] < best[name][1]:
            best[name] = timed

    for _ in range(repeat):
        keep("sweeps alone", _timed(_replicate_sweeps(replicates)))
        with tempfile.TemporaryDirectory() as out:
            keep("rhtn reproduce, end to end", _timed(lambda o=out: _reproduce(o, replicates)))
            keep("rhtn reproduce again, nothing changed",
                 _timed(lambda o=out: _reproduce(o, replicates)))
    sweeps_cpu = best["sweeps alone"][1]
    print()
    print(f"{replicates} replicates of the paper's grid, serial; best of {repeat} by CPU; "
          f"load {os.getloadavg()[0]:.2f}")  # fmt: skip
    print()
    print("| variant | wall s | CPU s | CPU / sweeps alone |")
    print("| --- | ---: | ---: | ---: |")
    for name, (wall, cpu) in best.items():
        print(f"| {name} | {wall:.2f} | {cpu:.2f} | {cpu / sweeps_cpu:.2f} |")


def rows_digest(grid: Grid) -> tuple[int, str]:
    """(rows, sha256) of a serial sweep of ``grid``: every column, rows ordered by key."""
    import sqlite3

    with tempfile.TemporaryDirectory() as out:
        path = run_sweep(grid, out, backend="serial", workers=1).path
        db = sqlite3.connect(path)
        try:
            rows = db.execute(
                "SELECT * FROM episodes ORDER BY world, agent, p, episode, config_hash"
            ).fetchall()
        finally:
            db.close()
    return len(rows), hashlib.sha256("\n".join(map(str, rows)).encode()).hexdigest()


def _same_measures(grid: Grid) -> int:
    """How many episodes the direct loop and run_episode disagree on (should be 0)."""
    keys = ("ticks", "goals", "discrepancies", "penalty", "gold", "deaths")
    differ = 0
    for s in grid.specs():
        a = run_episode(s.world, s.agent, s.p_value, s.seed)
        b = direct_episode(s.world, s.agent, s.p_value, s.seed)
        differ += any(a.get(k) != b.get(k) for k in keys)
    return differ


def paired(grid: Grid, rounds: int) -> None:
    """Time whole runs in rounds, the order turning each round; print each ratio's median.

    Each round runs the direct loop, the direct loop with one simulator per cell and the
    serial sweep once each, in an order that rotates from round to round, so a drift in
    the host's speed falls on each in turn; a round's ratios are of runs a few seconds
    apart, and the median over the rounds is the figure.
    """
    variants = {
        "direct loop (floor)": _loop(direct_episode, grid),
        "direct loop, one simulator per cell": _cell_loop(direct_episodes, grid),
        "rhtn sweep, serial": _sweep(grid, "serial", 1),
    }
    names = list(variants)
    cpu: dict[str, list[float]] = {name: [] for name in names}
    for r in range(rounds):
        for name in names[r % len(names):] + names[:r % len(names)]:
            cpu[name].append(_timed(variants[name])[1])
    floor, per_cell = cpu[names[0]], cpu[names[1]]
    print(f"{len(grid)} episodes; {rounds} rounds of whole runs, the order turning; load "
          f"{os.getloadavg()[0]:.2f}")  # fmt: skip
    print()
    print("| variant | median CPU s | CPU / floor: median (least, most) | "
          "CPU / floor per cell: median (least, most) |")
    print("| --- | ---: | ---: | ---: |")
    for name in names:
        over = [a / b for a, b in zip(cpu[name], floor, strict=True)]
        over_cell = [a / b for a, b in zip(cpu[name], per_cell, strict=True)]
        print(f"| {name} | {statistics.median(cpu[name]):.2f} | "
              f"{statistics.median(over):.3f} ({min(over):.3f}, {max(over):.3f}) | "
              f"{statistics.median(over_cell):.3f} ({min(over_cell):.3f}, "
              f"{max(over_cell):.3f}) |")


def interleaved(grid: Grid, repeat: int, block: int = 200) -> None:
    """Time the loops block by block, the variants taking turns; print the table."""
    variants = {
        "direct loop (floor)": direct_episode,
        "engine's lower bound (the domain's calls)": bound_episode,
        "run_episode loop": run_episode,
    }
    per_cell = {
        "direct loop, one simulator per cell": direct_episodes,
        "run_episodes loop, one simulator per cell": run_episodes,
    }
    specs = list(grid.specs())
    total = dict.fromkeys([*variants, *per_cell], 0.0)
    for first in range(0, len(specs), block):
        chunk = specs[first:first + block]
        runs = _cells(chunk)
        least = dict.fromkeys(total, float("inf"))
        for _ in range(repeat):
            for name, fn in variants.items():
                started = time.process_time()
                for s in chunk:
                    fn(s.world, s.agent, s.p_value, s.seed)
                least[name] = min(least[name], time.process_time() - started)
            for name, cells_fn in per_cell.items():
                started = time.process_time()
                for world, agent, p, seeds in runs:
                    cells_fn(world, agent, p, seeds)
                least[name] = min(least[name], time.process_time() - started)
        for name in total:
            total[name] += least[name]
    floor = total["direct loop (floor)"]
    floor_per_cell = total["direct loop, one simulator per cell"]
    print(f"{len(specs)} episodes in blocks of {block}, the least CPU of {repeat} turns per "
          f"block; load {os.getloadavg()[0]:.2f}")  # fmt: skip
    print()
    print("| variant | CPU s | CPU / floor | CPU / floor per cell |")
    print("| --- | ---: | ---: | ---: |")
    for name, cpu in total.items():
        print(f"| {name} | {cpu:.2f} | {cpu / floor:.3f} | {cpu / floor_per_cell:.3f} |")


def main() -> None:
    """Time every variant and print the table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3, help="runs of each; the best counts")
    parser.add_argument("--workers", type=int, default=2, help="workers of the parallel sweep")
    parser.add_argument("--end-to-end", action="store_true",
                        help="also time rhtn reproduce against its sweeps alone")
    parser.add_argument("--replicates", type=int, default=5,
                        help="replicates of the end-to-end part (default 5)")
    parser.add_argument("--only-end-to-end", action="store_true",
                        help="time only the end-to-end part")
    parser.add_argument("--interleaved", action="store_true",
                        help="only time the loops block by block, taking turns")
    parser.add_argument("--paired", type=int, metavar="ROUNDS", default=0,
                        help="only time whole runs of the floor, the floor per cell and the "
                             "serial sweep in ROUNDS rounds, the order turning")
    parser.add_argument("--rows-digest", action="store_true",
                        help="only print the sha256 of a serial sweep's stored rows")
    args = parser.parse_args()
    if args.rows_digest:
        count, digest = rows_digest(paper_grid())
        print(f"{count} rows of a serial sweep of the paper's grid: sha256 {digest}")
        return
    if args.interleaved:
        interleaved(paper_grid(), args.repeat)
        return
    if args.paired:
        paired(paper_grid(), args.paired)
        return
    if args.only_end_to_end:
        end_to_end(args.replicates, args.repeat)
        return
    grid = paper_grid()
    n = len(grid)
    variants = {
        "direct loop (floor), serial": _loop(direct_episode, grid),
        "engine's lower bound (the domain's calls), serial": _loop(bound_episode, grid),
        "run_episode loop, serial": _loop(run_episode, grid),
        "direct loop, one simulator per cell, serial": _cell_loop(direct_episodes, grid),
        "run_episodes loop, one simulator per cell, serial": _cell_loop(run_episodes, grid),
        "rhtn sweep, serial": _sweep(grid, "serial", 1),
        f"rhtn sweep, process pool, {args.workers} workers": _sweep(grid, "process", args.workers),
    }
    best: dict[str, tuple[float, float]] = {}
    for _ in range(args.repeat):
        for name, fn in variants.items():  # interleaved, so load changes hit all alike
            wall, cpu = _timed(fn)
            # The least wall and the least CPU, each over the runs: on a shared machine
            # the run with the least wall time is not always the one with the least CPU.
            if name in best:
                wall, cpu = min(wall, best[name][0]), min(cpu, best[name][1])
            best[name] = (wall, cpu)
    floor, floor_cpu = best["direct loop (floor), serial"]
    per_cell_cpu = best["direct loop, one simulator per cell, serial"][1]
    print(f"{n} episodes; {os.cpu_count()} CPUs; least wall and least CPU of {args.repeat}; load "
          f"{os.getloadavg()[0]:.2f}; Python "
          f"{sys.version.split()[0]}")  # fmt: skip
    print()
    print("| variant | wall s | CPU s | episodes/s (wall) | wall / floor | CPU / floor | "
          "CPU / floor per cell |")
    print("| --- | ---: | ---: | ---: | ---: | ---: | ---: |")
    for name, (wall, cpu) in best.items():
        print(
            f"| {name} | {wall:.2f} | {cpu:.2f} | {n / wall:,.0f} | {wall / floor:.2f} | "
            f"{cpu / floor_cpu:.2f} | {cpu / per_cell_cpu:.2f} |"
        )
    sample = Grid(grid.worlds, grid.agents, grid.probabilities, 10, grid.base_seed)
    print()
    print(f"direct loop vs run_episode, {len(sample)} episodes: "
          f"{_same_measures(sample)} differ in a measure")  # fmt: skip
    if args.end_to_end:
        end_to_end(args.replicates, args.repeat)


if __name__ == "__main__":
    main()
