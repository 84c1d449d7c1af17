"""GTPyhop 2.0.2 against rhtn.gtpyhop on the same problems, in the same run.

Offline: GTPyhop's own blocks-world example domains (blocks_htn, blocks_hgn, blocks_gtn
from gtpyhop-examples, unchanged) plan seeded random blocks-world instances of 10 to
100 blocks, once with GTPyhop 2.0.2 and once with the very same domain modules loaded
through rhtn.gtpyhop. Plans are asserted identical; the figure is CPU time per planned
action, the best of ``--repeat`` samples (see :func:`best_times`).

Online: O-RESCHU episodes (rhtn.worlds.Oreschu, SPEC section 2) with the Adaptive
agent. At every decision the same state is decided four ways, and the four decisions
are asserted identical:

- ``gtpyhop``: GTPyhop 2.0.2 re-plans the whole path from the current state with the
  GTPyhop-style domain of ``gtpyhop_oreschu.py``, takes the first action, checks the
  red-zone directive on the current and the projected state, steers around;
- ``rhtn``: rhtn's online engine, the world's own :class:`rhtn.Agent` (Algorithm 1:
  decompose up to the next action only);
- ``rhtn.gtpyhop agent``: the same GTPyhop-style domain through rhtn.gtpyhop, with the
  directive and repair declared on top, decided by a :class:`rhtn.gtpyhop.LookaheadAgent`;
- ``rhtn.gtpyhop re-plan``: GTPyhop's re-planning loop again, planning with rhtn.gtpyhop.

    .venv/bin/python benchmarks/bench_gtpyhop.py            # everything
    .venv/bin/python benchmarks/bench_gtpyhop.py --offline  # blocks world only
"""

from __future__ import annotations

import argparse
import contextlib
import functools
import gc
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
import rhtn
import rhtn.gtpyhop as rg
from rhtn import Adaptive, Agent
from rhtn.rebel.decision import ABANDONED, ACTED
from rhtn.worlds import ACTIVE, Oreschu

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


SAMPLE_SECONDS = 0.002
"""How long one timed sample lasts at least: short runs are repeated within a sample, so
that the clock's own cost and the call around the run weigh the same on every planner."""


def best_times(runs: dict[str, Callable[[], Any]], repeat: int) -> dict[str, tuple[float, Any]]:
    """The fastest of ``repeat`` samples of each function (CPU seconds a run) and its result.

    Each function first runs once untimed (its result is returned), which also sets how
    many runs its samples take (enough for :data:`SAMPLE_SECONDS`). The functions take
    turns, so that load from other work on the machine falls on all of them alike, and
    samples are timed in this process's CPU time, which time spent waiting for a core
    taken by other work does not count in.
    """
    results: dict[str, Any] = {}
    calls: dict[str, int] = {}
    for name, fn in runs.items():
        started = time.process_time()
        results[name] = fn()
        calls[name] = max(1, int(SAMPLE_SECONDS / max(time.process_time() - started, 1e-6)))
    best = dict.fromkeys(runs, float("inf"))
    for _ in range(repeat):
        for name, fn in runs.items():
            count = calls[name]
            started = time.process_time()
            for _ in range(count):
                fn()
            best[name] = min(best[name], (time.process_time() - started) / count)
    return {name: (best[name], results[name]) for name in runs}


def _with_strategy(strategy: str, fn: Callable[[], Any]) -> Callable[[], Any]:
    def run() -> Any:
        gtpyhop.set_recursive_planning(strategy)
        return fn()

    return run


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
                gtpyhop.set_current_domain(their_domain)
                runs: dict[str, Callable[[], Any]] = {
                    "rhtn": lambda s=our_state, t=our_todo, d=our_domain: rg.find_plan(
                        s, t, domain=d),
                    "compiled": lambda s=our_state, t=our_todo, d=our_domain: compiled_plan(
                        d, s, t)}
                for strategy in STRATEGIES:
                    runs[strategy] = _with_strategy(
                        strategy, lambda s=their_state, t=their_todo: gtpyhop.find_plan(s, t))
                timed = best_times(runs, repeat)
                our_plan = timed["rhtn"][1]
                row = {"domain": example, "blocks": n, "seed": seed, "actions": len(our_plan)}
                for name, (seconds, plan) in timed.items():
                    assert plan == our_plan, (example, n, seed, name)
                    row[name] = seconds / len(our_plan)
                rows.append(row)
    return rows


