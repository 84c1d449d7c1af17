"""MONSTER as a Gymnasium Env: the API contract, and agreement with rhtn's own simulator."""

from __future__ import annotations

import contextlib
import io
import json
import subprocess
import sys
import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from rhtn.cli import main as rhtn_main
from rhtn.envs import MONSTER_ID, MonsterEnv
from rhtn.envs.driver import Order
from rhtn.rebel.decision import ACTED
from rhtn.viz.painter import paint
from rhtn.worlds import run_episode
from rhtn.worlds.ascii import render as text_grid
from rhtn.worlds.grid import MOVES
from rhtn.worlds.navigation import BOXED_IN


def test_check_env_passes_with_every_warning_an_error():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        env = gymnasium.make(MONSTER_ID)
        # The unwrapped env, which gymnasium.make gave a spec: check_env warns about
        # wrappers, and with the spec it also builds the env in every render mode.
        assert env.unwrapped.spec is not None and env.unwrapped.spec.id == "rhtn/Monster-v0"
        check_env(env.unwrapped)
        env.close()


def test_make_passes_settings_to_the_world():
    env = gymnasium.make(MONSTER_ID, p=0.3, max_ticks=7, render_mode="ansi")
    assert env.unwrapped.world.config.p == 0.3
    assert env.unwrapped.world.config.max_ticks == 7
    assert env.render_mode == "ansi"


def test_make_with_the_module_in_the_id_needs_no_import_first():
    code = (
        "import sys, gymnasium\n"
        "assert 'rhtn.envs' not in sys.modules\n"
        "env = gymnasium.make('rhtn.envs:rhtn/Monster-v0', p=0.1)\n"
        "obs, info = env.reset(seed=1)\n"
        "print(obs.shape, info['measures']['gold'])\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=60
    )
    assert out.stdout.strip() == "(4, 20, 20) 0"


def test_spaces_are_four_grid_layers_and_five_moves():
    env = MonsterEnv(width=9, height=7, gold_cells=3, monsters=2, goals=2)
    assert env.observation_space.shape == (4, 7, 9)
    assert env.observation_space.dtype == np.float32
    assert env.action_space == gymnasium.spaces.Discrete(5)
    obs, _ = env.reset(seed=0)
    assert obs in env.observation_space
    assert obs[0].sum() == 1 and obs[2].sum() == 1 and obs[3].sum() == 3
    assert obs[1].sum() == 2 * 4  # two monsters of 2 x 2


def _replay_into(env, result):
    """Play the decisions of an R-HTN episode into ``env``, one step per tick.

    A move is the step's action; an abandonment (which no action expresses) is handed
    to the simulator at the NPC's turn through the env's guard hook, as the shield does.
    """
    decisions = {d.tick: d for d in result["decisions"]}

    def abandon_when_decided(world, agent, move):
        decision = decisions[world.tick + 1]
        if decision.status == ACTED:
            assert move == decision.action[0]
            return Order(move)
        return Order(abandon=True, stopped=bool(decision.events)
                     and decision.events[-1].note == BOXED_IN)

    obs, info = env.reset(seed=result["seed"])
    steps = [(obs, 0.0, False, False, info)]
    with env.unwrapped.driver.guarded(abandon_when_decided):
        for tick in range(1, result["ticks"] + 1):
            decision = decisions[tick]
            move = decision.action[0] if decision.status == ACTED else "stay"
            steps.append(env.step(MOVES.index(move)))
    return steps


def _npc_cell(obs):
    (y, x), = np.argwhere(obs[0] == 1.0)
    return (int(x), int(y))


@pytest.mark.parametrize("agent", ["compliant", "adaptive", "nonadaptive"])
@pytest.mark.parametrize(("seed", "p"), [(0, 0.0), (5, 0.2), (11, 0.5), (3, 0.1)])
def test_replaying_rhtn_decisions_gives_the_same_cells_costs_and_measures(agent, seed, p):
    result = run_episode("monster", agent, p, seed, record=True, decisions=True)
    ticks = [r for r in result["records"] if r["type"] == "tick"]
    steps = _replay_into(MonsterEnv(p=p), result)
    assert len(steps) == len(ticks)
    previous = [None, *ticks[:-1]]
    for (obs, reward, _, _, info), record, before in zip(steps, ticks, previous, strict=True):
        assert _npc_cell(obs) == tuple(record["agents"][0]["cell"])
        assert info["measures"] == record["measures"]
        if before is not None:
            gained = record["measures"]["gold"] - before["measures"]["gold"]
            met = record["measures"]["discrepancies"] - before["measures"]["discrepancies"]
            assert (reward, info["cost"]) == (gained, met)
    _, _, terminated, truncated, info = steps[-1]
    assert terminated or truncated
    assert truncated == (info["status"] == "active")
    final = {k: result[k] for k in info["measures"]}
    assert info["measures"] == final and info["tick"] == result["ticks"]


