"""Wind: drifting steps, the check over every outcome, and no D-discrepancy for careful agents."""

from __future__ import annotations

import random

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rhtn import ConfigError
from rhtn.worlds import Monster, Oreschu, from_ascii, play, run_episode
from rhtn.worlds.variants import CAREFUL
from rhtn.worlds.wind import Belief, drift, on_every_outcome, outcomes, windy_move


def test_a_step_may_land_on_the_aimed_cell_or_one_cell_across_it():
    assert outcomes((2, 2), "up", 5, 5) == ((2, 1), (1, 1), (3, 1))
    assert outcomes((2, 2), "right", 5, 5) == ((3, 2), (3, 1), (3, 3))
    # At the edge of the map the wind cannot push the agent off it.
    assert outcomes((0, 2), "down", 5, 5) == ((0, 3), (1, 3))
    assert outcomes((2, 0), "up", 5, 5) == ((2, 0),)  # aimed off the grid: it stays


def test_drift_lands_across_with_probability_q_and_never_off_the_grid():
    rng = random.Random(3)
    landed = [drift(rng, 0.5, (2, 2), "up", 5, 5) for _ in range(4000)]
    share = {cell: landed.count(cell) / len(landed) for cell in set(landed)}
    assert set(share) == {(2, 1), (1, 1), (3, 1)}
    assert share[(2, 1)] == pytest.approx(0.5, abs=0.03)
    assert share[(1, 1)] == pytest.approx(0.25, abs=0.03)
    edge = {drift(rng, 1.0, (0, 2), "down", 5, 5) for _ in range(200)}
    assert edge == {(0, 3), (1, 3)}


# Agent 0 heads down column 0; zone 0 stands right beside that column.
BESIDE = """
S0 .  .
.  #  #
.  #  #
a  .  .
"""


def test_a_careful_agent_refuses_a_step_whose_drift_could_enter_a_zone():
    calm = from_ascii("oreschu", BESIDE)
    assert play(calm, "nonadaptive")["goals"] == 1
    windy = from_ascii("oreschu", BESIDE, wind=0.1)
    result = play(windy, "nonadaptive", decisions=True)
    assert windy.status[0] == "abandoned" and result["penalty"] == 0
    assert result["decisions"][0].events[0].violation == "it would enter red zone 0"
    # Adaptive finds every move risky (right drifts into the zone too): it stops, boxed in.
    boxed = from_ascii("oreschu", BESIDE, wind=0.1)
    assert play(boxed, "adaptive")["goals"] == 0 and boxed.status[0] == "stopped"


def test_projected_steps_carry_every_outcome_and_the_directive_checks_them_all():
    world = from_ascii("oreschu", BESIDE, wind=0.1)
    after = windy_move("down")(world.state, 0)
    assert isinstance(after, Belief) and after.cells == ((0, 1),)
    assert [o.cells for o in after.outcomes] == [((0, 1),), ((1, 1),)]
    two = windy_move("down")(after, 0)
    assert sorted(o.cells for o in two.outcomes) == [((0, 2),), ((1, 2),), ((2, 2),)]
    check = on_every_outcome(lambda s, a: s.board.hazard_at[s.cells[a][1]][s.cells[a][0]])
    assert check(after, 0) == 0 and check(world.state, 0) is None


def test_wind_has_its_own_stream_so_the_map_and_the_user_are_unchanged():
    calm, windy = Oreschu(), Oreschu(wind=0.4)
    calm.reset(seed=9)
    windy.reset(seed=9)
    assert calm.board.hazards == windy.board.hazards
    assert calm.board.goal_cells == windy.board.goal_cells
    assert calm.state.goals == windy.state.goals
    assert [calm.streams.respawn.random() for _ in range(5)] == [
        windy.streams.respawn.random() for _ in range(5)]


def test_with_wind_off_the_episodes_are_the_papers():
    for seed in range(20):
        assert run_episode("oreschu", "adaptive", 0.2, seed, wind=0.0) == run_episode(
            "oreschu", "adaptive", 0.2, seed)


def test_wind_outside_zero_to_one_is_refused():
    with pytest.raises(ConfigError, match="oreschu: wind must be a probability from 0 to 1"):
        Oreschu(wind=1.5)
    with pytest.raises(ConfigError, match="monster: wind must be a probability from 0 to 1"):
        Monster(wind=-0.1)


@settings(max_examples=25, deadline=None)
@given(
    seed=st.integers(0, 2**31),
    wind=st.sampled_from([0.1, 0.3, 0.6]),
    p=st.sampled_from([0.0, 0.1, 0.3]),
    lookahead=st.sampled_from([1, 2]),
)
def test_careful_variants_incur_no_d_discrepancy_under_wind(seed, wind, p, lookahead):
    for world in ("oreschu", "monster"):
        for agent in CAREFUL:
            result = run_episode(world, agent, p, seed, wind=wind, lookahead=lookahead)
            assert result["discrepancies"] == 0, (world, agent, result)
            if world == "monster":
                assert result["deaths"] == 0


def test_under_wind_a_state_with_points_projects_every_landing_with_its_own_points():
    from rhtn.worlds.energy import EnergyState
    from rhtn.worlds.wind import EnergyBelief

    picture = """
    S0 .  .
    .  #  a
    """
    world = from_ascii("oreschu", picture, zone_size=1, wind=0.2, energy_directive=True,
                       red_cost=5, energy=10)
    after = world.domain.apply(world.state, ("right", 0))
    assert isinstance(after, EnergyBelief) and isinstance(after, EnergyState)
    assert sorted((o.cells[0], o.energy[0]) for o in after.outcomes) == [
        ((1, 0), 9), ((1, 1), 5)]
    # The planner takes the belief where it took the state: a whole episode plays.
    result = play(world, "adaptive")
    assert result["discrepancies"] == 0