def compiled_plan(domain: Any, state: Any, todo: list[Any]) -> Any:
    """What ``rhtn.gtpyhop.find_plan`` ran before issue 17: rhtn's general loop on the
    compiled domain (the adapter's wrappers). Kept to measure the speed-up in one run."""
    plan = rhtn.find_plan(domain.compiled(), state, rg.to_tasks(todo, "the todo list"))
    return False if plan is None else plan


def offline_table(rows: list[dict[str, Any]]) -> str:
    """Markdown: per domain and size, microseconds per planned action and the speed-ups."""
    lines = [
        "| domain | blocks | actions (mean) | GTPyhop recursive µs/action | GTPyhop iterative-bt "
        "µs/action | rhtn µs/action | speed-up vs recursive | speed-up vs iterative-bt | "
        "compiled domain (before) µs/action | speed-up of the compiled domain vs recursive |",
        "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |",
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
            before = statistics.fmean(r["compiled"] for r in group)
            lines.append(f"| {example} | {n} | {acts:.0f} | {rec * 1e6:.1f} | {itb * 1e6:.1f} | "
                         f"{ours * 1e6:.1f} | {rec / ours:.1f}x | {itb / ours:.1f}x | "
                         f"{before * 1e6:.1f} | {rec / before:.1f}x |")
    lines.append("")
    speedups = [r["recursive_dfs"] / r["compiled"] for r in rows]
    lines.append(f"Before (the compiled domain), against GTPyhop's recursive strategy, over "
                 f"all {len(rows)} problems: min {min(speedups):.1f}x, median "
                 f"{statistics.median(speedups):.1f}x.")
    for label, key in (("recursive strategy", lambda r: r["recursive_dfs"]),
                       ("faster backtracking strategy, problem by problem",
                        lambda r: min(r["recursive_dfs"], r["iterative_dfs_backtracking"]))):
        speedups = [key(r) / r["rhtn"] for r in rows]
        lines.append(f"Speed-up per planned action against GTPyhop's {label}, over all "
                     f"{len(rows)} problems: min {min(speedups):.1f}x, median "
                     f"{statistics.median(speedups):.1f}x, max {max(speedups):.1f}x.")
    return "\n".join(lines)


WALKS = ((1, 10), (1, 100), (4, 25), (10, 50))
"""Grid-walk problems: (UAVs, steps each) on gtpyhop_gridwalk's 1000 x 1000 grid."""


def walk_problem(agents: int, steps: int, seed: int) -> tuple[list[tuple[int, int]], list[Any]]:
    """Seeded start cells and goal cells ``steps`` away from them, one pair per UAV."""
    rng = random.Random(seed * 1000 + agents * 100 + steps)
    starts, goals = [], []
    for _ in range(agents):
        x, y = rng.randrange(300, 700), rng.randrange(300, 700)
        dx = rng.randint(0, steps)
        starts.append((x, y))
        goals.append((x + rng.choice((-1, 1)) * dx, y + rng.choice((-1, 1)) * (steps - dx)))
    return starts, goals


def native_walk_domain() -> Any:
    """The grid walk in rhtn's own API: the state a tuple of cells, one per UAV."""
    from gtpyhop_gridwalk import distance, rigid, step_towards

    domain = rhtn.Domain("grid walk")
    moves = {"up": (0, -1), "down": (0, 1), "left": (-1, 0), "right": (1, 0)}
    for name, (dx, dy) in moves.items():
        def move(cells: tuple[Any, ...], agent: int, dx: int = dx, dy: int = dy) -> Any:
            x, y = cells[agent]
            x += dx
            y += dy
            if 0 <= x < rigid.width and 0 <= y < rigid.height:
                return (*cells[:agent], (x, y), *cells[agent + 1:])
            return None

        domain.add_action(move, name=name)

    def walk_distant(cells: tuple[Any, ...], agent: int, target: Any) -> Any:
        cell = cells[agent]
        if distance(cell, target) >= 2:
            return [(step_towards(cell, target), agent), ("walk", agent, target)]
        return None

    def walk_close(cells: tuple[Any, ...], agent: int, target: Any) -> Any:
        cell = cells[agent]
        return [(step_towards(cell, target), agent)] if distance(cell, target) == 1 else None

    def arrived(cells: tuple[Any, ...], agent: int, target: Any) -> Any:
        return [] if cells[agent] == target else None

    for method in (walk_distant, walk_close, arrived):
        domain.add_method("walk", method)
    return domain


def gridwalk(repeat: int, seeds: int) -> list[dict[str, Any]]:
    """Plan every walk with GTPyhop (recursive), rhtn.gtpyhop and rhtn's own API."""
    with contextlib.redirect_stdout(io.StringIO()):
        gtpyhop.set_verbose_level(0)
        rg.set_verbose_level(0)
        gtpyhop.set_recursive_planning("recursive_dfs")
        theirs = importlib.import_module("gtpyhop_gridwalk")
        ours = rg.import_unchanged("gtpyhop_gridwalk")
    native = native_walk_domain()
    rows = []
    for agents, steps in WALKS:
        for seed in range(seeds):
            starts, goals = walk_problem(agents, steps, seed)
            todo = [("walk", i, goal) for i, goal in enumerate(goals)]
            their_state = gtpyhop.State("walk", loc=dict(enumerate(starts)))
            our_state = rg.State("walk", loc=dict(enumerate(starts)))
            gtpyhop.set_current_domain(theirs.the_domain)
            timed = best_times({
                "gtpyhop": lambda s=their_state, t=todo: gtpyhop.find_plan(s, t),
                "rhtn.gtpyhop": lambda s=our_state, t=todo, d=ours.the_domain:
                    rg.find_plan(s, t, domain=d),
                "native": lambda s=tuple(starts), t=todo: rhtn.find_plan(native, s, t),
                "compiled": lambda s=our_state, t=todo, d=ours.the_domain:
                    compiled_plan(d, s, t),
            }, repeat)
            reference = timed["gtpyhop"][1]
            assert len(reference) == agents * steps, (agents, steps, seed)
            for name, (_, plan) in timed.items():
                assert plan == reference, (agents, steps, seed, name)
            rows.append({"agents": agents, "steps": steps, "seed": seed,
                         "actions": len(reference),
                         **{name: seconds / len(reference)
                            for name, (seconds, _) in timed.items()}})
    return rows


def gridwalk_table(rows: list[dict[str, Any]]) -> str:
    """Markdown: per walk, µs per planned action three ways and the ratios."""
    lines = ["| UAVs x steps | actions | GTPyhop recursive µs/action | rhtn.gtpyhop µs/action | "
             "native rhtn µs/action | GTPyhop / rhtn.gtpyhop | rhtn.gtpyhop / native | "
             "compiled domain (before) µs/action | GTPyhop / compiled |",
             "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"]
    for agents, steps in WALKS:
        group = [r for r in rows if (r["agents"], r["steps"]) == (agents, steps)]
        mean = {k: statistics.fmean(r[k] for r in group)
                for k in ("gtpyhop", "rhtn.gtpyhop", "native", "compiled")}
        lines.append(f"| {agents} x {steps} | {group[0]['actions']} | "
                     f"{mean['gtpyhop'] * 1e6:.1f} | {mean['rhtn.gtpyhop'] * 1e6:.1f} | "
                     f"{mean['native'] * 1e6:.1f} | "
                     f"{mean['gtpyhop'] / mean['rhtn.gtpyhop']:.1f}x | "
                     f"{mean['rhtn.gtpyhop'] / mean['native']:.2f}x | "
                     f"{mean['compiled'] * 1e6:.1f} | {mean['gtpyhop'] / mean['compiled']:.1f}x |")
    speedups = [r["gtpyhop"] / r["rhtn.gtpyhop"] for r in rows]
    costs = [r["rhtn.gtpyhop"] / r["native"] for r in rows]
    lines += ["", f"Over all {len(rows)} walks: rhtn.gtpyhop against GTPyhop's recursive "
              f"strategy min {min(speedups):.1f}x, median {statistics.median(speedups):.1f}x; "
              f"rhtn.gtpyhop's time over native rhtn's median {statistics.median(costs):.2f}x, "
              f"max {max(costs):.2f}x. Before (the compiled domain): against GTPyhop min "
              f"{min(r['gtpyhop'] / r['compiled'] for r in rows):.1f}x, over native median "
              f"{statistics.median(r['compiled'] / r['native'] for r in rows):.2f}x."]
    return "\n".join(lines)


IPC = {
    # gtpyhop-examples' IPC-2020 total-order translations: goal attribute, last problem
    "Blocksworld-GTOHP": ("on", 41),  # BW_rand_43 (p20): see BENCHMARKS.md
    "Childsnack": ("served", 28),
}


def ipc(repeat: int) -> list[dict[str, Any]]:
    """GTPyhop's own IPC-2020 benchmark problems, planned by both (GTPyhop: recursive).

    Blocksworld-GTOHP puts ``('nop',)`` actions in its methods; GTPyhop 2.0.2 drops them
    from its plans, GTPyhop 1.0 and rhtn keep them, so the plans are asserted identical
    once the nops are taken out, and times are per action of GTPyhop's plan. Its last
    problem, BW_rand_43, is left out: neither planner finds a plan for it in minutes.
    """
    rows = []
    with contextlib.redirect_stdout(io.StringIO()):
        gtpyhop.set_verbose_level(0)
        rg.set_verbose_level(0)
        gtpyhop.set_recursive_planning("recursive_dfs")
    for name, (attribute, last) in IPC.items():
        package = f"gtpyhop.examples.ipc-2020-total-order.{name}"
        with contextlib.redirect_stdout(io.StringIO()):
            theirs = importlib.import_module(package)
            ours = rg.import_unchanged(package)
        their_problems, our_problems = theirs.get_problems(), ours.get_problems()
        for problem in sorted(their_problems, key=lambda p: int("".join(filter(str.isdigit, p)))):
            if int("".join(filter(str.isdigit, problem))) > last:
                continue
            their_goal, our_goal = gtpyhop.Multigoal(problem), rg.Multigoal(problem)
            setattr(their_goal, attribute, their_problems[problem][1])
            setattr(our_goal, attribute, our_problems[problem][1])
            gtpyhop.set_current_domain(theirs.the_domain)
            timed = best_times({
                "rhtn": lambda s=our_problems[problem][0], g=our_goal, d=ours.the_domain:
                    rg.find_plan(s, [g], domain=d),
                "gtpyhop": lambda s=their_problems[problem][0], g=their_goal:
                    gtpyhop.find_plan(s, [g]),
            }, repeat)
            reference = timed["gtpyhop"][1]
            assert [a for a in timed["rhtn"][1] if a != ("nop",)] == reference, problem
            rows.append({"domain": name, "problem": problem, "actions": len(reference),
                         "nops": len(timed["rhtn"][1]) - len(reference),
                         "gtpyhop": timed["gtpyhop"][0] / len(reference),
                         "rhtn": timed["rhtn"][0] / len(reference)})
    return rows


def ipc_table(rows: list[dict[str, Any]]) -> str:
    """Markdown: per IPC domain, the speed-up per planned action over its problems."""
    lines = ["| domain | problems | actions (GTPyhop's plans) | nops kept by rhtn | "
             "GTPyhop recursive µs/action (median) | rhtn µs/action (median) | "
             "speed-up min / median / max |", "| --- | ---: | ---: | ---: | ---: | ---: | --- |"]
    for name in IPC:
        group = [r for r in rows if r["domain"] == name]
        speedups = [r["gtpyhop"] / r["rhtn"] for r in group]
        lines.append(
            f"| {name} | {len(group)} | {min(r['actions'] for r in group)}-"
            f"{max(r['actions'] for r in group)} | {sum(r['nops'] for r in group)} | "
            f"{statistics.median(r['gtpyhop'] for r in group) * 1e6:.1f} | "
            f"{statistics.median(r['rhtn'] for r in group) * 1e6:.1f} | "
            f"{min(speedups):.1f}x / {statistics.median(speedups):.1f}x / "
            f"{max(speedups):.1f}x |")
    return "\n".join(lines)


ONLINE_DECIDERS = ("gtpyhop recursive", "gtpyhop iterative-bt", "rhtn",
                   "rhtn.gtpyhop agent", "rhtn.gtpyhop re-plan")


def _move(decision: Any) -> str:
    """A decision of any of the four deciders as one word: the step, 'abandon' or 'none'."""
    if decision is None:
        return "none"
    if isinstance(decision, str):
        return decision
    if isinstance(decision, tuple):
        return decision[0]
    if decision.status == ACTED:
        return decision.action[0]
    return "abandon" if decision.status == ABANDONED else "none"


@functools.cache
def load_oreschu() -> tuple[Any, Any]:
    """``gtpyhop_oreschu`` twice: with GTPyhop, and through rhtn.gtpyhop with its directive."""
    with contextlib.redirect_stdout(io.StringIO()):
        gtpyhop.set_verbose_level(0)
        rg.set_verbose_level(0)
        theirs = importlib.import_module("gtpyhop_oreschu")
        ours = rg.import_unchanged("gtpyhop_oreschu")
    ours.add_rebel_parts()
    return theirs, ours


def online(ps: tuple[float, ...], seeds: int) -> dict[str, Any]:
    """Play O-RESCHU episodes with the Adaptive agent; time every decision four ways."""
    theirs, ours = load_oreschu()
    gtpyhop.set_current_domain(theirs.the_domain)
    rg.set_current_domain(ours.the_domain)
    totals = dict.fromkeys(ONLINE_DECIDERS, 0.0)
    clock = time.perf_counter
    decisions = episodes = 0
    for p in ps:
        for seed in range(seeds):
            world = Oreschu(p=p)
            world.reset(seed)
            episodes += 1
            theirs.rigid.board = ours.rigid.board = world.board
            engines = [Agent(world.domain, Adaptive(), name=i, tasks=[("reach", i, g)])
                       for i, g in enumerate(world.state.goals)]
            lookahead = [rg.rebel_agent([("reach", i, g)], Adaptive(), name=i,
                                        domain=ours.the_domain)
                         for i, g in enumerate(world.state.goals)]
            while not world.done:
                tick = world.tick + 1
                for i in range(len(engines)):
                    if world.status[i] != ACTIVE:
                        continue
                    their_state = theirs.state_of(world.state)
                    our_state = ours.state_of(world.state)
                    t0 = clock()
                    gtpyhop.set_recursive_planning("recursive_dfs")
                    t1 = clock()
                    by_recursive = theirs.adaptive_decision(their_state, i)
                    t2 = clock()
                    gtpyhop.set_recursive_planning("iterative_dfs_backtracking")
                    t3 = clock()
                    by_iterative = theirs.adaptive_decision(their_state, i)
                    t4 = clock()
                    by_engine = engines[i].decide(world.state, tick)
                    t5 = clock()
                    by_agent = lookahead[i].decide(our_state, tick)
                    t6 = clock()
                    by_replanning = ours.adaptive_decision(our_state, i)
                    t7 = clock()
                    del t0
                    for name, spent in zip(ONLINE_DECIDERS,
                                           (t2 - t1, t4 - t3, t5 - t4, t6 - t5, t7 - t6),
                                           strict=True):
                        totals[name] += spent
                    moves = {_move(d) for d in (by_recursive, by_iterative, by_engine,
                                                by_agent, by_replanning)}
                    assert len(moves) == 1, (p, seed, tick, i, moves)
                    decisions += 1
                    move = moves.pop()
                    if move == "abandon":
                        world.abandon(i, stopped=True)
                    elif move == "none":
                        world.abandon(i)
                    else:
                        world.act(i, move)
                    if world.done:
                        break
                world.end_tick()
    return {"episodes": episodes, "decisions": decisions,
            "per_decision": {k: v / decisions for k, v in totals.items()}}


def online_table(result: dict[str, Any]) -> str:
    """Markdown: microseconds per Adaptive decision, and GTPyhop's time over each."""
    per = result["per_decision"]
    engine = per["rhtn"]
    lines = [f"{result['decisions']} Adaptive decisions in {result['episodes']} O-RESCHU "
             f"episodes, every one identical across the deciders.", "",
             "| decider | µs per decision | GTPyhop recursive / this |",
             "| --- | ---: | ---: |"]
    for name in ONLINE_DECIDERS:
        lines.append(f"| {name} | {per[name] * 1e6:.1f} | "
                     f"{per['gtpyhop recursive'] / per[name]:.1f}x |")
    lines.append("")
    lines.append(f"Speed-up of rhtn's online engine per decision: "
                 f"{per['gtpyhop recursive'] / engine:.1f}x against GTPyhop's recursive "
                 f"strategy, {per['gtpyhop iterative-bt'] / engine:.1f}x against its iterative "
                 f"backtracking one.")
    return "\n".join(lines)


def _settle() -> None:
    gc.collect()
    gc.freeze()


def main(argv: list[str] | None = None) -> None:
    """Run the benchmark and print Markdown tables for BENCHMARKS.md."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--offline", action="store_true", help="blocks world and grid walks only")
    parser.add_argument("--online", action="store_true", help="O-RESCHU only")
    parser.add_argument("--gridwalk", action="store_true",
                        help="blocks world and grid walks only (no IPC, no O-RESCHU)")
    parser.add_argument("--no-ipc", action="store_true",
                        help="skip gtpyhop-examples' IPC-2020 problems")
    parser.add_argument("--repeat", type=int, default=5, help="runs per problem (best taken)")
    parser.add_argument("--seeds", type=int, default=3, help="instances per size")
    parser.add_argument("--sizes", type=int, nargs="*", default=list(SIZES))
    parser.add_argument("--ps", type=float, nargs="*", default=[0.0, 0.25, 0.5],
                        help="O-RESCHU respawn probabilities")
    parser.add_argument("--episodes", type=int, default=10, help="O-RESCHU seeds per p")
    args = parser.parse_args(argv)
    # GTPyhop's recursive strategy recurses once per todo item: 100 blocks need more stack.
    sys.setrecursionlimit(max(sys.getrecursionlimit(), 50_000))
    # Each part starts with the objects left by the parts before it frozen out of the
    # garbage collector's way, so that their order does not change their figures.
    if not args.online:
        _settle()
        rows = offline(args.repeat, tuple(args.sizes), args.seeds)
        print(offline_table(rows))
        print()
        _settle()
        print(gridwalk_table(gridwalk(args.repeat, args.seeds)))
        print()
        if not args.no_ipc and not args.gridwalk:
            _settle()
            print(ipc_table(ipc(args.repeat)))
            print()
    if not args.offline and not args.gridwalk:
        _settle()
        # Best of --repeat whole runs: the decisions are the same every time.
        runs = [online(tuple(args.ps), args.episodes) for _ in range(max(1, args.repeat // 2))]
        best = min(runs, key=lambda r: r["per_decision"]["rhtn"])
        best["per_decision"] = {k: min(r["per_decision"][k] for r in runs)
                                for k in ONLINE_DECIDERS}
        print(online_table(best))


if __name__ == "__main__":
    main()
