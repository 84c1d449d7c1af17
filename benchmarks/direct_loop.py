"""The reference floor: the worlds' simulators driven by a plain loop, no planner, no directives.

:func:`direct_episode` plays one episode with the three agent variants' behaviour written
out by hand, under SPEC version 2: step towards the goal (the larger remaining distance
first, vertical on a tie); Compliant always takes that step; Nonadaptive gives up its
goal when it stands in a hazard or the step would enter one; Adaptive, in that case,
gives up a goal whose cell lies under a hazard, and otherwise takes the safe move closest
to the goal instead (ties: up, down, left, right), stopping when there is none. It
returns the same measures as :func:`rhtn.run_episode`, so a test pins the HTN-driven
worlds to it, and the sweep's benchmark uses it as the floor.

It follows three of SPEC section 5's readings when they are given as settings:
``step_order`` (every value but ``random``), ``abandon_covered_goal`` and
``repair_ties`` (the two fixed orders); any other reading away from its default raises
ValueError, since the loop does not write it out.

Run it to time both: ``.venv/bin/python benchmarks/direct_loop.py``.
"""

from __future__ import annotations

import argparse
import time
from typing import Any

from rhtn.worlds.readings import ALTERNATE, HORIZONTAL, LARGER, TIE_STEPS, VERTICAL, world_readings
from rhtn.worlds.registry import make_config, world_named
from rhtn.worlds.simulator import ACTIVE

AGENTS = ("compliant", "nonadaptive", "adaptive")
DELTA = {"up": (0, -1), "down": (0, 1), "left": (-1, 0), "right": (1, 0)}
# The readings this loop writes out; the values of step_order it follows.
FOLLOWED = ("step_order", "abandon_covered_goal", "repair_ties")
ORDERS = (LARGER, VERTICAL, HORIZONTAL, ALTERNATE)


def _check_readings(world: str, config: Any) -> None:
    """Refuse a reading the loop does not write out, so it never silently differs."""
    for name, reading in world_readings(world).items():
        value = getattr(config, name)
        if name not in FOLLOWED and value != reading.default:
            raise ValueError(f"the direct loop does not follow {name}={value!r}")
    if config.step_order not in ORDERS:
        raise ValueError(f"the direct loop does not follow step_order={config.step_order!r}")
    if config.repair_ties not in TIE_STEPS:
        raise ValueError(f"the direct loop does not follow repair_ties={config.repair_ties!r}")


def direct_episode(world: str, agent: str, p: float = 0.0, seed: int = 0, **config: Any) -> dict:
    """One episode of ``world`` with ``agent``'s behaviour as a plain loop; its measures."""
    return _play(_simulator(world, agent, p, config), agent, seed)


def direct_episodes(
    world: str, agent: str, p: float, seeds: list[int], **config: Any
) -> list[dict]:
    """:func:`direct_episode` for each seed, on one simulator built once and reset from each
    seed, as :func:`rhtn.worlds.episode.run_episodes` plays a sweep's cell: the floor for
    an engine that builds its world once per cell."""
    sim = _simulator(world, agent, p, config)
    return [_play(sim, agent, seed) for seed in seeds]


def _simulator(world: str, agent: str, p: float, config: dict[str, Any]) -> Any:
    """``world``'s simulator for ``p`` and ``config``, its readings checked, not yet reset."""
    if agent not in AGENTS:
        raise ValueError(f"unknown agent {agent!r}")
    settings = make_config(world, p=p, **config)
    _check_readings(world, settings)
    return world_named(world).simulator(settings)


def _play(sim: Any, agent: str, seed: int) -> dict:
    """Reset ``sim`` from ``seed`` and play its episode to the end; the measures."""
    settings = sim.config
    order = settings.step_order
    steps = [(name, *DELTA[name]) for name in TIE_STEPS[settings.repair_ties]]
    abandons_covered = settings.abandon_covered_goal
    sim.reset(seed)
    board = sim.board
    hazard_at = board.hazard_at
    goal_cells = board.goal_cells
    width, height = board.width, board.height
    status = sim.status
    heeds = agent != "compliant"
    adaptive = agent == "adaptive"
    while not sim.done:
        for i in range(len(status)):
            if status[i] != ACTIVE:
                continue
            state = sim.state
            x, y = state.cells[i]
            gx, gy = goal_cells[state.goals[i]]
            # A shortest path; with both distances left, the step order picks the axis.
            ddx, ddy = gx - x, gy - y
            if ddx and ddy:
                if order == LARGER:
                    vertical = abs(ddy) >= abs(ddx)
                elif order == ALTERNATE:
                    vertical = (x + y) % 2 == 0
                else:
                    vertical = order == VERTICAL
            else:
                vertical = ddy != 0
            move = ("down" if ddy > 0 else "up") if vertical else ("right" if ddx > 0 else "left")
            if heeds:
                dx, dy = DELTA[move]
                if hazard_at[y][x] is not None or hazard_at[y + dy][x + dx] is not None:
                    covered = hazard_at[gy][gx] is not None
                    if not adaptive or (abandons_covered and covered):
                        sim.abandon(i)
                        continue
                    move = None
                    best = 0
                    for name, dx, dy in steps:
                        nx, ny = x + dx, y + dy
                        if 0 <= nx < width and 0 <= ny < height and hazard_at[ny][nx] is None:
                            distance = abs(gx - nx) + abs(gy - ny)
                            if move is None or distance < best:
                                move, best = name, distance
                    if move is None:
                        sim.abandon(i, stopped=True)
                        continue
            sim.act(i, move)
            if sim.done:
                break
        sim.end_tick()
    return {
        "domain": sim.name,
        "agent": agent,
        "p": sim.config.p,
        "seed": seed,
        "ticks": sim.tick,
        **sim.measures(),
    }


def _time(fn: Any, world: str, agent: str, episodes: int, repeat: int) -> float:
    """Episodes per second of ``fn`` over the paper's 11 probabilities, best of ``repeat``."""
    probabilities = [round(0.05 * k, 2) for k in range(11)]
    best = 0.0
    for _ in range(repeat):
        started = time.perf_counter()
        for p in probabilities:
            for seed in range(episodes):
                fn(world, agent, p, seed)
        best = max(best, len(probabilities) * episodes / (time.perf_counter() - started))
    return best


def main() -> None:
    """Print episodes per second, serially, for both worlds and the three agents."""
    from rhtn.worlds.episode import run_episode

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=100, help="episodes per p")
    parser.add_argument("--repeat", type=int, default=3, help="best of this many runs")
    args = parser.parse_args()
    print("| world | agent | run_episode, episodes/s | direct loop, episodes/s | ratio |")
    print("| --- | --- | --- | --- | --- |")
    total = 0.0
    for world in ("oreschu", "monster"):
        for agent in AGENTS:
            planned = _time(run_episode, world, agent, args.episodes, args.repeat)
            direct = _time(direct_episode, world, agent, args.episodes, args.repeat)
            total += 11 * 100 / planned
            print(f"| {world} | {agent} | {planned:,.0f} | {direct:,.0f} | "
                  f"{direct / planned:.2f} |")
    print(f"\nThe paper's 6,600 episodes through run_episode, serially: {total:.1f} s")


if __name__ == "__main__":
    main()
