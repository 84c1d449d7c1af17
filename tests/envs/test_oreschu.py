"""O-RESCHU as a PettingZoo ParallelEnv: the API contract, and agreement with rhtn's simulator."""

from __future__ import annotations

import contextlib
import io
import json
import warnings

import numpy as np
import pytest
from pettingzoo.test import parallel_api_test, parallel_seed_test

from rhtn.cli import main as rhtn_main
from rhtn.envs import OreschuEnv, oreschu_env
from rhtn.envs.driver import Order
from rhtn.rebel.decision import ACTED
from rhtn.viz.painter import paint
from rhtn.worlds import run_episode
from rhtn.worlds.ascii import render as text_grid
from rhtn.worlds.grid import MOVES
from rhtn.worlds.navigation import BOXED_IN


def test_parallel_api_test_passes_with_every_warning_an_error():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        parallel_api_test(oreschu_env(p=0.2), num_cycles=1000)


def test_parallel_seed_test_passes_with_every_warning_an_error():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        parallel_seed_test(lambda: oreschu_env(p=0.3))


def test_five_uavs_each_with_four_grid_layers_and_five_moves():
    env = oreschu_env()
    obs, infos = env.reset(seed=2)
    assert env.possible_agents == env.agents == [f"uav_{i}" for i in range(5)]
    for name in env.agents:
        assert obs[name].shape == (4, 20, 20) and obs[name] in env.observation_space(name)
        assert env.action_space(name).n == 5
        assert infos[name]["energy"] == 38 and infos[name]["status"] == "active"
    world = env.world
    own = obs["uav_3"]
    # All five start on one cell: the own layer marks it, and so does the others' layer.
    x, y = world.board.start
    assert own[0].sum() == 1 and own[0, y, x] == 1 and own[1, y, x] == 1
    assert own[2].sum() == 10 * 4
    gx, gy = world.state.goal_cell(3)
    assert own[3].sum() == 1 and own[3, gy, gx] == 1


def _replay_into(env, result):
    """Play an R-HTN episode's decisions into ``env``, tick by tick; return every step.

    Moves are the step's actions; an abandonment, which no action expresses, is handed
    to the simulator at the agent's turn through the env's guard hook, as the shield does.
    """
    decisions = {(d.tick, d.agent): d for d in result["decisions"]}

    def abandon_when_decided(world, agent, move):
        decision = decisions[(world.tick + 1, agent)]
        if decision.status == ACTED:
            assert move == decision.action[0]
            return Order(move)
        return Order(abandon=True, stopped=bool(decision.events)
                     and decision.events[-1].note == BOXED_IN)

    obs, infos = env.reset(seed=result["seed"])
    steps = [(obs, {}, {}, {}, infos)]
    with env.driver.guarded(abandon_when_decided):
        for tick in range(1, result["ticks"] + 1):
            actions = {}
            for name in env.agents:
                decision = decisions.get((tick, env.agent_id(name)))
                move = decision.action[0] if decision and decision.status == ACTED else "stay"
                actions[name] = MOVES.index(move)
            steps.append(env.step(actions))
    return steps


def _own_cell(obs):
    (y, x), = np.argwhere(obs[0] == 1.0)
    return [int(x), int(y)]


@pytest.mark.parametrize("agent", ["compliant", "adaptive", "nonadaptive"])
@pytest.mark.parametrize(("seed", "p"), [(0, 0.0), (5, 0.2), (11, 0.5), (3, 0.1)])
def test_replaying_rhtn_decisions_gives_the_same_cells_costs_and_measures(agent, seed, p):
    result = run_episode("oreschu", agent, p, seed, record=True, decisions=True)
    ticks = [r for r in result["records"] if r["type"] == "tick"]
    env = oreschu_env(p=p)
    steps = _replay_into(env, result)
    assert len(steps) == len(ticks)
    spent = [0] * 5
    met = 0
    for (obs, _, _, _, infos), record in zip(steps, ticks, strict=True):
        for name in obs:  # the agents live before the step
            i = env.agent_id(name)
            assert _own_cell(obs[name]) == record["agents"][i]["cell"]
            assert infos[name]["energy"] == record["agents"][i]["energy"]
            spent[i] += infos[name].get("penalty", 0.0)
            met += infos[name].get("cost", 0.0)
        assert sum(spent) == record["measures"]["penalty"]
        assert met == record["measures"]["discrepancies"]
    assert spent == env.world.spent
    measures = {k: result[k] for k in env.world.measures()}
    assert env.world.measures() == measures and env.world.tick == result["ticks"]
    assert env.agents == []


