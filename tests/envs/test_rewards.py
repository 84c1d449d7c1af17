"""The environments' rewards pay for reaching goals, with the costs reported apart."""

from __future__ import annotations

import numpy as np
import pytest

from rhtn.envs import MonsterEnv, oreschu_env
from rhtn.errors import ConfigError
from rhtn.worlds.grid import MOVES

SEEDS = range(8)


def towards(cell, target) -> int:
    """The action of the move that closes the larger gap first (0 when there)."""
    dx, dy = target[0] - cell[0], target[1] - cell[1]
    if abs(dy) >= abs(dx) and dy:
        return MOVES.index("down" if dy > 0 else "up")
    if dx:
        return MOVES.index("right" if dx > 0 else "left")
    return 0


def oreschu_score(chooser, **rewards) -> float:
    total = 0.0
    for seed in SEEDS:
        env = oreschu_env(p=0.2, **rewards)
        _, infos = env.reset(seed=seed)
        rng = np.random.default_rng(seed)
        while env.agents:
            actions = {name: chooser(env, name, infos[name], rng) for name in env.agents}
            _, got, _, _, infos = env.step(actions)
            total += sum(got.values())
    return total


def monster_score(chooser, **rewards) -> float:
    total = 0.0
    for seed in SEEDS:
        env = MonsterEnv(p=0.2, **rewards)
        _, info = env.reset(seed=seed)
        rng = np.random.default_rng(seed)
        done = False
        while not done:
            _, got, terminated, truncated, info = env.step(chooser(env, None, info, rng))
            total += got
            done = terminated or truncated
    return total


def stay(env, name, info, rng) -> int:
    return 0


def random_move(env, name, info, rng) -> int:
    return int(rng.integers(len(MOVES)))


def straight(env, name, info, rng) -> int:
    goal = info["goal"]
    if goal is None:
        return 0
    return towards(info["cell"], env.world.state.board.goal_cells[goal])


@pytest.mark.parametrize("score", [oreschu_score, monster_score])
def test_a_random_and_a_straight_agent_score_more_than_staying_put(score):
    assert score(stay) == 0.0
    assert score(random_move) > 0.0
    assert score(straight) > score(random_move)


def test_oreschu_pays_goal_reward_on_arrival_and_reports_the_penalty_as_a_cost():
    env = oreschu_env(p=0.0, goal_reward=5.0)
    _, infos = env.reset(seed=1)
    paid, penalty = [], 0.0
    while env.agents:
        _, got, _, _, infos = env.step(
            {n: straight(env, n, infos[n], None) for n in env.agents}
        )
        paid += [r for r in got.values() if r]
        penalty += sum(i["penalty"] for i in infos.values())
    assert paid and set(paid) == {5.0}
    assert len(paid) == env.world.measures()["goals"]
    assert penalty == env.world.measures()["penalty"] > 0


def test_a_penalty_weight_takes_the_step_cost_off_the_reward():
    env = oreschu_env(p=0.0, goal_reward=0.0, penalty_weight=0.5)
    _, infos = env.reset(seed=1)
    _, got, _, _, infos = env.step({n: 2 for n in env.agents})
    assert all(got[n] == -0.5 * infos[n]["penalty"] for n in got)


def test_monster_pays_per_coin_and_reports_a_death_as_a_cost():
    env = MonsterEnv(p=0.0, coin_reward=2.0, death_reward=-10.0)
    _, info = env.reset(seed=0)
    rewards, deaths = [], 0.0
    done = False
    while not done:
        _, got, terminated, truncated, info = env.step(straight(env, None, info, None))
        rewards.append(got)
        deaths += info["deaths"]
        done = terminated or truncated
    measures = env.world.measures()
    assert sum(rewards) == 2.0 * measures["gold"] - 10.0 * measures["deaths"]
    assert deaths == measures["deaths"]


@pytest.mark.parametrize("bad", [float("nan"), "1", True, None])
def test_a_reward_term_that_is_not_a_finite_number_is_refused(bad):
    with pytest.raises(ConfigError, match="goal_reward must be a finite number"):
        oreschu_env(goal_reward=bad)
    with pytest.raises(ConfigError, match="coin_reward must be a finite number"):
        MonsterEnv(coin_reward=bad)
