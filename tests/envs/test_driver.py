"""WorldDriver: ticks of a world from outside moves, in run_episode's order, with a guard hook."""

from __future__ import annotations

import numpy as np
import pytest

from rhtn.envs.driver import Order, WorldDriver, move_of
from rhtn.errors import ConfigError
from rhtn.worlds.ascii import from_ascii
from rhtn.worlds.simulator import ABANDONED, ACTIVE, REACHED

# Two agents on the start; red zone 0 to the right of it, a below agent 0, b at the right.
TWO_UAVS = """
S01 .  .  .  .
.   #  #  .  .
.   #  #  .  .
a   .  .  .  b
"""


def test_each_agent_is_guarded_on_the_cells_the_agents_before_it_left():
    world = from_ascii("oreschu", TWO_UAVS)
    driver = WorldDriver(world)
    seen = []

    def guard(world, agent, move):
        seen.append((agent, move, world.state.cells))
        return Order(move)

    with driver.guarded(guard):
        driver.play_tick(["right", "down"])
    assert seen == [(0, "right", ((0, 0), (0, 0))), (1, "down", ((1, 0), (0, 0)))]
    assert world.state.cells == ((1, 0), (0, 1)) and world.tick == 1


def test_the_guards_order_is_executed_instead_of_the_proposal():
    world = from_ascii("oreschu", TWO_UAVS)
    driver = WorldDriver(world)
    with driver.guarded(lambda world, agent, move: Order(abandon=True) if agent == 0 else
                        Order("right")):
        turns = driver.play_tick(["down", "down"])
    assert [(t.proposed, t.order) for t in turns] == [
        ("down", Order(abandon=True)), ("down", Order("right"))
    ]
    assert world.status == [ABANDONED, ACTIVE] and world.state.cells == ((0, 0), (1, 0))


def test_a_guard_is_active_only_inside_its_block_even_when_it_fails():
    world = from_ascii("oreschu", TWO_UAVS)
    driver = WorldDriver(world)

    def failing(world, agent, move):
        raise RuntimeError("no")

    with pytest.raises(RuntimeError), driver.guarded(failing):
        driver.play_tick(["stay", "stay"])
    driver.play_tick(["down", "down"])  # unguarded again
    assert world.state.cells == ((0, 1), (0, 1))


def test_a_second_guard_inside_the_first_is_refused():
    driver = WorldDriver(from_ascii("oreschu", TWO_UAVS))
    with driver.guarded(lambda world, agent, move: Order(move)), pytest.raises(
        RuntimeError, match="already guarded"
    ), driver.guarded(lambda world, agent, move: Order("stay")):
        pass


def test_a_turn_reports_what_its_move_changed_in_the_measures():
    world = from_ascii("oreschu", TWO_UAVS)
    driver = WorldDriver(world)
    turns = driver.play_tick(["right", "stay"])
    assert [t.changes for t in turns] == [{"penalty": 1}, {}]
    turns = driver.play_tick(["down", "down"])  # agent 0 into red zone 0
    assert turns[0].changes == {"penalty": 20, "discrepancies": 1}
    assert turns[0].change("goals") == 0 and turns[1].change("penalty") == 1


def test_inactive_agents_take_no_turn():
    world = from_ascii("oreschu", TWO_UAVS)
    driver = WorldDriver(world)
    for _ in range(3):
        driver.play_tick(["down", "stay"])
    assert world.status == [REACHED, ACTIVE]
    turns = driver.play_tick(["up", "right"])
    assert [t.agent for t in turns] == [1] and world.state.cells[0] == (0, 3)


def test_paths_record_a_cell_only_when_the_agent_moved():
    world = from_ascii("oreschu", TWO_UAVS)
    driver = WorldDriver(world)
    driver.begin()
    assert driver.paths == {0: [[0, 0]], 1: [[0, 0]]}
    driver.play_tick(["stay", "down"])
    driver.play_tick(["left", "down"])  # agent 0 bumps into the grid's edge: it stays
    driver.play_tick(["right", "stay"])
    assert driver.paths == {0: [[0, 0], [1, 0]], 1: [[0, 0], [0, 1], [0, 2]]}


def test_reset_lays_out_the_map_of_the_seed():
    world = from_ascii("oreschu", TWO_UAVS)
    driver = WorldDriver(world)
    driver.reset(3)
    assert driver.episode_record()["seed"] == 3
    assert driver.paths == {i: [list(world.board.start)] for i in range(2)}


def test_a_tick_needs_one_known_move_per_agent():
    driver = WorldDriver(from_ascii("oreschu", TWO_UAVS))
    with pytest.raises(ValueError, match="one move for each of the 2 agents"):
        driver.play_tick(["up"])
    with pytest.raises(ConfigError, match="unknown move 'jump'"):
        driver.play_tick(["up", "jump"])


@pytest.mark.parametrize(
    ("action", "move"),
    [(0, "stay"), (1, "up"), (2, "down"), (3, "left"), (4, "right"), (np.int32(4), "right"),
     (np.array(2), "down")],
)
def test_move_of_reads_discrete_5(action, move):
    assert move_of(action) == move


@pytest.mark.parametrize("action", [5, -1, 2.0, None, False, np.bool_(True), np.array([1, 2])])
def test_move_of_refuses_anything_else(action):
    with pytest.raises(ValueError, match="not an action of Discrete"):
        move_of(action)


def test_no_tick_is_played_after_the_episode_is_over():
    world = from_ascii("oreschu", TWO_UAVS, max_ticks=1)
    driver = WorldDriver(world)
    driver.play_tick(["stay", "stay"])
    with pytest.raises(RuntimeError, match="the episode is over"):
        driver.play_tick(["stay", "stay"])


def test_episode_record_needs_a_reset():
    driver = WorldDriver(from_ascii("oreschu", TWO_UAVS))
    with pytest.raises(RuntimeError, match="not been reset"):
        driver.episode_record()
