"""The ablation: one arm per reading value, SPEC v1 and v2, k of R per claim, on a tiny grid."""

from __future__ import annotations

import csv

from rhtn.cli import main
from rhtn.lab import ablation
from rhtn.lab.ablation import ablation_arms, read_table, run_ablation, write_ablation
from rhtn.lab.claims import CLAIMS, HOLDS, check_claims
from rhtn.lab.grid import Grid
from rhtn.lab.replicates import replicate_dir
from rhtn.lab.report import load_cells
from rhtn.lab.store import ResultsStore
from rhtn.worlds.variants import PAPER_VARIANTS


def tiny(worlds, seed):
    return Grid(worlds, PAPER_VARIANTS, (0.0, 0.5), 2, seed)


def test_the_arms_are_the_defaults_every_other_value_and_spec_v1():
    arms = {arm.name: arm for arm in ablation_arms()}
    assert next(iter(arms)) == "spec-v2" and list(arms)[-1] == "spec-v1"
    assert arms["step_order=vertical"].settings == {
        "oreschu": {"step_order": "vertical"}, "monster": {"step_order": "vertical"},
    }
    assert arms["zone_gap=0"].settings == {
        "oreschu": {"zone_gap": 0}, "monster": {"monster_gap": 0},
    }
    assert arms["fight_before_gold=false"].worlds == ("monster",)
    assert arms["separate_starts=true"].worlds == ("oreschu",)
    assert arms["spec-v1"].settings == {
        "oreschu": {"step_order": "vertical", "abandon_covered_goal": False},
        "monster": {"step_order": "vertical"},
    }
    # 4 step orders, 1 abandon, 2 ties, 1 each for stay, reversal, distance, timing,
    # avoidance, gap, shared, separate, fight, reassign; then the two whole sets.
    assert len(arms) == 4 + 1 + 2 + 10 + 2
    assert [a.name for a in ablation_arms(["monster"])].count("shared_destinations=true") == 0


def test_an_ablation_on_a_tiny_grid_counts_k_of_r_by_hand_and_resumes(
    tmp_path, capsys, monkeypatch
):
    monkeypatch.setattr(ablation, "paper_world_grid", tiny)
    out = tmp_path / "abl"
    run_ablation(out, replicates=2, grid=tiny, backend="serial")
    report, table, figure, _results = write_ablation(out, 2, grid=tiny)
    assert report.exists() and figure.stat().st_size > 0
    rows = {row["arm"]: row for row in csv.DictReader(table.open())}
    assert set(rows) == {arm.name for arm in ablation_arms()}
    for arm in ("spec-v2", "step_order=vertical", "fight_before_gold=false"):
        directory = out / arm.replace("=", "-")
        own = [check_claims(load_cells(replicate_dir(directory, r))[0]) for r in range(2)]
        for i, claim in enumerate(CLAIMS):
            written = rows[arm][f"k:{claim.ident}"]
            if arm == "fight_before_gold=false" and claim.world == "oreschu":
                assert written == ""  # the arm runs MONSTER only
                continue
            assert int(written) == sum(v[i].status == HOLDS for v in own), (arm, claim.ident)
    # A pooled mean, by hand: every episode of every p and replicate.
    rows_v2 = []
    for rep in range(2):
        with ResultsStore.open(replicate_dir(out / "spec-v2", rep)) as store:
            rows_v2 += [r for r in store.rows()
                        if r["world"] == "monster" and r["agent"] == "compliant"]
    mean = sum(r["gold"] for r in rows_v2) / len(rows_v2)
    assert float(rows["spec-v2"]["mean:monster.gold.compliant"]) == mean
    text = report.read_text()
    assert "| `step_order=vertical` | O-RESCHU, MONSTER |" in text
    table_read = read_table(table, "here")
    assert table_read.replicates == 2
    # Run again: every episode is stored, nothing runs.
    capsys.readouterr()
    assert main(["ablate", "--out", str(out), "--replicates", "2", "--backend", "serial"]) == 0
    printed = capsys.readouterr().out
    assert printed.count(": 0 run now, 12 already stored") + printed.count(
        ": 0 run now, 24 already stored") == 2 * len(ablation_arms())
    # A stopped arm is listed as not run, the others are still written.
    import shutil

    shutil.rmtree(out / "repair_stay-true" / "replicates")
    report, table, _, results = write_ablation(out, 2, grid=tiny)
    assert "repair_stay=true" not in {r.arm.name for r in results}
    assert "**Not run yet**" in report.read_text() and "`repair_stay=true`" in report.read_text()


def test_the_cli_runs_one_world_and_refuses_bad_replicates(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(ablation, "paper_world_grid", tiny)
    out = tmp_path / "abl"
    assert main(["ablate", "--world", "monster", "--replicates", "1", "--out", str(out),
                 "--backend", "serial"]) == 0
    printed = capsys.readouterr().out
    assert "spec-v1, replicate 0: 12 episodes" in printed
    assert "spec-v2: " in printed and "claims reproduced" in printed
    assert not (out / "shared_destinations-true").exists()
    assert main(["ablate", "--replicates", "0", "--out", str(out)]) == 2
    assert "--replicates must be a whole number >= 1" in capsys.readouterr().err
    assert main(["ablate", "--list"]) == 0
    assert "step_order (oreschu: step_order, monster: step_order)" in capsys.readouterr().out
