"""A sweep in its own process, for the tests of sweeps sharing one results file.

    python tests/lab/sweep_worker.py OUT EPISODES DELAY [GO_FILE]

Runs a serial sweep of one O-RESCHU cell with an episode function that sleeps ``DELAY``
seconds (a stand-in for a real, slower episode), one episode per chunk, after waiting
for ``GO_FILE`` to exist (so that several workers start at once; each first leaves a
``ready-PID`` file beside it). Prints the number of episodes this process ran.
"""

from __future__ import annotations

import os
import random
import sys
import time
from pathlib import Path


def slow_episode(world, agent, p, seed, **config):
    """Deterministic numbers from the seed, after a pause."""
    time.sleep(float(sys.argv[3]))
    rng = random.Random(f"{seed}:{agent}:{p}")
    return {"ticks": rng.randrange(1, 200), "goals": rng.randrange(6),
            "penalty": rng.randrange(300), "discrepancies": rng.randrange(8)}  # fmt: skip


def main() -> None:
    """Run the sweep described by the command line."""
    from rhtn.lab.grid import Grid
    from rhtn.lab.sweep import run_sweep

    out, episodes = sys.argv[1], int(sys.argv[2])
    if len(sys.argv) > 4:
        go = Path(sys.argv[4])
        go.with_name(f"ready-{os.getpid()}").touch()  # imported, at the start line
        while not go.exists():
            time.sleep(0.01)
    grid = Grid(("oreschu",), ("adaptive",), (0.0,), episodes, base_seed=5)
    result = run_sweep(grid, out, backend="serial", chunk=1, episode_fn=slow_episode)
    print(result.ran, flush=True)


if __name__ == "__main__":
    main()
