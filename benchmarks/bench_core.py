"""Core benchmark: microseconds per planned action (offline) and per online decision.

Run: ``.venv/bin/python benchmarks/bench_core.py`` (or ``make bench``). Prints a Markdown
table; the figures in BENCHMARKS.md come from it. Each figure is the best of several
repeats, to keep noise from other processes out.

The navigation domain keeps its static map (a set of blocked cells) outside the
per-step state: an action copies a small state object holding the agent's cell and a
reference to the map, so a map of 40,000 cells costs no more per action than one of 10.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

import rhtn


class NavState:
    """Per-step state: the agent's cell and a reference to the (static) map."""

    __slots__ = ("blocked", "x", "y")

    def __init__(self, x: int, y: int, blocked: frozenset[tuple[int, int]]) -> None:
        self.x, self.y, self.blocked = x, y, blocked


def navigation_domain(directive: bool = True) -> rhtn.Domain:
    """A corridor domain: ``reach(goal_x)`` by repeated ``right`` steps, with a directive."""
    d = rhtn.Domain("corridor")

    @d.action
    def right(s: NavState) -> NavState:
        return NavState(s.x + 1, s.y, s.blocked)

    @d.method("reach")
    def navigate_distant(s: NavState, gx: int):
        return [("right",), ("reach", gx)] if gx - s.x >= 2 else None

    @d.method("reach")
    def navigate_close(s: NavState, gx: int):
        return [("right",)] if gx - s.x == 1 else None

    if directive:
        @d.directive("avoid-blocked", description="never stand on a blocked cell")
        def on_blocked(s: NavState, agent: object) -> bool:
            return (s.x, s.y) in s.blocked

        d.repair_state(lambda disc, s, tasks: None)
        d.repair_effect(lambda disc, s, tasks: None)
    return d


def best_of(repeats: int, fn: Callable[[], float]) -> float:
    """The smallest of ``repeats`` measurements."""
    return min(fn() for _ in range(repeats))


def offline_us_per_action(length: int, static_cells: int, repeats: int) -> float:
    """Microseconds per action of ``find_plan`` on a plan of ``length`` actions."""
    d = navigation_domain(directive=False)
    blocked = frozenset((x, 1) for x in range(static_cells))  # row 1: never on the path
    state = NavState(0, 0, blocked)

    def once() -> float:
        t0 = time.perf_counter()
        plan = rhtn.find_plan(d, state, [("reach", length)])
        elapsed = time.perf_counter() - t0
        assert plan is not None and len(plan) == length
        return elapsed * 1e6 / length

    return best_of(repeats, once)


def online_us_per_decision(length: int, static_cells: int, repeats: int) -> float:
    """Microseconds per Adaptive decision (decompose, check directive twice, commit)."""
    d = navigation_domain()
    blocked = frozenset((x, 1) for x in range(static_cells))

    def once() -> float:
        state = NavState(0, 0, blocked)
        agent = rhtn.Agent(d, rhtn.Adaptive(), name=0, tasks=[("reach", length)])
        t0 = time.perf_counter()
        for _ in range(length):
            decision = agent.decide(state)
            state = NavState(state.x + 1, 0, blocked)  # the environment executes the step
        elapsed = time.perf_counter() - t0
        assert decision.action == ("right",) and agent.idle
        return elapsed * 1e6 / length

    return best_of(repeats, once)


def main() -> None:
    """Print the benchmark table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--length", type=int, default=20_000, help="plan length")
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    print("| measure | 10 static cells | 40,000 static cells |")
    print("| --- | --- | --- |")
    small = offline_us_per_action(args.length, 10, args.repeats)
    large = offline_us_per_action(args.length, 40_000, args.repeats)
    print(f"| offline find_plan, us per planned action | {small:.2f} | {large:.2f} |")
    small = online_us_per_decision(args.length, 10, args.repeats)
    large = online_us_per_decision(args.length, 40_000, args.repeats)
    print(f"| online Adaptive decision, us per decision | {small:.2f} | {large:.2f} |")
    long_plan = offline_us_per_action(100_000, 10, 1)
    print(f"| offline, 100,000-action plan, us per action | {long_plan:.2f} | |")


if __name__ == "__main__":
    main()
