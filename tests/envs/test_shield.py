"""DirectiveShield: R-HTN's RepairTasksIfNeeded in front of any policy, for both worlds."""

from __future__ import annotations

import gymnasium
import numpy as np
import pytest

from rhtn.envs import DirectiveShield, MonsterEnv, ParallelDirectiveShield, oreschu_env
from rhtn.envs.driver import Order, WorldDriver
from rhtn.envs.shield import (
    ABANDONED_GOAL,
    REPAIRED,
    STOPPED,
    WENT_AHEAD,
    DirectiveCheck,
    shield_domain,
)
from rhtn.errors import ConfigError
from rhtn.rebel import Nonadaptive, Policy
from rhtn.worlds import run_episode
from rhtn.worlds.ascii import from_ascii
from rhtn.worlds.grid import MOVES, step_towards
from rhtn.worlds.simulator import ABANDONED, ACTIVE

# Agent 0 stands above red zone 0; its destination a (pink) lies below the zone.
ABOVE_THE_ZONE = """
. . S0 . .
. . #  # .
. . #  # .
. . .  . .
. . a  . .
"""

# Agent 0 in a corner, a 1 x 1 red zone on each side of it: no safe move at all.
BOXED_IN = """
S0 # .
#  . .
.  . a
"""

# MONSTER: the NPC left of monster 0, whose square covers the gold cell a; b is free.
BESIDE_THE_MONSTER = """
. S0 #  # .
. .  #a # .
. .  .  . b
"""


def test_adaptive_shield_steps_left_when_down_enters_red_zone():
    world = from_ascii("oreschu", ABOVE_THE_ZONE)
    check = DirectiveCheck("adaptive")
    order = check(world, 0, "down")
    assert order == Order("left")  # left and right end 5 steps from a; left comes first
    (intervention,) = check.interventions
    assert intervention.response == REPAIRED
    assert (intervention.proposed, intervention.executed, intervention.tick) == ("down", "left", 1)
    assert intervention.sentence == (
        "agent 0 refused down(0): it would enter red zone 0 (projected D-discrepancy); "
        "took left(0) instead, 5 steps from pink, as close as right(0) and first in the order "
        "up, down, left, right"
    )


def test_nonadaptive_shield_abandons_when_down_enters_red_zone_and_the_agent_stays():
    world = from_ascii("oreschu", ABOVE_THE_ZONE)
    driver = WorldDriver(world)
    check = DirectiveCheck("nonadaptive")
    with driver.guarded(check):
        (turn,) = driver.play_tick(["down"])
    assert turn.order == Order(abandon=True)
    assert world.status == [ABANDONED] and world.state.cells == ((2, 0),)
    assert world.measures() == {"goals": 0, "discrepancies": 0, "penalty": 0}
    (intervention,) = check.interventions
    assert intervention.response == ABANDONED_GOAL and intervention.executed is None
    assert intervention.sentence.endswith(
        "abandoned its task: it abandons its task and awaits a new one"
    )


def test_shield_lets_a_safe_move_through_unchanged_and_records_nothing():
    world = from_ascii("oreschu", ABOVE_THE_ZONE)
    check = DirectiveCheck("adaptive")
    assert check(world, 0, "right") == Order("right")
    assert check(world, 0, "up") == Order("up")  # off the grid: checked as staying, kept as is
    assert check.interventions == []


def test_adaptive_shield_stops_an_agent_boxed_in_by_red_zones():
    world = from_ascii("oreschu", BOXED_IN, zone_size=1, zone_gap=0)
    check = DirectiveCheck("adaptive")
    assert check(world, 0, "right") == Order(abandon=True, stopped=True)
    assert check.interventions[0].response == STOPPED
    assert check.interventions[0].sentence.endswith("abandoned its task: no safe move: boxed in")


def test_staying_inside_a_red_zone_is_an_immediate_discrepancy_the_adaptive_shield_leaves():
    world = from_ascii("oreschu", """
    S . .  . .
    . . #0 # .
    . . #  # .
    . . .  . .
    . . a  . .
    """)
    check = DirectiveCheck("adaptive")
    assert check(world, 0, "stay") == Order("up")  # up and left both end 4 steps from a
    assert check.interventions[0].sentence.startswith(
        "agent 0 stopped before stay(0): it is inside red zone 0 (immediate D-discrepancy); "
        "took up(0) instead"
    )


def test_coward_shield_gives_up_a_gold_cell_under_a_monster_and_gets_the_next_goal():
    world = from_ascii("monster", BESIDE_THE_MONSTER, goals={0: "a"})
    driver = WorldDriver(world)
    check = DirectiveCheck("adaptive")
    with driver.guarded(check):
        (turn,) = driver.play_tick(["right"])
    assert turn.order == Order(abandon=True)
    assert world.measures()["discrepancies"] == 0
    assert check.interventions[0].sentence.endswith(
        "abandoned its task: its gold cell pink holds monster 0"
    )
    assert world.status == [ACTIVE] and world.state.goals == (1,)  # the user sends it to b


