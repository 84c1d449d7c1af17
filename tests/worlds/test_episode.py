"""run_episode and play: measures, traces, decisions, determinism, and property tests."""

from __future__ import annotations

import json

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import rhtn
from rhtn import ConfigError, Nonadaptive, TraceWriter
from rhtn.worlds import Episode, Oreschu, play, run_episode

KEYS = {
    "oreschu": ["domain", "agent", "p", "seed", "ticks", "goals", "discrepancies", "penalty"],
    "monster": ["domain", "agent", "p", "seed", "ticks", "goals", "discrepancies", "gold",
                "deaths"],
}


@pytest.mark.parametrize("world", ["oreschu", "monster"])
def test_the_measures_have_exactly_the_documented_keys(world):
    result = rhtn.run_episode(world, agent="adaptive", p=0.2, seed=7)
    assert list(result) == KEYS[world]
    assert result["domain"] == world and result["agent"] == "adaptive"
    assert result["p"] == 0.2 and result["seed"] == 7


def test_the_same_seed_gives_the_same_episode():
    assert run_episode("oreschu", "compliant", 0.3, 5) == run_episode("oreschu", "compliant",
                                                                        0.3, 5)
    assert run_episode("monster", "adaptive", 0.3, 5) == run_episode("monster", "adaptive",
                                                                       0.3, 5)


def test_records_follow_the_trace_format_and_end_with_the_measures():
    result = run_episode("oreschu", "adaptive", 0.2, 7, record=True)
    records = result.pop("records")
    assert records[0]["type"] == "episode" and records[1]["type"] == "tick"
    assert records[1]["tick"] == 0
    assert records[-1] == {"type": "measures", **result}
    ticks = [r for r in records if r["type"] == "tick"]
    assert [r["tick"] for r in ticks] == list(range(result["ticks"] + 1))
    assert ticks[-1]["measures"] == {k: result[k] for k in ("goals", "discrepancies", "penalty")}
    episode = records[0]
    assert episode["hazard_kind"] == "red zone" and len(episode["goals"]) == 7
    assert episode["config_hash"] == rhtn.worlds.OreschuConfig().config_hash()
    assert [a["goal"] for a in episode["agents"]] == [a["goal"] for a in ticks[0]["agents"]]
    assert {a["status"] for a in ticks[0]["agents"]} == {"active"}
    decisions = [r for r in records if r["type"] == "decision"]
    assert all(r["tick"] >= 1 and isinstance(r["sentence"], str) for r in decisions)
    assert any(r["events"] for r in decisions)


def test_monster_ticks_carry_gold_and_hp():
    records = run_episode("monster", "compliant", 0.0, 3, record=True)["records"]
    tick = records[1]
    assert tick["gold"] == [5] * 7
    assert tick["agents"][0]["hp"] == 10 and all(h["hp"] == 10 for h in tick["hazards"])
    assert records[0]["goals"][0]["coins"] == 5


def test_the_trace_file_holds_the_same_records(tmp_path):
    path = tmp_path / "episode.jsonl"
    result = run_episode("monster", "adaptive", 0.1, 2, trace=path, record=True)
    lines = [json.loads(line) for line in path.read_text().splitlines()]
    assert lines == json.loads(json.dumps(result["records"]))


def test_a_trace_writer_given_is_written_to_and_left_open(tmp_path):
    path = tmp_path / "t.jsonl"
    with TraceWriter(path) as writer:
        run_episode("oreschu", "nonadaptive", 0.0, 1, trace=writer)
        writer.write_record({"type": "note"})
    assert json.loads(path.read_text().splitlines()[-1]) == {"type": "note"}


def test_decisions_are_returned_as_values_when_asked_for():
    result = run_episode("oreschu", "adaptive", 0.2, 7, decisions=True)
    decisions = result["decisions"]
    assert all(isinstance(d, rhtn.Decision) for d in decisions)
    repaired = [d for d in decisions if d.events]
    assert repaired and repaired[0].events[0].response == "repaired"


def test_a_policy_object_is_accepted_and_named_in_the_result():
    assert run_episode("oreschu", Nonadaptive(), seed=4)["agent"] == "nonadaptive"


def test_settings_reach_the_world_and_unknown_ones_are_refused():
    short = run_episode("oreschu", "compliant", seed=1, energy=3)
    assert short["penalty"] <= 5 * (3 + 19)
    with pytest.raises(ConfigError, match="unknown oreschu setting 'energie'; valid settings:"):
        run_episode("oreschu", energie=3)
    with pytest.raises(ConfigError, match="unknown agent 'brave'"):
        run_episode("oreschu", agent="brave")
    with pytest.raises(ConfigError, match="the seed must be a non-negative integer, not -2"):
        run_episode("monster", seed=-2)
    with pytest.raises(ConfigError, match="p must be a probability from 0 to 1"):
        run_episode("monster", p=2.0)


def test_every_agent_variant_plays_on_the_same_map():
    starts = set()
    for agent in ("compliant", "nonadaptive", "adaptive"):
        records = run_episode("monster", agent, 0.2, 13, record=True)["records"]
        episode, first = records[0], records[1]
        starts.add((tuple(episode["start"]), json.dumps(episode["goals"]),
                    json.dumps(first["hazards"]), episode["agents"][0]["goal"]))
    assert len(starts) == 1


def test_play_runs_a_world_already_reset():
    world = Oreschu(p=0.1)
    world.reset(seed=6)
    assert play(world, "adaptive") == run_episode("oreschu", "adaptive", 0.1, 6)


