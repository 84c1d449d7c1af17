"""Observations: the grid as 0/1 layers, drawn here as the maps they come from."""

from __future__ import annotations

import numpy as np

from rhtn.envs.observations import (
    MONSTER_LAYERS,
    ORESCHU_LAYERS,
    layer_space,
    monster_observation,
    oreschu_observation,
    oreschu_observations,
)
from rhtn.worlds.ascii import from_ascii

# Agents 0 and 1 share the start, agent 2 sits on destination c; red zone 0 covers b.
THREE_UAVS = """
S01 .  .  .
.   .  #b #
.   .  #  #
a   .  2c .
"""


def layer(text):
    """A drawn layer: '1' for 1.0, '.' for 0.0."""
    return np.array([[1.0 if ch == "1" else 0.0 for ch in row.split()]
                     for row in text.strip().splitlines()], dtype=np.float32)


def test_oreschu_layers_show_own_cell_others_red_zones_and_own_destination():
    world = from_ascii("oreschu", THREE_UAVS)
    obs = oreschu_observation(world, 1)
    assert ORESCHU_LAYERS == ("own", "others", "red_zones", "destination")
    assert obs.shape == (4, 4, 4) and obs.dtype == np.float32
    assert np.array_equal(obs[0], layer("1 . . .\n. . . .\n. . . .\n. . . ."))
    # Agent 0 shares agent 1's cell, so the others' layer marks it too.
    assert np.array_equal(obs[1], layer("1 . . .\n. . . .\n. . . .\n. . 1 ."))
    assert np.array_equal(obs[2], layer(". . . .\n. . 1 1\n. . 1 1\n. . . ."))
    assert np.array_equal(obs[3], layer(". . . .\n. . 1 .\n. . . .\n. . . ."))


def test_an_agent_alone_on_its_cell_is_not_among_the_others():
    world = from_ascii("oreschu", THREE_UAVS)
    obs = oreschu_observation(world, 2)
    assert np.array_equal(obs[0], layer(". . . .\n. . . .\n. . . .\n. . 1 ."))
    assert np.array_equal(obs[1], layer("1 . . .\n. . . .\n. . . .\n. . . ."))
    assert np.array_equal(obs[3], obs[0])  # it stands on its destination, c


def test_several_observations_at_once_equal_one_at_a_time():
    world = from_ascii("oreschu", THREE_UAVS)
    together = oreschu_observations(world, [2, 0])
    assert list(together) == [2, 0]
    for agent, obs in together.items():
        assert np.array_equal(obs, oreschu_observation(world, agent))
    assert together[0] is not together[2]


def test_monster_layers_show_npc_monsters_goal_and_gold_left():
    world = from_ascii("monster", """
    S0 .  .  .
    .  .  #a #
    .  .  #  #
    b  .  .  c
    """, goals={0: "c"})
    world.coins[0] = 0  # as if a's gold had been taken
    obs = monster_observation(world)
    assert MONSTER_LAYERS == ("npc", "monsters", "goal", "gold")
    assert np.array_equal(obs[0], layer("1 . . .\n. . . .\n. . . .\n. . . ."))
    assert np.array_equal(obs[1], layer(". . . .\n. . 1 1\n. . 1 1\n. . . ."))
    assert np.array_equal(obs[2], layer(". . . .\n. . . .\n. . . .\n. . . 1"))
    assert np.array_equal(obs[3], layer(". . . .\n. . . .\n. . . .\n1 . . 1"))


def test_the_layer_space_holds_every_observation_of_its_grid():
    world = from_ascii("oreschu", THREE_UAVS)
    space = layer_space(len(ORESCHU_LAYERS), 4, 4)
    assert space.shape == (4, 4, 4) and space.dtype == np.float32
    assert all(oreschu_observation(world, i) in space for i in range(3))


def test_the_fast_observations_are_the_registry_layers_painted():
    from rhtn.envs.world import observe
    from rhtn.worlds import Monster, Oreschu
    from rhtn.worlds.registry import MONSTER, ORESCHU

    for p, seed in ((0.0, 1), (0.3, 4)):
        oreschu = Oreschu(p=p)
        oreschu.reset(seed)
        oreschu.step(["down", "right", "up", "left", "stay"])
        painted = observe(ORESCHU, oreschu)
        for agent in range(5):
            assert (oreschu_observation(oreschu, agent) == painted[agent]).all()
        monster = Monster(p=p)
        monster.reset(seed)
        monster.step(["right"])
        assert (monster_observation(monster) == observe(MONSTER, monster)[0]).all()
