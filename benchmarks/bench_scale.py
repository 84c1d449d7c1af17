"""Whole-episode cost at scale: agents x zones x grid, per decision and per unit of work.

O-RESCHU episodes with Adaptive agents at p = 0.1 (the paper's other settings: energy 38,
2 x 2 zones with a gap of 1, 200 ticks at most), at the six corners

    {5, 1,000 agents} x {10 zones on 100 x 100, 10 zones on 500 x 500, 1,000 zones on 500 x 500}

(with as many destinations as agents, at least the paper's 7). For each corner it gives,
from the CPU time of whole episodes (``time.process_time``):

- us per decision: the agents' ``decide`` calls alone, wall-clock time as
  ``run_episode(..., timed=True)`` measures it (so it grows with the machine's load);
- us per agent-decision: the whole episode's CPU over its decisions;
- us per unit of work: the whole episode's CPU over its decisions plus its zone
  respawns (a zone that moved at the end of a tick), the figure that should not depend
  on the corner;

and the corners' ratio, the largest per-unit figure over the smallest. It also times one
placement try (:meth:`~rhtn.worlds.grid.Board.fits` at a random corner of a 500 x 500
map with 1,000 zones) with 5 and with 1,000 agents' cells protected, looked up in the
simulator's index (:func:`~rhtn.worlds.grid.occupied`) and scanned one by one as a
plain tuple (the way every try went before the index). The corners take
turns within each of ``--repeat`` rounds (so load from other work on the machine hits
them alike) and the best round of each counts. Run:
``.venv/bin/python benchmarks/bench_scale.py``; it prints a Markdown table.
"""

from __future__ import annotations

import argparse
import os
import random
import sys
import time
from collections.abc import Collection
from dataclasses import dataclass

from rhtn.worlds.episode import Episode
from rhtn.worlds.grid import Board, Cell, lay_out, occupied
from rhtn.worlds.simulator import GridWorld

P = 0.1


@dataclass(frozen=True)
class Corner:
    """One corner of the table: how many agents and zones, on how large a square grid."""

    agents: int
    zones: int
    side: int

    @property
    def label(self) -> str:
        """``"1,000 agents, 10 zones, 500 x 500"``."""
        return f"{self.agents:,} agents, {self.zones:,} zones, {self.side} x {self.side}"


CORNERS = tuple(
    Corner(agents, zones, side)
    for agents in (5, 1000)
    for zones, side in ((10, 100), (10, 500), (1000, 500))
)


@dataclass
class Cost:
    """What a corner's episodes cost: CPU seconds, decisions and respawns, summed."""

    seconds: float = 0.0
    deciding: float = 0.0
    decisions: int = 0
    respawns: int = 0

    def per_decision(self) -> float:
        """Microseconds per ``decide`` call."""
        return 1e6 * self.deciding / self.decisions

    def per_agent_decision(self) -> float:
        """Whole-episode microseconds per agent-decision."""
        return 1e6 * self.seconds / self.decisions

    def per_unit(self) -> float:
        """Whole-episode microseconds per unit of work (a decision or a respawn)."""
        return 1e6 * self.seconds / (self.decisions + self.respawns)


def run_corner(corner: Corner, seeds: range) -> Cost:
    """Play one episode per seed at ``corner`` and add up its cost."""
    cost = Cost()
    for seed in seeds:
        episode = Episode(
            "oreschu", "adaptive", P, seed, timed=True, agents=corner.agents,
            destinations=max(7, corner.agents), zones=corner.zones, width=corner.side,
            height=corner.side,
        )
        moved = _RespawnCounter()
        started = time.process_time()
        result = episode.run(on_tick=moved)
        cost.seconds += time.process_time() - started
        cost.deciding += result["decision_seconds"]
        cost.decisions += result["decision_count"]
        cost.respawns += moved.count
    return cost


class _RespawnCounter:
    """An ``on_tick`` hook counting the zones whose corner changed since the last tick.

    Its own cost (one comparison per zone and tick) is inside the timed episode, and is
    small beside a respawn's.
    """

    def __init__(self) -> None:
        self.count = 0
        self._last: list[object] | None = None

    def __call__(self, world: GridWorld) -> None:
        now = list(world.board.hazards)
        if self._last is not None:
            self.count += sum(a != b for a, b in zip(self._last, now, strict=True))
        self._last = now


def placement_try(board: Board, protected: Collection[Cell], tries: int) -> float:
    """Microseconds per :meth:`Board.fits` call at seeded random corners of ``board``."""
    rng = random.Random(0)
    span_x, span_y = board.width - board.size + 1, board.height - board.size + 1
    corners = [(int(rng.random() * span_x), int(rng.random() * span_y)) for _ in range(tries)]
    fits = board.fits
    started = time.process_time()
    for x, y in corners:
        fits(x, y, protected)
    return 1e6 * (time.process_time() - started) / tries


def placement_table(repeat: int, tries: int = 100_000) -> dict[str, float]:
    """The best of ``repeat`` rounds of :func:`placement_try` for each way and agent count."""
    rng = random.Random(1)
    board = lay_out(rng, width=500, height=500, goals=7, hazards=1000, size=2, gap=1,
                    what="zones", settings="zones")
    ways: dict[str, Collection[Cell]] = {}
    for agents in (5, 1000):
        cells = [(int(rng.random() * 500), int(rng.random() * 500)) for _ in range(agents)]
        ways[f"index, {agents:,} agents"] = occupied(cells)
        ways[f"scan, {agents:,} agents"] = tuple(set(cells))
    best: dict[str, float] = {}
    for _ in range(repeat):
        for name, protected in ways.items():
            us = placement_try(board, protected, tries)
            best[name] = min(us, best.get(name, us))
    return best


def main() -> None:
    """Time every corner and print the table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3, help="rounds; the best counts")
    parser.add_argument("--few", type=int, default=40,
                        help="episodes (seeds 0..N-1) at each 5-agent corner")
    parser.add_argument("--many", type=int, default=1,
                        help="episodes at each 1,000-agent corner")
    args = parser.parse_args()
    best: dict[Corner, Cost] = {}
    for _ in range(args.repeat):
        for corner in CORNERS:
            seeds = range(args.few if corner.agents < 100 else args.many)
            cost = run_corner(corner, seeds)
            if corner not in best or cost.seconds < best[corner].seconds:
                best[corner] = cost
    print(f"O-RESCHU, Adaptive, p = {P}; {os.cpu_count()} CPUs; best of {args.repeat}; "
          f"load {os.getloadavg()[0]:.2f}; Python {sys.version.split()[0]}")  # fmt: skip
    print()
    print("| corner | decisions | respawns | us / decision (wall) | us / agent-decision "
          "| us / unit of work |")  # fmt: skip
    print("| --- | ---: | ---: | ---: | ---: | ---: |")
    for corner, cost in best.items():
        print(
            f"| {corner.label} | {cost.decisions:,} | {cost.respawns:,} | "
            f"{cost.per_decision():.1f} | {cost.per_agent_decision():.1f} | "
            f"{cost.per_unit():.1f} |"
        )
    units = [cost.per_unit() for cost in best.values()]
    print()
    print(f"corners' ratio (largest / smallest us per unit of work): "
          f"{max(units) / min(units):.2f}")  # fmt: skip
    print()
    print("| placement try (500 x 500, 1,000 zones) | us per try |")
    print("| --- | ---: |")
    for name, us in placement_table(args.repeat).items():
        print(f"| {name} | {us:.3f} |")


if __name__ == "__main__":
    main()
