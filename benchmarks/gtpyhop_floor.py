"""How fast rhtn.gtpyhop could be against GTPyhop 2.0.2 if the copy an action is given cost less.

``bench_gtpyhop.py`` measures rhtn.gtpyhop as it is. This script bounds what is left to
gain, on the problems where the speed-up is smallest (10-block blocks world, the
shortest grid walks): it times, in one process and taking turns,

- ``gtpyhop``: GTPyhop 2.0.2's recursive planner (the reference);
- ``rhtn.gtpyhop``: :func:`rhtn.gtpyhop.find_plan` as it is (a checked deep copy per action);
- ``unchecked copy``: the same, with each action given a copy that only copies every dict
  variable (``dict.copy``) without checking that its values are immutable: wrong for a
  state holding lists or nested dicts, so never a planner's choice, but a bound on what
  a faster safe copy could buy;
- ``no copy``: the same, with each action given the state itself: wrong whenever a
  choice point, a method or the caller still holds the state (GTPyhop's contract is a
  copy), a bound on what any copy elision could buy;
- ``native``: the grid walks in rhtn's own API (the state a tuple of cells).

Every variant's plans are asserted equal to GTPyhop's on these problems (each run gets a
fresh copy of the initial state, made outside the timer, so ``no copy`` cannot corrupt
the next run). Figures are microseconds per planned action: the best of ``--repeat``
samples, each sample timing enough runs to last a few milliseconds.

    .venv/bin/python benchmarks/gtpyhop_floor.py
"""

from __future__ import annotations

import argparse
import contextlib
import gc
import importlib
import io
import os
import statistics
import sys
import time
from collections.abc import Callable, Iterator
from typing import Any

os.environ.setdefault("GTPYHOP_QUIET", "true")  # GTPyhop prints a banner on import

import gtpyhop
import rhtn
import rhtn.gtpyhop as rg
from bench_gtpyhop import DOMAINS, WALKS, instance, load, native_walk_domain, walk_problem
from rhtn.gtpyhop import search
from rhtn.gtpyhop.states import copy_state

VARIANTS = ("gtpyhop", "rhtn.gtpyhop", "unchecked copy", "no copy", "native")
SAMPLE_SECONDS = 0.004


def _unchecked_copy(state: Any) -> Any:
    """Every dict variable copied by ``dict.copy``, nothing checked (unsafe in general)."""
    new = object.__new__(type(state))
    new.__dict__.update(
        {name: value.copy() if type(value) is dict else value
         for name, value in state.__dict__.items()})
    return new


def _no_copy(state: Any) -> Any:
    return state


@contextlib.contextmanager
def _copying_with(copier: Callable[[Any], Any]) -> Iterator[None]:
    """rhtn.gtpyhop's search giving each action ``copier(state)`` instead of a safe copy."""
    saved = search.copy_state
    search.copy_state = copier
    try:
        yield
    finally:
        search.copy_state = saved


def problems() -> list[dict[str, Any]]:
    """The 10-block problems of the three examples and the grid walks, three seeds each."""
    with contextlib.redirect_stdout(io.StringIO()):
        gtpyhop.set_verbose_level(0)
        rg.set_verbose_level(0)
        gtpyhop.set_recursive_planning("recursive_dfs")
        their_walk = importlib.import_module("gtpyhop_gridwalk").the_domain
        our_walk = rg.import_unchanged("gtpyhop_gridwalk").the_domain
    out = []
    for example, pose in DOMAINS.items():
        their_domain, our_domain = load(example)
        for seed in range(3):
            their_state, their_goal = instance(gtpyhop, 10, seed)
            our_state, our_goal = instance(rg, 10, seed)
            out.append({"label": f"{example} 10 blocks, seed {seed}", "theirs": their_domain,
                        "ours": our_domain, "their_state": their_state,
                        "their_todo": pose(their_goal), "our_state": our_state,
                        "our_todo": pose(our_goal), "native": None})
    native = native_walk_domain()
    for agents, steps in WALKS:
        for seed in range(3):
            starts, goals = walk_problem(agents, steps, seed)
            todo = [("walk", i, goal) for i, goal in enumerate(goals)]
            out.append({"label": f"walk {agents} x {steps}, seed {seed}", "theirs": their_walk,
                        "ours": our_walk,
                        "their_state": gtpyhop.State("walk", loc=dict(enumerate(starts))),
                        "their_todo": todo,
                        "our_state": rg.State("walk", loc=dict(enumerate(starts))),
                        "our_todo": todo, "native": (native, tuple(starts))})
    return out