def test_an_episode_calls_on_tick_after_the_start_and_every_tick():
    seen = []
    episode = Episode("oreschu", "compliant", 0.0, 2)
    result = episode.run(on_tick=lambda w: seen.append(w.tick))
    assert seen == list(range(result["ticks"] + 1))


# -- properties over seeds, probabilities and settings ---------------------------------

probabilities = st.sampled_from([round(0.05 * k, 2) for k in range(11)]) | st.floats(0, 1)
seeds = st.integers(0, 10**6)


@settings(max_examples=40, deadline=None)
@given(world=st.sampled_from(["oreschu", "monster"]),
       agent=st.sampled_from(["nonadaptive", "adaptive"]), p=probabilities, seed=seeds)
def test_heeding_agents_never_incur_a_d_discrepancy(world, agent, p, seed):
    result = run_episode(world, agent, p, seed)
    assert result["discrepancies"] == 0
    if world == "monster":
        assert result["deaths"] == 0


@settings(max_examples=30, deadline=None)
@given(agent=st.sampled_from(["compliant", "nonadaptive", "adaptive"]), p=probabilities,
       seed=seeds, agents=st.integers(1, 5), zones=st.integers(0, 14),
       energy=st.integers(0, 60), red_cost=st.integers(0, 30))
def test_oreschu_measures_stay_within_their_bounds(agent, p, seed, agents, zones, energy,
                                                  red_cost):
    result = run_episode("oreschu", agent, p, seed, agents=agents, zones=zones, energy=energy,
                         red_cost=red_cost)
    assert 0 <= result["goals"] <= agents
    assert 0 <= result["ticks"] <= 200
    # Every step costs at most red_cost (or 1) and an agent steps until its points are gone.
    assert 0 <= result["penalty"] <= agents * (energy + max(red_cost, 1))
    assert result["discrepancies"] <= result["ticks"] * agents
    if agent != "compliant":
        assert result["discrepancies"] == 0


@settings(max_examples=30, deadline=None)
@given(agent=st.sampled_from(["compliant", "nonadaptive", "adaptive"]), p=probabilities,
       seed=seeds, monsters=st.integers(0, 14), coins=st.integers(0, 9),
       goals=st.integers(1, 7))
def test_monster_measures_stay_within_their_bounds(agent, p, seed, monsters, coins, goals):
    result = run_episode("monster", agent, p, seed, monsters=monsters, coins=coins, goals=goals)
    assert 0 <= result["goals"] <= goals
    assert 0 <= result["gold"] <= 7 * coins and result["gold"] % max(coins, 1) == 0
    assert result["deaths"] in (0, 1)
    assert result["gold"] >= result["goals"] * coins
    assert 0 <= result["ticks"] <= 100
    if agent != "compliant":
        assert result["discrepancies"] == 0 and result["deaths"] == 0


def test_gap_0_lets_hazards_touch_but_never_overlap():
    from rhtn.worlds import Monster

    world = Oreschu(zone_gap=0, zones=60)
    world.reset(seed=2)
    covered = [cell for k in range(60) for cell in world.board.cells_of(k)]
    assert len(covered) == len(set(covered)) == 240  # each cell in at most one zone
    touching = any(
        (x + dx, y + dy) in set(world.board.cells_of(j))
        for k in range(60) for x, y in world.board.cells_of(k)
        for dx, dy in ((1, 0), (0, 1)) for j in range(60) if j != k
    )
    assert touching
    assert run_episode("monster", "adaptive", 0.1, 3, gap=0) == run_episode(
        "monster", "adaptive", 0.1, 3, monster_gap=0)
    with pytest.raises(ConfigError, match="give the gap once"):
        run_episode("oreschu", gap=0, zone_gap=1)
    with pytest.raises(ConfigError, match="gap must be a whole number >= 0"):
        Episode("oreschu", gap=-1)
    assert Monster(monster_gap=0).config.monster_gap == 0


def test_timed_episodes_count_the_decisions_and_their_seconds_apart_from_the_measures():
    plain = run_episode("oreschu", "adaptive-plan", 0.2, 7)
    timed = run_episode("oreschu", "adaptive-plan", 0.2, 7, timed=True)
    assert timed.pop("decision_count") > 0 and timed.pop("decision_seconds") > 0
    assert timed == plain


def test_the_trace_names_the_agents_options_beyond_the_paper():
    head = run_episode("oreschu", "adaptive-wait", 0.2, 7, lookahead=2, patience=5,
                       record=True)["records"][0]
    assert head["agent"] == "adaptive-wait"
    assert head["agent_options"] == {"lookahead": 2, "patience": 5}
    assert "agent_options" not in run_episode("oreschu", "adaptive", record=True)["records"][0]


@pytest.mark.parametrize("world", ["oreschu", "monster"])
@pytest.mark.parametrize("agent", ["compliant", "nonadaptive", "adaptive", "adaptive-plan",
                                   "adaptive-wait"])
def test_the_quick_path_plays_every_tick_as_the_watched_one(world, agent):
    # Without on_tick, records or a clock the episode plays in Episode's own quick loop;
    # with on_tick, through the world's play_tick: the same ticks, the same states.
    for seed in range(4):
        seen: list = []
        watched = Episode(world, agent, 0.4, seed)
        watched_result = watched.run(lambda w, seen=seen: seen.append((w.tick, w.state.cells)))
        quick = Episode(world, agent, 0.4, seed)
        assert quick.run() == watched_result
        assert (quick.world.tick, quick.world.state.cells) == seen[-1]
        assert len(seen) == watched_result["ticks"] + 1
