"""Pure speed-ups change nothing: seeded episodes replay the very same history.

Each case below plays seeded episodes and hashes everything that happens in them: after
the start and after every tick, every agent's cell, goal and status and every hazard's
corner, then the measures. The digests were taken before the hazard placement index and
the projected states that share the agents' cells went in; any change to the seeded draws
(placement, respawn coins, the user's goals, fights) or to a decision changes them.
They are meant to change only with a deliberate change of the worlds' semantics.

The digests were taken under SPEC v1's semantics, so each case plays under SPEC v1's
readings (:func:`rhtn.worlds.readings.v1_settings`): that the new code replays the old
histories exactly under them also shows that the readings' parameters, at v1's values,
change nothing else.

The cases are chosen to reach every path of hazard placement: a crowded map where random
tries fail and every valid corner is enumerated, many agents (more protected cells than
a hazard covers, so placement looks cells up instead of scanning agents), MONSTER's dead
monsters, and the plan-based and patient repairs that project many states.
"""

from __future__ import annotations

import hashlib
import json
from typing import Any

import pytest

from rhtn.worlds.episode import Episode
from rhtn.worlds.readings import v1_settings
from rhtn.worlds.simulator import GridWorld

CASES: dict[str, tuple[str, tuple[str, ...], float, range, dict[str, Any], str]] = {
    # name: (world, agents, p, seeds, settings, digest)
    "oreschu, the paper's map": (
        "oreschu", ("compliant", "nonadaptive", "adaptive", "adaptive-plan", "adaptive-wait"),
        0.3, range(6), {},
        "0b16a20b46f1b21836352fbd5e6ec0ba73b6328a30a35921113be79e2d93021c",
    ),
    "oreschu, a crowded map": (
        "oreschu", ("adaptive", "adaptive-plan"), 0.5, range(3),
        {"zones": 32},
        "5a9aa9f775dafd2e3ff5f742bb588e56360e40c6ab44fce22d6d9e597dfad1f7",
    ),
    "oreschu, 60 agents": (
        "oreschu", ("nonadaptive", "adaptive"), 0.4, range(2),
        {"agents": 60, "destinations": 70, "width": 30, "height": 30, "zones": 30},
        "01b3909a19c6b59f424011e6ac933bf5ede914343f6649ca31e805f4694d74e1",
    ),
    "oreschu, wind, energy directive, lookahead 3": (
        "oreschu", ("adaptive", "adaptive-plan", "adaptive-wait"), 0.3, range(3),
        {"wind": 0.1, "energy_directive": True, "lookahead": 3},
        "82c01b02b6f8a2bd0b6d49b0b518bebc0f43fbdb8a21e3317459215038fee60d",
    ),
    "monster": (
        "monster", ("compliant", "nonadaptive", "adaptive", "adaptive-plan"), 0.3, range(6),
        {},
        "b0df6f4bd54c58821852be86ef2c5bf5ae876db12907c2e29f82693e3d1f9ab5",
    ),
}


def history_digest(
    world: str, agents: tuple[str, ...], p: float, seeds: range, settings: dict[str, Any]
) -> str:
    """The sha256 of every tick's cells, goals, statuses and hazards, and the measures."""
    digest = hashlib.sha256()

    def on_tick(sim: GridWorld) -> None:
        snapshot = [sim.tick, list(sim.state.cells), sim.state.goals, sim.status, sim.board.hazards]
        digest.update(json.dumps(snapshot).encode())

    for agent in agents:
        for seed in seeds:
            result = Episode(world, agent, p, seed, **v1_settings(world), **settings).run(
                on_tick=on_tick
            )
            digest.update(json.dumps(result, sort_keys=True).encode())
    return digest.hexdigest()


@pytest.mark.parametrize("name", CASES)
def test_seeded_episodes_replay_the_same_history(name: str) -> None:
    world, agents, p, seeds, settings, digest = CASES[name]
    assert history_digest(world, agents, p, seeds, settings) == digest