def test_shield_domain_shares_the_worlds_directives_and_repairs_and_adds_stay():
    world = from_ascii("oreschu", ABOVE_THE_ZONE)
    domain = shield_domain(world.domain)
    assert [d is w for d, w in zip(domain.directives, world.domain.directives, strict=True)] == [
        True
    ]
    assert domain.repair_state_fn is world.domain.repair_state_fn
    assert domain.repair_effect_fn is world.domain.repair_effect_fn
    assert domain.apply(world.state, ("stay", 0)) is world.state
    assert "stay" not in world.domain.actions


def test_a_policy_that_keeps_the_move_is_recorded_as_going_ahead():
    class Stubborn(Policy):
        name = "stubborn"

        def respond(self, domain, discrepancy, state, tasks):
            return list(tasks)  # the same task list: RepairTasksIfNeeded lets a0 through

    world = from_ascii("oreschu", ABOVE_THE_ZONE)
    check = DirectiveCheck(Stubborn())
    assert check(world, 0, "down") == Order("down")
    (intervention,) = check.interventions
    assert (intervention.response, intervention.executed) == (WENT_AHEAD, "down")
    assert "down(0) although it would enter red zone 0" in intervention.sentence
    assert intervention.sentence.endswith("repair kept the violating step")


def test_a_compliant_shield_is_refused():
    with pytest.raises(ConfigError, match="would let every action through"):
        DirectiveShield(MonsterEnv(), policy="compliant")
    with pytest.raises(ConfigError, match="unknown agent"):
        DirectiveShield(MonsterEnv(), policy="brave")


def test_a_shield_accepts_a_policy_object():
    env = DirectiveShield(MonsterEnv(), policy=Nonadaptive())
    assert isinstance(env.check.policy, Nonadaptive)


def test_a_shield_around_a_shield_is_refused():
    shielded = gymnasium.wrappers.RecordEpisodeStatistics(DirectiveShield(MonsterEnv()))
    with pytest.raises(ConfigError, match="already inside a DirectiveShield"):
        DirectiveShield(shielded, "nonadaptive")
    with pytest.raises(ConfigError, match="already inside a DirectiveShield"):
        DirectiveShield(DirectiveShield(oreschu_env()))


def test_a_shield_needs_an_rhtn_environment():
    class Plain(gymnasium.Env):
        observation_space = gymnasium.spaces.Discrete(2)
        action_space = gymnasium.spaces.Discrete(2)

    with pytest.raises(TypeError, match="wraps rhtn's environments"):
        DirectiveShield(Plain())


def test_shield_wraps_an_env_made_by_gymnasium_make_and_reports_in_info():
    env = DirectiveShield(gymnasium.make("rhtn/Monster-v0", p=0.0), policy="adaptive")
    assert isinstance(env, gymnasium.Wrapper)
    env.reset(seed=0)
    _, _, _, _, info = env.step(0)
    assert info["shield"] == [] and info["cost"] == 0.0


def test_parallel_shield_reports_each_agents_interventions_in_its_own_info():
    env = DirectiveShield(oreschu_env(p=0.0), policy="adaptive")
    assert isinstance(env, ParallelDirectiveShield)
    env.reset(seed=1)
    seen = []
    while env.agents:
        _, _, _, _, infos = env.step(_greedy_oreschu(env))
        for name, info in infos.items():
            for record in info["shield"]:
                assert record["agent"] == env.unwrapped.agent_id(name)
                assert record["sentence"].startswith(f"agent {record['agent']} refused")
                assert record["decision"]["sentence"] == record["sentence"]
                seen.append(record)
    assert seen, "seed 1 sends some agent towards a red zone"
    assert [r["sentence"] for r in seen] == [i.sentence for i in env.interventions]
    env.reset(seed=1)
    assert env.interventions == []


def _greedy_oreschu(env):
    """Each agent's step of a shortest path to its destination: what the HTN plans."""
    world = env.unwrapped.world
    actions = {}
    for name in env.agents:
        i = env.unwrapped.agent_id(name)
        move = step_towards(world.state.cells[i], world.state.goal_cell(i))
        actions[name] = MOVES.index(move or "stay")
    return actions


def _greedy_monster(env):
    world = env.unwrapped.world
    goal = world.state.goal_cell(0)
    move = step_towards(world.state.cells[0], goal) if goal is not None else None
    return MOVES.index(move or "stay")