@pytest.mark.parametrize("agent", ["compliant", "adaptive"])
def test_the_env_ends_where_rhtn_run_json_says(agent):
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        rhtn_main(["run", "monster", "--agent", agent, "--p", "0.2", "--seed", "5", "--json"])
    printed = json.loads(out.getvalue())
    result = run_episode("monster", agent, 0.2, 5, decisions=True)
    steps = _replay_into(MonsterEnv(p=0.2), result)
    info = steps[-1][4]
    assert {"ticks": info["tick"], **info["measures"]} == {
        k: printed[k] for k in ("ticks", *info["measures"])
    }
    assert sum(step[1] for step in steps) == printed["gold"]
    assert sum(step[4].get("cost", 0.0) for step in steps) == printed["discrepancies"]


def test_truncated_at_the_tick_cap_when_the_npc_is_still_active():
    env = MonsterEnv(max_ticks=3)
    env.reset(seed=0)
    outcomes = [env.step(0)[2:4] for _ in range(3)]
    assert outcomes == [(False, False), (False, False), (False, True)]
    with pytest.raises(gymnasium.error.ResetNeeded):
        env.step(0)


def test_a_dead_npc_terminates_the_episode():
    result = run_episode("monster", "compliant", 0.2, 5, decisions=True)
    assert result["deaths"] == 1  # seed 5: the Compliant NPC walks into a monster and dies
    steps = _replay_into(MonsterEnv(p=0.2), result)
    _, _, terminated, truncated, info = steps[-1]
    assert (terminated, truncated, info["status"], info["hp"]) == (True, False, "dead", 0)


def test_reset_without_a_seed_is_reproducible_from_the_first_seed():
    a, b = MonsterEnv(), MonsterEnv()
    first = [a.reset(seed=9)[0], a.reset()[0], a.reset()[0]]
    second = [b.reset(seed=9)[0], b.reset()[0], b.reset()[0]]
    assert all(np.array_equal(x, y) for x, y in zip(first, second, strict=True))
    assert not np.array_equal(first[1], first[2])
    assert np.array_equal(first[0], MonsterEnv().reset(seed=9)[0])


@pytest.mark.parametrize("action", [5, -1, 1.0, "up", True, np.array([1])])
def test_an_action_outside_discrete_5_is_refused(action):
    env = MonsterEnv()
    env.reset(seed=0)
    with pytest.raises(ValueError, match="not an action of Discrete"):
        env.step(action)


def test_numpy_integers_are_actions():
    env = MonsterEnv()
    env.reset(seed=0)
    env.step(np.int64(2))
    env.step(np.array(3))
    assert env.unwrapped.world.tick == 2


def test_rgb_array_is_the_shared_painters_picture_with_the_path_so_far():
    env = MonsterEnv(render_mode="rgb_array", cell_px=10)
    env.reset(seed=4)
    start = env.unwrapped.world.state.cells[0]
    env.step(1)
    env.step(3)
    world = env.unwrapped.world
    expected = paint(
        world.episode_record("env"), world.tick_record(),
        paths=env.unwrapped.driver.paths, cell_px=10,
    )
    picture = env.render()
    assert picture.dtype == np.uint8 and picture.shape == (200, 200, 3)
    assert np.array_equal(picture, expected)
    assert env.unwrapped.driver.paths[0][0] == list(start)


def test_ansi_is_the_text_grid_of_rhtn_run_ascii():
    env = MonsterEnv(render_mode="ansi")
    env.reset(seed=4)
    env.step(2)
    assert env.render() == text_grid(env.unwrapped.world) + "\n"


def test_no_render_mode_renders_nothing_and_an_unknown_one_is_refused():
    env = MonsterEnv()
    env.reset(seed=0)
    assert env.render() is None
    with pytest.raises(ValueError, match="unknown render_mode"):
        MonsterEnv(render_mode="human")
