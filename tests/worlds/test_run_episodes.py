"""run_episodes: one world reset from each seed plays exactly run_episode's episodes."""

from __future__ import annotations

import pytest

import rhtn
from rhtn.errors import ConfigError
from rhtn.lab.executors import run_chunk
from rhtn.lab.grid import Grid
from rhtn.worlds.episode import run_episode, run_episodes
from rhtn.worlds.readings import world_readings
from rhtn.worlds.registry import BUILTIN_WORLDS
from rhtn.worlds.variants import BUILTIN_VARIANTS

WORLDS = [info.name for info in BUILTIN_WORLDS]
# Out of order and repeated: an episode must not depend on the ones played before it.
SEEDS = [4, 0, 4, 2]


def _one_by_one(world, agent, p, seeds, **options):
    return [run_episode(world, agent, p, seed, **options) for seed in seeds]


@pytest.mark.parametrize("world", WORLDS)
@pytest.mark.parametrize("agent", [v.name for v in BUILTIN_VARIANTS])
def test_every_variant_plays_the_same_episodes_on_one_world(world, agent):
    assert run_episodes(world, agent, 0.3, SEEDS) == _one_by_one(world, agent, 0.3, SEEDS)


def _readings():
    for world in WORLDS:
        for name, reading in world_readings(world).items():
            for value in reading.values[1:]:
                yield world, {name: value}
        yield world, {"lookahead": 3}
        yield world, {"gap": 0}


@pytest.mark.parametrize("world, settings", list(_readings()),
                         ids=lambda x: x if isinstance(x, str) else ",".join(map(str, x.items())))
def test_every_reading_plays_the_same_episodes_on_one_world(world, settings):
    for agent in ("compliant", "adaptive"):
        assert (run_episodes(world, agent, 0.3, SEEDS, **settings)
                == _one_by_one(world, agent, 0.3, SEEDS, **settings))


def test_kept_records_and_decisions_are_each_episodes_own():
    together = run_episodes("monster", "adaptive", 0.2, [1, 0], record=True, decisions=True)
    apart = _one_by_one("monster", "adaptive", 0.2, [1, 0], record=True, decisions=True)
    assert together == apart
    assert together[0]["records"] != together[1]["records"]


def test_it_is_offered_beside_run_episode():
    assert rhtn.run_episodes is run_episodes
    assert rhtn.worlds.run_episodes is run_episodes


def test_no_seeds_play_nothing_but_the_configuration_is_still_checked():
    assert run_episodes("oreschu", "adaptive", 0.1, []) == []
    with pytest.raises(ConfigError, match="zones"):
        run_episodes("oreschu", "adaptive", 0.1, [], zones=-1)


def test_a_trace_is_refused_since_each_episode_would_overwrite_the_last(tmp_path):
    with pytest.raises(ConfigError, match="give trace to run_episode, one seed at a time"):
        run_episodes("oreschu", "adaptive", 0.1, [0, 1], trace=tmp_path / "t.jsonl")
    assert not (tmp_path / "t.jsonl").exists()


@pytest.mark.parametrize("seeds", [3, "12"])
def test_seeds_must_be_a_sequence_of_seeds(seeds):
    with pytest.raises(ConfigError, match="seeds must be a sequence of seeds"):
        run_episodes("oreschu", "adaptive", 0.1, seeds)


def test_a_bad_seed_is_named_before_any_episode_is_played():
    with pytest.raises(ConfigError, match="the seed must be a non-negative integer, not -1"):
        run_episodes("oreschu", "adaptive", 0.1, [0, -1])


def _per_episode(world, agent, p, seed, **config):
    """rhtn.run_episode under another name: the chunk plays it one episode at a time."""
    return run_episode(world, agent, p, seed, **config)


def test_a_chunk_across_cells_stores_the_same_rows_either_way():
    grid = Grid(("oreschu", "monster"), ("compliant", "adaptive"), (0.0, 0.3), 3, 5)
    specs = list(grid.specs())[4:20]  # starts and ends inside a cell, spans six cells
    hashes = {"oreschu": "a", "monster": "b"}
    overrides = {"oreschu": {"zones": 4}}
    assert (run_chunk(run_episode, specs, hashes, overrides)
            == run_chunk(_per_episode, specs, hashes, overrides))
