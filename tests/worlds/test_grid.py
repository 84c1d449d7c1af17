"""The shared grid: moves, the gap rule, the occupancy grid, bounded seeded placement."""

from __future__ import annotations

import json
import random

import pytest

from rhtn.errors import ConfigError
from rhtn.worlds.grid import (
    PATCH_LIMIT,
    Board,
    GridState,
    HazardId,
    Patched,
    lay_out,
    manhattan,
    neighbour,
    occupied,
    square_capacity,
    step_towards,
)


def _board(width: int = 6, height: int = 6, *, hazards: int = 2, gap: int = 1) -> Board:
    return Board(width, height, (0, 0), [(5, 5)], hazards=hazards, size=2, gap=gap)


def test_up_is_y_minus_one_and_moves_off_the_grid_go_nowhere():
    assert neighbour((2, 2), "up", 5, 5) == (2, 1)
    assert neighbour((2, 2), "down", 5, 5) == (2, 3)
    assert neighbour((0, 0), "left", 5, 5) is None
    assert neighbour((4, 4), "right", 5, 5) is None
    assert neighbour((1, 1), "stay", 5, 5) == (1, 1)


def test_an_unknown_move_names_the_valid_ones():
    with pytest.raises(ConfigError, match="unknown move 'north'; choose one of stay, up"):
        neighbour((0, 0), "north", 3, 3)


def test_a_step_reduces_the_vertical_distance_first():
    assert step_towards((3, 3), (0, 0)) == "up"
    assert step_towards((3, 0), (0, 0)) == "left"
    assert step_towards((3, 0), (5, 0)) == "right"
    assert manhattan((3, 3), (0, 1)) == 5


def test_hazard_zero_is_truthy_and_serialises_as_a_number():
    zero = HazardId(0)
    assert zero and zero == 0 and f"red zone {zero}" == "red zone 0"
    assert json.dumps({"witness": zero}) == '{"witness": 0}'


def test_the_occupancy_grid_follows_put_and_lift():
    board = _board()
    board.put(0, 2, 3)
    assert board.hazard_of((3, 4)) == 0 and board.hazard_of((1, 3)) is None
    assert board.cells_of(0) == [(2, 3), (3, 3), (2, 4), (3, 4)]
    board.put(0, 0, 0)  # moving lifts the old square
    assert board.hazard_of((3, 4)) is None and board.hazard_of((1, 1)) == 0
    board.lift(0)
    assert board.hazards == [None, None] and board.hazard_of((0, 0)) is None


# Hazard 0 at (1, 1); the gap rule keeps hazard 1 out of every corner marked x.
#   x x x x .
#   x 0 0 x .
#   x 0 0 x .
#   x x x x .
#   . . . . .
def test_the_gap_rule_forbids_touching_even_diagonally():
    board = _board()
    board.put(0, 1, 1)
    assert not board.fits(3, 3)  # diagonal contact at (3, 3)
    assert not board.fits(3, 0)  # side by side
    assert board.fits(4, 0) and board.fits(0, 4) and board.fits(4, 4)


def test_without_a_gap_squares_may_touch_but_never_overlap():
    board = _board(gap=0)
    board.put(0, 1, 1)
    assert board.fits(3, 1) and board.fits(3, 3)
    assert not board.fits(2, 2)


def test_a_hazard_never_covers_a_protected_cell_or_leaves_the_grid():
    board = _board()
    assert not board.fits(0, 0, protected=[(1, 1)])
    assert not board.fits(5, 0)
    assert board.fits(4, 4, protected=[(1, 1)])


def test_random_place_answers_none_on_a_full_map_instead_of_looping():
    board = Board(3, 3, (0, 0), [(2, 2)], hazards=2, size=2, gap=1)
    board.put(0, 0, 0)
    assert board.random_place(random.Random(1)) is None


def test_a_respawn_moves_a_hazard_to_a_new_place_or_leaves_it():
    board = _board(hazards=1)
    board.put(0, 2, 2)
    rng = random.Random(3)
    places = set()
    for _ in range(30):
        before = board.hazards[0]
        assert board.respawn(0, rng, protected=[(0, 0)])
        assert board.hazards[0] != before
        places.add(board.hazards[0])
    assert len(places) > 5
    tight = Board(2, 2, (0, 0), [(1, 1)], hazards=1, size=2, gap=1)
    tight.put(0, 0, 0)
    assert not tight.respawn(0, rng, protected=[])  # nowhere else to go
    assert tight.hazards[0] == (0, 0)