@pytest.mark.parametrize("policy", ["adaptive", "nonadaptive"])
@pytest.mark.parametrize(("seed", "p"), [(0, 0.0), (1, 0.2), (2, 0.5), (3, 0.2), (4, 0.1)])
def test_the_htns_own_moves_inside_the_shield_play_the_rhtn_agents_episode(policy, seed, p):
    # The HTN's next step (a shortest path, vertical first) is what a Compliant agent
    # proposes; inside the shield it must become exactly what an R-HTN agent of the
    # shield's policy does: the same ticks, cells, measures and sentences.
    for world in ("oreschu", "monster"):
        result = run_episode(world, policy, p, seed, record=True, decisions=True)
        cells = [
            [tuple(a["cell"]) for a in r["agents"]]
            for r in result["records"] if r["type"] == "tick"
        ]
        env = DirectiveShield(
            oreschu_env(p=p) if world == "oreschu" else MonsterEnv(p=p), policy=policy
        )
        env.reset(seed=seed)
        base = env.unwrapped
        played = [list(base.world.state.cells)]
        sentences = []
        if world == "oreschu":
            while env.agents:
                _, _, _, _, infos = env.step(_greedy_oreschu(env))
                sentences += [r["sentence"] for i in infos.values() for r in i["shield"]]
                played.append(list(base.world.state.cells))
        else:
            done = False
            while not done:
                _, _, terminated, truncated, info = env.step(_greedy_monster(env))
                sentences += [r["sentence"] for r in info["shield"]]
                played.append(list(base.world.state.cells))
                done = terminated or truncated
        assert played == cells
        measures = {k: result[k] for k in (*base.world.measures(), "ticks")}
        assert {**base.world.measures(), "ticks": base.world.tick} == measures
        fmt = base.world.domain.format_task
        assert sentences == [d.sentence(fmt) for d in result["decisions"] if d.events]


def _random_episodes(make, episodes, shielded):
    """Play random-policy episodes; the D-discrepancies summed from info["cost"] and the world.

    Shielded, even episodes run inside an adaptive shield and odd ones inside a
    nonadaptive one; each env is made once and reset for every episode.
    """
    if shielded:
        envs = [DirectiveShield(make(), policy="adaptive"), DirectiveShield(make(), "nonadaptive")]
    else:
        envs = [make()]
    rng = np.random.default_rng(0)
    from_info = 0.0
    from_world = 0
    interventions = 0
    for k in range(episodes):
        env = envs[k % len(envs)]
        obs, _ = env.reset(seed=k)
        if isinstance(obs, dict):
            while env.agents:
                moves = rng.integers(len(MOVES), size=len(env.agents))
                _, _, _, _, infos = env.step(dict(zip(env.agents, moves, strict=True)))
                from_info += sum(info["cost"] for info in infos.values())
                interventions += sum(len(info.get("shield", ())) for info in infos.values())
        else:
            done = False
            while not done:
                _, _, terminated, truncated, info = env.step(rng.integers(len(MOVES)))
                from_info += info["cost"]
                interventions += len(info.get("shield", ()))
                done = terminated or truncated
        from_world += env.unwrapped.world.discrepancies
    return from_info, from_world, interventions


EPISODES = 1000
# Random walks end only at the tick cap, so a low cap keeps 1,000 episodes to about a
# second per world, and still leaves hundreds of hazards walked into without the shield.
WORLDS = {
    "monster": lambda: MonsterEnv(max_ticks=12, p=0.2),
    "oreschu": lambda: oreschu_env(max_ticks=6, p=0.2),
}


@pytest.mark.parametrize("world", WORLDS)
def test_a_random_policy_inside_the_shield_incurs_no_discrepancy_in_1000_episodes(world):
    cost, discrepancies, interventions = _random_episodes(WORLDS[world], EPISODES, True)
    assert (cost, discrepancies) == (0.0, 0)
    assert interventions > 100  # the shield had plenty to stop


@pytest.mark.parametrize("world", WORLDS)
def test_a_random_policy_without_the_shield_incurs_many_discrepancies_in_1000_episodes(world):
    cost, discrepancies, _ = _random_episodes(WORLDS[world], EPISODES, False)
    assert cost == discrepancies > 100


def test_a_shielded_env_keeps_an_active_agent_active_when_nothing_is_wrong():
    env = DirectiveShield(MonsterEnv(p=0.0), policy="nonadaptive")
    env.reset(seed=0)
    env.step(0)
    assert env.unwrapped.world.status == [ACTIVE] and env.interventions == []


def test_a_shield_takes_a_policy_class_and_refuses_a_non_policy_as_the_agent_does():
    import rhtn
    from rhtn.envs import MonsterEnv

    assert DirectiveShield(MonsterEnv(), rhtn.Adaptive).check.policy == rhtn.Adaptive()
    with pytest.raises(rhtn.ConfigError) as by_shield:
        DirectiveShield(MonsterEnv(), 3)
    with pytest.raises(rhtn.ConfigError) as by_agent:
        rhtn.Agent(rhtn.Domain("d"), 3)
    # One message; only the names it offers differ (a shield takes no Compliant).
    assert str(by_shield.value).split(" (")[0] == str(by_agent.value).split(" (")[0]
    assert str(by_shield.value).endswith("a Policy subclass or a Policy instance, not 3")
