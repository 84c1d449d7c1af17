"""The reference check: the HTN-driven worlds and the plain loop give identical measures."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

from rhtn.worlds import run_episode

_PATH = Path(__file__).parents[2] / "benchmarks" / "direct_loop.py"
_spec = importlib.util.spec_from_file_location("direct_loop", _PATH)
direct_loop = importlib.util.module_from_spec(_spec)  # type: ignore[arg-type]
_spec.loader.exec_module(direct_loop)  # type: ignore[union-attr]

PROBABILITIES = [round(0.05 * k, 2) for k in range(11)]


@pytest.mark.parametrize("world", ["oreschu", "monster"])
@pytest.mark.parametrize("agent", ["compliant", "nonadaptive", "adaptive"])
def test_run_episode_and_the_direct_loop_agree_on_200_seeded_episodes(world, agent):
    differ = []
    for seed in range(200):
        p = PROBABILITIES[seed % 11]
        planned = run_episode(world, agent, p, seed)
        direct = direct_loop.direct_episode(world, agent, p, seed)
        if planned != direct:
            differ.append((seed, planned, direct))
    assert not differ, differ[:3]


def test_the_direct_loop_refuses_an_unknown_agent():
    with pytest.raises(ValueError, match="unknown agent 'brave'"):
        direct_loop.direct_episode("oreschu", "brave")