def _runs(problem: dict[str, Any]) -> dict[str, tuple[Callable[[Any], Any], Any]]:
    """Each variant: a function of a fresh copy of rhtn's initial state, and the copier
    the search gives actions while it runs (None: the search's own)."""
    theirs, ours = problem["theirs"], problem["ours"]
    their_state, their_todo, our_todo = (
        problem["their_state"], problem["their_todo"], problem["our_todo"])

    def by_gtpyhop(_: Any) -> Any:
        gtpyhop.set_current_domain(theirs)
        return gtpyhop.find_plan(their_state, their_todo)

    def by_rhtn_gtpyhop(state: Any) -> Any:
        return rg.find_plan(state, our_todo, domain=ours)

    runs: dict[str, tuple[Callable[[Any], Any], Any]] = {
        "gtpyhop": (by_gtpyhop, None),
        "rhtn.gtpyhop": (by_rhtn_gtpyhop, None),
        "unchecked copy": (by_rhtn_gtpyhop, _unchecked_copy),
        "no copy": (by_rhtn_gtpyhop, _no_copy),
    }
    if problem["native"] is not None:
        native, cells = problem["native"]
        runs["native"] = (lambda _: rhtn.find_plan(native, cells, our_todo), None)
    return runs


def _sample(run: Callable[[Any], Any], copier: Any, states: list[Any]) -> tuple[float, Any]:
    """Seconds per run over ``states`` (one run each), and the last plan."""
    plan = None
    with contextlib.nullcontext() if copier is None else _copying_with(copier):
        started = time.process_time()
        for state in states:
            plan = run(state)
        seconds = time.process_time() - started
    return seconds / len(states), plan


def measure(problem: dict[str, Any], repeat: int) -> dict[str, Any]:
    """µs per action of every variant on ``problem``: best of ``repeat`` interleaved samples."""
    runs = _runs(problem)
    fresh = problem["our_state"]
    reference = runs["gtpyhop"][0](None)
    for name, (run, copier) in runs.items():
        assert _sample(run, copier, [copy_state(fresh)])[1] == reference, (
            problem["label"], name)
    one = _sample(*runs["gtpyhop"], [None])[0]
    per_sample = max(1, int(SAMPLE_SECONDS / max(one, 1e-6) / 4))
    best = dict.fromkeys(runs, float("inf"))
    for _ in range(repeat):
        for name, (run, copier) in runs.items():
            states = [copy_state(fresh) for _ in range(per_sample)]
            best[name] = min(best[name], _sample(run, copier, states)[0])
    return {"label": problem["label"], "actions": len(reference),
            **{name: seconds / len(reference) * 1e6 for name, seconds in best.items()}}


def table(rows: list[dict[str, Any]]) -> str:
    """Markdown: µs per action of each variant, and GTPyhop's time over each."""
    shown = [v for v in VARIANTS if any(v in r for r in rows)]
    lines = ["| problem | actions | " + " | ".join(f"{v} µs/action" for v in shown)
             + " | " + " | ".join(f"GTPyhop / {v}" for v in shown[1:]) + " |",
             "| --- | ---: |" + " ---: |" * (2 * len(shown) - 1)]
    for r in rows:
        times = " | ".join(f"{r[v]:.2f}" if v in r else "" for v in shown)
        ratios = " | ".join(f"{r['gtpyhop'] / r[v]:.1f}x" if v in r else "" for v in shown[1:])
        lines.append(f"| {r['label']} | {r['actions']} | {times} | {ratios} |")
    lines.append("")
    for family, test in (("blocks world", lambda r: "blocks" in r["label"]),
                         ("grid walks", lambda r: "walk" in r["label"])):
        group = [r for r in rows if test(r)]
        parts = []
        for v in shown[1:]:
            ratios = [r["gtpyhop"] / r[v] for r in group if v in r]
            if ratios:
                parts.append(f"{v} min {min(ratios):.1f}x, median "
                             f"{statistics.median(ratios):.1f}x")
        lines.append(f"GTPyhop over each, {family} ({len(group)} problems): "
                     + "; ".join(parts) + ".")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> None:
    """Measure every variant on every problem and print the Markdown table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=7, help="samples per variant (best taken)")
    args = parser.parse_args(argv)
    sys.setrecursionlimit(max(sys.getrecursionlimit(), 50_000))
    todo = problems()
    gc.collect()
    gc.freeze()
    print(table([measure(problem, args.repeat) for problem in todo]))


if __name__ == "__main__":
    main()
