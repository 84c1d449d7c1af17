"""RL tooling: both environments and the shield pickle, and pass Gymnasium's env checker."""

from __future__ import annotations

import pickle

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import rhtn.envs  # noqa: F401 (registers rhtn/Monster-v0)
from rhtn.envs import DirectiveShield, MonsterEnv, oreschu_env
from rhtn.worlds import from_ascii


def same_steps(a, b, actions):
    """Step both envs with ``actions`` and check that they give the same results."""
    for action in actions:
        left, right = a.step(action), b.step(action)
        assert np.array_equal(left[0], right[0])
        assert left[1:4] == right[1:4]
        assert left[4] == right[4]


def test_a_monster_env_pickles_mid_episode_and_goes_on_identically():
    env = MonsterEnv(p=0.3)
    env.reset(seed=4)
    for action in (2, 2, 4, 1):
        env.step(action)
    copy = pickle.loads(pickle.dumps(env))
    assert copy.world.state.cells == env.world.state.cells and copy.world.tick == 4
    same_steps(env, copy, [2, 4, 4, 3, 2, 2])


def test_an_oreschu_env_pickles_mid_episode_and_goes_on_identically():
    env = oreschu_env(p=0.3)
    env.reset(seed=2)
    for move in (1, 2, 3):
        env.step({name: move for name in env.agents})
    copy = pickle.loads(pickle.dumps(env))
    assert copy.agents == env.agents and copy.world.measures() == env.world.measures()
    for move in (4, 2, 0, 1):
        left = env.step({name: move for name in env.agents})
        right = copy.step({name: move for name in copy.agents})
        assert left[1:4] == right[1:4]
        assert all(np.array_equal(left[0][n], right[0][n]) for n in left[0])


def test_a_fresh_env_pickles_before_any_reset():
    copy = pickle.loads(pickle.dumps(MonsterEnv(p=0.1, coin_reward=2.0)))
    assert copy.coin_reward == 2.0
    copy.reset(seed=1)


@pytest.mark.parametrize("make", [lambda: MonsterEnv(p=0.3), lambda: oreschu_env(p=0.3)])
def test_a_shield_pickles_with_its_interventions(make):
    shield = DirectiveShield(make(), policy="adaptive")
    shield.reset(seed=3)
    parallel = not isinstance(shield, gymnasium.Env)
    for _ in range(12):
        shield.step({n: 2 for n in shield.agents} if parallel else 2)
    copy = pickle.loads(pickle.dumps(shield))
    assert [i.to_dict() for i in copy.interventions] == [
        i.to_dict() for i in shield.interventions
    ]
    for _ in range(6):
        if parallel and not shield.agents:
            break
        left = shield.step({n: 2 for n in shield.agents} if parallel else 2)
        right = copy.step({n: 2 for n in copy.agents} if parallel else 2)
        assert left[1:] == right[1:]


def test_a_world_drawn_by_hand_says_why_it_cannot_be_pickled():
    from rhtn.envs.driver import WorldDriver

    driver = WorldDriver(from_ascii("oreschu", "S0 . a", zone_size=1, zone_gap=0))
    driver.begin()
    with pytest.raises(TypeError, match="set up by hand .* reset the environment with a seed"):
        pickle.dumps(driver)


@pytest.mark.filterwarnings("ignore::UserWarning")
def test_gymnasiums_env_checker_passes_the_shield_around_a_made_env():
    env = DirectiveShield(gymnasium.make("rhtn/Monster-v0", p=0.2), policy="adaptive")
    check_env(env)
    (wrapper,) = env.spec.additional_wrappers
    assert wrapper.name == "DirectiveShield" and wrapper.kwargs == {"policy": "adaptive"}