def test_lay_out_is_a_function_of_the_seed():
    settings = dict(width=20, height=20, goals=7, hazards=10, size=2, gap=1,
                    what="red zones", settings="zones")
    first = lay_out(random.Random(5), **settings)
    again = lay_out(random.Random(5), **settings)
    other = lay_out(random.Random(6), **settings)
    assert (first.start, first.goal_cells, first.hazards) == (
        again.start, again.goal_cells, again.hazards)
    assert (first.start, first.hazards) != (other.start, other.hazards)
    assert first.hazard_of(first.start) is None
    assert len(set(first.goal_cells) | {first.start}) == 8


def test_lay_out_gives_up_after_a_bounded_number_of_maps():
    # 49 squares fit only in a perfect tiling, which random placement never finds.
    with pytest.raises(ConfigError, match="cannot lay out 49 red zones of 2 x 2 with a gap of 1"):
        lay_out(random.Random(0), width=20, height=20, goals=7, hazards=49, size=2, gap=1,
                what="red zones", settings="zones")


def test_square_capacity_bounds_what_the_gap_rule_allows():
    assert square_capacity(5, 5, 2, 1) == 4
    assert square_capacity(20, 20, 2, 1) == 49
    assert square_capacity(4, 4, 2, 0) == 4


def test_a_state_copies_only_the_agent_cells():
    board = _board()
    state = GridState(board, ((0, 0), (1, 1)), (0, None))
    moved = state.moved(1, (2, 1))
    assert moved.board is board and moved.goals is state.goals
    assert moved.cells == ((0, 0), (2, 1)) and state.cells == ((0, 0), (1, 1))
    assert state.goal_cell(0) == (5, 5) and state.goal_cell(1) is None


def test_placement_looks_up_an_occupied_index_with_the_same_answers_as_a_scan():
    rng = random.Random(5)
    for trial in range(30):
        board = lay_out(rng, width=12, height=9, goals=3, hazards=4, size=1 + trial % 3,
                        gap=trial % 2, what="zones", settings="zones")
        cells = [(int(rng.random() * 12), int(rng.random() * 9)) for _ in range(trial * 2)]
        index = occupied(cells)
        assert len(index) <= len(cells)
        for y in range(-1, 10):
            for x in range(-1, 13):
                assert board.fits(x, y, index) == board.fits(x, y, tuple(cells)), (trial, x, y)


def test_a_respawn_draws_the_same_place_with_the_index_as_with_a_scan():
    def places(protected_of: type) -> list[tuple[int, int] | None]:
        rng = random.Random(11)
        board = lay_out(rng, width=20, height=20, goals=7, hazards=30, size=2, gap=1,
                        what="zones", settings="zones")
        cells = [(x, x) for x in range(20)] + [(19 - x, x) for x in range(20)]
        for k in range(30):
            board.respawn(k, rng, protected_of(cells))
        return list(board.hazards)

    assert places(occupied) == places(tuple)


def test_states_of_many_agents_share_their_cells_and_still_equal_copies():
    board = _board(width=40, height=40)
    cells = tuple((x, 0) for x in range(40))
    state = GridState(board, cells, (None,) * 40)
    moved = state
    expected = list(cells)
    for step in range(100):  # more changes than a patch holds: it folds into a new base
        agent = (step * 7) % 40
        moved = moved.moved(agent, (agent, step % 40))
        expected[agent] = (agent, step % 40)
    assert isinstance(moved.cells, Patched) and len(moved.cells.patch) <= PATCH_LIMIT
    assert moved.cells[39] == expected[39] and moved.cells[-1] == expected[-1]
    assert list(moved.cells) == expected and moved.cells.count(expected[0]) == 1
    flat = GridState(board, tuple(expected), (None,) * 40)
    assert moved == flat and flat == moved and hash(moved) == hash(flat)
    assert state.cells == cells  # the state moved from is unchanged


def test_a_few_agents_keep_plain_tuples():
    board = _board()
    state = GridState(board, ((0, 0), (1, 1)), (None, None)).moved(1, (2, 2))
    assert type(state.cells) is tuple and state.cells == ((0, 0), (2, 2))


def test_untouched_rows_share_one_empty_row_and_a_put_copies_its_own():
    board = _board(width=8, height=8, hazards=1)
    board.put(0, 3, 3)
    assert board.hazard_at[0] is board.hazard_at[7]
    assert board.hazard_at[3] is not board.hazard_at[0] and board.hazard_at[0] == [None] * 8
    board.put(0, 0, 0)
    assert board.hazard_of((0, 1)) == 0 and board.hazard_of((3, 3)) is None
    assert board.hazard_at[7] == [None] * 8