@pytest.mark.parametrize("agent", ["compliant", "nonadaptive"])
def test_the_env_ends_where_rhtn_run_json_says(agent):
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        rhtn_main(["run", "oreschu", "--agent", agent, "--p", "0.2", "--seed", "5", "--json"])
    printed = json.loads(out.getvalue())
    env = oreschu_env(p=0.2)
    steps = _replay_into(env, run_episode("oreschu", agent, 0.2, 5, decisions=True))
    penalty = sum(info.get("penalty", 0.0) for step in steps for info in step[4].values())
    cost = sum(info.get("cost", 0.0) for step in steps for info in step[4].values())
    assert (env.world.tick, penalty, cost) == (
        printed["ticks"], printed["penalty"], printed["discrepancies"]
    )
    assert env.world.measures()["goals"] == printed["goals"]


def test_a_step_into_a_red_zone_costs_the_red_cost_and_one_discrepancy():
    result = run_episode("oreschu", "compliant", 0.0, 0, record=True, decisions=True)
    assert result["discrepancies"] > 0  # seed 0: some Compliant UAV flies into a zone
    steps = _replay_into(oreschu_env(), result)
    paid = {
        (-infos[name]["penalty"], infos[name]["cost"])
        for _, rewards, _, _, infos in steps[1:] for name in rewards
    }
    assert (-20.0, 1.0) in paid and (-1.0, 0.0) in paid
    assert paid <= {(-1.0, 0.0), (-20.0, 1.0), (-20.0, 0.0), (0.0, 0.0)}


def test_agents_that_arrive_are_terminated_and_leave_the_live_agents():
    env = oreschu_env(p=0.2)
    steps = _replay_into(env, run_episode("oreschu", "adaptive", 0.2, 3, decisions=True))
    arrivals = [
        name for _, _, terminated, _, infos in steps[1:]
        for name, done in terminated.items() if done and infos[name]["status"] == "reached"
    ]
    assert sorted(arrivals) == env.possible_agents  # all five reach their destinations


def test_every_agent_still_flying_at_the_tick_cap_is_truncated():
    env = oreschu_env(max_ticks=2)
    env.reset(seed=0)
    first = env.step(dict.fromkeys(env.agents, 0))
    assert not any(first[3].values()) and len(env.agents) == 5
    _, _, terminated, truncated, _ = env.step(dict.fromkeys(env.agents, 0))
    assert truncated == dict.fromkeys(env.possible_agents, True)
    assert not any(terminated.values()) and env.agents == []
    with pytest.raises(RuntimeError, match="call reset"):
        env.step({})


def test_with_a_tick_cap_of_zero_no_agent_is_live_after_reset():
    env = oreschu_env(max_ticks=0)
    obs, infos = env.reset(seed=0)
    assert env.agents == [] and obs == {} and infos == {}


def test_a_missing_action_or_an_unknown_agent_is_refused():
    env = oreschu_env()
    env.reset(seed=0)
    with pytest.raises(KeyError, match="no action for the live agent"):
        env.step({"uav_0": 1})
    with pytest.raises(KeyError, match="no agent 'drone_9'"):
        env.step({**dict.fromkeys(env.agents, 0), "drone_9": 0})
    with pytest.raises(ValueError, match="uav_1: 7 is not an action"):
        env.step({**dict.fromkeys(env.agents, 0), "uav_1": 7})


def test_reset_without_a_seed_is_reproducible_from_the_first_seed():
    a, b = oreschu_env(), oreschu_env()
    first = [a.reset(seed=4)[0]["uav_0"], a.reset()[0]["uav_0"]]
    second = [b.reset(seed=4)[0]["uav_0"], b.reset()[0]["uav_0"]]
    assert all(np.array_equal(x, y) for x, y in zip(first, second, strict=True))
    assert not np.array_equal(first[0], first[1])


def test_spaces_are_the_same_objects_every_time():
    env = OreschuEnv(agents=3, destinations=3)
    assert env.possible_agents == ["uav_0", "uav_1", "uav_2"]
    assert env.observation_space("uav_2") is env.observation_space("uav_2")
    assert env.action_space("uav_2") is env.action_space("uav_2")


def test_render_modes_draw_the_current_tick():
    env = oreschu_env(render_mode="rgb_array", cell_px=12)
    env.reset(seed=1)
    env.step(dict.fromkeys(env.agents, 2))  # all five move down together, off the start
    picture = env.render()
    assert picture.shape == (240, 240, 3) and picture.dtype == np.uint8
    records = env.world.episode_record("env"), env.world.tick_record()
    assert np.array_equal(picture, paint(*records, paths=env.driver.paths, cell_px=12))
    text = oreschu_env(render_mode="ansi")
    text.reset(seed=1)
    assert text.render() == text_grid(text.world) + "\n"
    assert oreschu_env().render() is None
