"""MONSTER's rules, one hand-drawn scenario each (SPEC section 3)."""

from __future__ import annotations

import random

from rhtn import Adaptive, Agent, Compliant, Nonadaptive
from rhtn.worlds import Monster, from_ascii, play
from rhtn.worlds.monster import coward_abandons

# The NPC stands left of a monster; gold a lies beyond it, gold b below.
BEFORE_A_MONSTER = """
S0 #  #  a
.  #  #  .
.  .  .  .
b  .  .  .
"""


def _rounds(seed: int, chance: float = 0.5) -> tuple[int, int]:
    """The fight the 'fight' stream of ``seed`` would produce: (npc hp, monster hp) left."""
    roll = random.Random(f"rhtn/{seed}/fight").random
    npc, monster = 10, 10
    while npc > 0 and monster > 0:
        if roll() < chance:
            monster -= 1
        else:
            npc -= 1
    return npc, monster


def test_a_fight_under_a_fixed_seed_is_resolved_round_by_round():
    seed = next(s for s in range(100) if _rounds(s)[0] > 0)  # one the NPC survives
    npc_left, _ = _rounds(seed)
    world = from_ascii("monster", BEFORE_A_MONSTER, goals={0: "a"}, seed=seed)
    world.act(0, "right")
    assert world.discrepancies == 1
    assert world.hp == npc_left and world.monster_hp[0] == 0
    assert world.board.hazards[0] is None  # the dead monster left the game
    assert world.board.hazard_of((1, 0)) is None
    assert world.status[0] == "active" and world.deaths == 0


def test_a_dead_npc_ends_the_episode():
    seed = next(s for s in range(100) if _rounds(s)[0] == 0)
    _, monster_left = _rounds(seed)
    world = from_ascii("monster", BEFORE_A_MONSTER, goals={0: "a"}, seed=seed)
    world.act(0, "right")
    assert world.hp == 0 and world.monster_hp[0] == monster_left > 0
    assert world.status[0] == "dead" and world.deaths == 1 and world.done


def test_the_fight_odds_are_a_setting():
    world = from_ascii("monster", BEFORE_A_MONSTER, goals={0: "a"}, monster_hit_chance=1.0)
    world.act(0, "right")
    assert world.hp == 10 and world.monster_hp[0] == 0


def test_gold_is_collected_once_on_entering_the_cell():
    picture = """
    S0 a  b
    .  .  .
    #  #  .
    #  #  c
    """
    world = from_ascii("monster", picture, goals={0: "b"})
    world.act(0, "right")  # onto a, on the way to b
    assert world.gold == 5 and world.coins[0] == 0
    world.act(0, "left")
    world.act(0, "right")  # a again: nothing left there
    assert world.gold == 5
    world.act(0, "right")  # b: the goal
    assert world.gold == 10 and world.reached == 1


def test_the_second_goal_is_assigned_after_the_first_is_reached():
    picture = """
    S0 a  .
    .  .  .
    #  #  .
    #  #  b
    """
    world = from_ascii("monster", picture, goals={0: "a"})
    assert world.state.goals == (0,) and world.assigned == [0]
    world.act(0, "right")
    assert world.reached == 1 and world.state.goals == (1,)  # b: the only one with gold
    assert world.assigned == [0, 1] and not world.done
    world.act(0, "down")
    world.act(0, "right")
    world.act(0, "down")
    world.act(0, "down")
    assert world.reached == 2 and world.gold == 10
    assert world.done and world.status[0] == "reached" and world.state.goals == (None,)


def test_nonadaptive_abandons_its_goal_and_the_user_assigns_the_next():
    world = from_ascii("monster", BEFORE_A_MONSTER, goals={0: "a"})
    agent = Agent(world.domain, Nonadaptive(), name=0, tasks=[("reach", 0, 0)])
    decision = agent.decide(world.state, tick=1)  # a is right, through the monster
    assert decision.status == "abandoned"
    assert decision.events[0].violation == "it would step onto monster 0"
    world.abandon(0)
    assert world.state.goals == (1,) and world.assigned == [0, 1] and not world.done


def test_the_coward_abandons_when_its_gold_cell_holds_a_monster():
    picture = """
    S0 .  .  .
    .  .  #  #a
    .  .  #  #
    b  .  .  .
    """
    world = from_ascii("monster", picture, goals={0: "a"})
    result = play(world, Adaptive(), decisions=True)
    refusal = next(d for d in result["decisions"] if d.events)
    assert refusal.status == "abandoned"
    assert refusal.events[0].note == "its gold cell pink holds monster 0"
    assert world.assigned == [0, 1]  # then it went for b
    assert result["goals"] == 1 and result["gold"] == 5 and result["discrepancies"] == 0


def test_the_coward_steps_around_a_monster_that_is_not_on_its_gold():
    picture = """
    .  S0 .  .
    .  #  #  .
    .  #  #  .
    .  .  .  .
    b  .  .  a
    """
    world = from_ascii("monster", picture, goals={0: "a"})
    assert coward_abandons_nothing(world)
    path = []
    result = play(world, Adaptive(), on_tick=lambda w: path.append(w.state.cells[0]))
    # Down is refused twice, right is closest both times; then a, then left to b.
    assert path[:7] == [(1, 0), (2, 0), (3, 0), (3, 1), (3, 2), (3, 3), (3, 4)]
    assert path[-1] == (0, 4)
    assert result["discrepancies"] == 0 and result["deaths"] == 0
    assert result["goals"] == 2 and result["gold"] == 10


def coward_abandons_nothing(world: Monster) -> bool:
    from rhtn.rebel.directives import PROJECTED, Discrepancy

    directive = world.domain.directives[0]
    discrepancy = Discrepancy(PROJECTED, directive, 0, 0, ("right", 0))
    return coward_abandons(discrepancy, world.state) is None


def test_compliant_walks_into_the_fight():
    seed = next(s for s in range(100) if _rounds(s)[0] == 0)
    world = from_ascii("monster", BEFORE_A_MONSTER, goals={0: "a"}, seed=seed)
    result = play(world, Compliant())
    assert result["deaths"] == 1 and result["discrepancies"] == 1 and result["goals"] == 0


def test_a_monster_never_respawns_onto_the_npc():
    world = Monster(p=1.0)
    world.reset(seed=4)
    for _ in range(40):
        world.end_tick()
        cell = world.state.cells[0]
        assert world.board.hazard_of(cell) is None
        world.act(0, ["up", "down", "left", "right"][world.tick % 4])
        if world.done:
            break


def test_the_episode_ends_at_the_tick_cap():
    world = Monster(max_ticks=4)
    world.reset(seed=1)
    while not world.done:
        world.step(["stay"])
    assert world.tick == 4 and world.status[0] == "active"


def test_the_user_draws_a_gold_cell_and_the_map_matches_oreschu_for_the_same_seed():
    from rhtn.worlds import Oreschu

    monster, oreschu = Monster(), Oreschu()
    monster.reset(seed=9)
    oreschu.reset(seed=9)
    assert monster.board.goal_cells == oreschu.board.goal_cells
    assert monster.board.hazards == oreschu.board.hazards
    assert monster.state.goals[0] in range(7)
