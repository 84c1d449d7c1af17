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
_bound_spec = importlib.util.spec_from_file_location("engine_bound", _PATH.with_name(
    "engine_bound.py"))
engine_bound = importlib.util.module_from_spec(_bound_spec)  # type: ignore[arg-type]
_bound_spec.loader.exec_module(engine_bound)  # type: ignore[union-attr]

PROBABILITIES = [round(0.05 * k, 2) for k in range(11)]


# SPEC v2's defaults, then two non-default readings: SPEC v1's (vertical first, a
# covered destination not abandoned) and another tie order with another step order.
READINGS = {
    "defaults": {},
    "spec-v1": {"step_order": "vertical", "abandon_covered_goal": False},
    "ties-lrud-alternate": {"repair_ties": "left-right-up-down", "step_order": "alternate"},
}


@pytest.mark.parametrize("readings", list(READINGS))
@pytest.mark.parametrize("world", ["oreschu", "monster"])
@pytest.mark.parametrize("agent", ["compliant", "nonadaptive", "adaptive"])
def test_run_episode_and_the_direct_loop_agree_on_seeded_episodes(world, agent, readings):
    settings = READINGS[readings]
    differ = []
    for seed in range(110 if settings else 200):
        p = PROBABILITIES[seed % 11]
        planned = run_episode(world, agent, p, seed, **settings)
        direct = direct_loop.direct_episode(world, agent, p, seed, **settings)
        if planned != direct:
            differ.append((seed, planned, direct))
    assert not differ, differ[:3]


def test_the_readings_change_what_the_episodes_do():
    # Otherwise the agreement above would say nothing about the readings.
    for name, settings in READINGS.items():
        if settings:
            results = [run_episode("oreschu", "adaptive", 0.0, seed, **settings)
                       for seed in range(20)]
            defaults = [run_episode("oreschu", "adaptive", 0.0, seed) for seed in range(20)]
            assert results != defaults, name


def test_the_direct_loop_refuses_a_reading_it_does_not_write_out():
    with pytest.raises(ValueError, match="does not follow repair_stay=True"):
        direct_loop.direct_episode("oreschu", "adaptive", repair_stay=True)
    with pytest.raises(ValueError, match="does not follow step_order='random'"):
        direct_loop.direct_episode("oreschu", "adaptive", step_order="random")


def test_the_direct_loop_refuses_an_unknown_agent():
    with pytest.raises(ValueError, match="unknown agent 'brave'"):
        direct_loop.direct_episode("oreschu", "brave")


@pytest.mark.parametrize("world", ["oreschu", "monster"])
@pytest.mark.parametrize("agent", ["compliant", "nonadaptive", "adaptive"])
def test_the_engine_bound_plays_the_same_episodes(world, agent):
    # benchmarks/engine_bound.py: the direct loop deciding through the domain's own calls.
    for seed in range(110):
        p = PROBABILITIES[seed % 11]
        assert engine_bound.bound_episode(world, agent, p, seed) == run_episode(
            world, agent, p, seed), (world, agent, p, seed)


@pytest.mark.parametrize("readings", list(READINGS))
@pytest.mark.parametrize("world", ["oreschu", "monster"])
@pytest.mark.parametrize("agent", ["compliant", "nonadaptive", "adaptive"])
def test_the_direct_loop_on_one_simulator_plays_each_seeds_episode(world, agent, readings):
    # direct_episodes: the floor for an engine that builds its world once per cell.
    settings = READINGS[readings]
    seeds = [7, 0, 7, 3, 12]
    assert direct_loop.direct_episodes(world, agent, 0.25, seeds, **settings) == [
        direct_loop.direct_episode(world, agent, 0.25, seed, **settings) for seed in seeds]
