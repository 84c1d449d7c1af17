"""The extended experiment: arms beyond the paper, the timed pass, the report's section."""

from __future__ import annotations

import json

from rhtn.lab.extended import (
    ARMS,
    EXTENDED_DIR,
    TIMING_FILE,
    Arm,
    extended_section,
    load_arms,
    run_extended,
    time_decisions,
)
from rhtn.lab.grid import Grid
from rhtn.lab.store import ResultsStore

SMALL_ARMS = (
    Arm("base", "the paper's worlds", ("adaptive", "adaptive-plan")),
    Arm("wind-0.1", "wind q = 0.1", ("adaptive", "adaptive-plan"), wind=0.1),
    Arm("lookahead-3", "lookahead 3", ("adaptive",), lookahead=3),
)


def small_grid(arm, base_seed=0):
    return Grid(("oreschu", "monster"), arm.agents, (0.0, 0.3), 3, base_seed)


def test_the_arms_run_every_variant_and_the_options_beyond_the_paper():
    assert [arm.label for arm in ARMS] == ["base", "lookahead-3", "wind-0.1"]
    assert ARMS[0].agents == ("compliant", "nonadaptive", "adaptive", "adaptive-plan",
                              "adaptive-wait")
    assert "compliant" not in ARMS[1].agents  # it ignores directives: nothing to look for
    assert ARMS[0].overrides() == {} and ARMS[2].overrides() == {"wind": 0.1}
    assert ARMS[1].overrides() == {"lookahead": 3}


def test_each_arm_is_a_results_directory_of_its_own_configuration(tmp_path):
    results = run_extended(tmp_path, 5, arms=SMALL_ARMS, grid_of=small_grid, backend="serial")
    assert [r.ran for r in results] == [24, 24, 12]
    hashes = {}
    for arm in SMALL_ARMS:
        with ResultsStore.open(tmp_path / EXTENDED_DIR / arm.label) as store:
            hashes[arm.label] = store.world_configs()["oreschu"][0]
            assert store.meta()["base_seed"] == "5"
    assert len(set(hashes.values())) == 3  # wind and lookahead each change the hash
    rows = load_arms(tmp_path, SMALL_ARMS)
    base = {(r["world"], r["agent"], r["p"], r["episode"]): r["seed"] for r in rows["base"]}
    windy = {(r["world"], r["agent"], r["p"], r["episode"]): r["seed"] for r in rows["wind-0.1"]}
    assert base == windy  # the same world seeds in every arm
    again = run_extended(tmp_path, 5, arms=SMALL_ARMS, grid_of=small_grid, backend="serial")
    assert [r.ran for r in again] == [0, 0, 0]


def test_the_timed_pass_writes_time_per_decision_outside_the_store(tmp_path):
    path = time_decisions(tmp_path, arms=SMALL_ARMS[:1], grid_of=small_grid, episodes=2)
    assert path == tmp_path / EXTENDED_DIR / TIMING_FILE
    table = json.loads(path.read_text())
    entry = table["arms"]["base"]["oreschu"]["adaptive-plan"]
    assert entry["episodes"] == 4 and entry["decisions"] > 0 and entry["us_per_decision"] > 0


def test_the_section_compares_each_variant_on_the_same_episodes_and_draws_figures(tmp_path):
    run_extended(tmp_path, 0, arms=SMALL_ARMS, grid_of=small_grid, backend="serial")
    time_decisions(tmp_path, arms=SMALL_ARMS, grid_of=small_grid, episodes=1)
    lines = extended_section(tmp_path, SMALL_ARMS)
    text = "\n".join(lines)
    assert lines[0] == "## Beyond the paper"
    assert "| wind q = 0.1 | adaptive-plan |" in text and "| adaptive-plan, base |" in text
    assert "### Expectations" in text and "adaptive-plan: more goals than adaptive" in text
    assert "### What wind does" in text and "without wind (Δ" in text
    assert (tmp_path / "figures" / "extended-base" / "oreschu_goals.png").exists()
    assert (tmp_path / "figures" / "extended-wind-0.1" / "monster_deaths.png").exists()


def test_without_extended_results_there_is_no_section(tmp_path):
    assert extended_section(tmp_path) == []
