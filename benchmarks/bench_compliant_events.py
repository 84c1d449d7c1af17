"""What recording Compliant's ignored D-discrepancies costs: 480 episodes, with and without.

    PYTHONPATH=src python benchmarks/bench_compliant_events.py

Compliant decisions check every directive on s and on a0(s) so that their events show
the violations they walk into (``ignored``). This plays the same 480 Compliant episodes
(both worlds, p = 0 to 0.5, 40 seeds) with that recording switched off and on, side by
side, best of four, and prints the ratio. The measures are the same either way.
"""

from __future__ import annotations

import time

from rhtn.rebel.agent import Agent
from rhtn.worlds.episode import run_episode

PS = (0.0, 0.1, 0.2, 0.3, 0.4, 0.5)
SEEDS = range(40)


def sweep() -> tuple[float, list[dict[str, object]]]:
    """Seconds for the 480 episodes, and their results."""
    started = time.perf_counter()
    results = [
        run_episode(world, "compliant", p, seed)
        for world in ("oreschu", "monster") for p in PS for seed in SEEDS
    ]
    return time.perf_counter() - started, results


def main() -> None:
    """Print the best time of four runs with and without the recording, and the ratio."""
    recording = Agent._record_ignored
    times: dict[str, list[float]] = {"without": [], "with": []}
    outcomes = {}
    for _ in range(4):
        Agent._record_ignored = lambda self, state, found, events: None  # type: ignore[method-assign]
        seconds, outcomes["without"] = sweep()
        times["without"].append(seconds)
        Agent._record_ignored = recording  # type: ignore[method-assign]
        seconds, outcomes["with"] = sweep()
        times["with"].append(seconds)
    assert outcomes["with"] == outcomes["without"], "the recording changed a measure"
    off, on = min(times["without"]), min(times["with"])
    print(f"480 Compliant episodes: {off:.3f} s without recording, {on:.3f} s with; "
          f"ratio {on / off:.3f}")


if __name__ == "__main__":
    main()
