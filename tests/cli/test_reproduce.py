"""``rhtn reproduce``: the paper's grid, then the figures and the report, in one command.

The paper's grid itself (6,600 episodes) is pinned in tests/lab/test_grid.py; here it is
swapped for a small one so the test takes a second, and the command's wiring is checked.
"""

from rhtn.cli import main
from rhtn.lab import grid as grid_module
from rhtn.lab.grid import Grid
from rhtn.worlds.variants import PAPER_VARIANTS


def test_reproduce_sweeps_the_paper_grid_then_writes_figures_and_report(
    tmp_path, capsys, monkeypatch
):
    asked = []

    def small_paper_grid(base_seed=0):
        asked.append(base_seed)
        return Grid(("oreschu", "monster"), PAPER_VARIANTS, (0.0, 0.25, 0.5), 2, base_seed)

    monkeypatch.setattr(grid_module, "paper_grid", small_paper_grid)
    out = tmp_path / "results"
    assert main(["reproduce", "--out", str(out), "--backend", "serial", "--seed", "4"]) == 0
    assert asked == [4, 5, 6, 7, 8]  # five replicates, replicate r with base seed 4 + r
    printed = capsys.readouterr().out
    assert "36 episodes" in printed and "paper's claims:" in printed
    assert "replicate 4 (base seed 8): 36 episodes" in printed
    assert "are reproduced: they hold in at least 4 of the 5 replicates" in printed
    assert (out / "results.sqlite").exists()
    assert (out / "replicates" / "replicate-4" / "results.sqlite").exists()
    assert (out / "summary.csv").exists()
    assert len(list((out / "figures").glob("*.png"))) == 7
    text = (out / "REPORT.md").read_text()
    assert "| MONSTER | deaths | Compliant | over 0.5 |" in text
    assert "- replicates: 5 independent seed sets, replicate r with base seed 4 + r" in text
    assert "`step_order=larger`" in text and "`fight_before_gold=true`" in text
    # a second run finds every episode stored
    assert main(["reproduce", "--out", str(out), "--backend", "serial", "--seed", "4"]) == 0
    assert "0 run now, 36 already stored" in capsys.readouterr().out


def test_reproduce_takes_readings_and_fewer_replicates(tmp_path, capsys, monkeypatch):
    def small_paper_grid(base_seed=0):
        return Grid(("oreschu", "monster"), PAPER_VARIANTS, (0.0, 0.5), 1, base_seed)

    monkeypatch.setattr(grid_module, "paper_grid", small_paper_grid)
    out = tmp_path / "results"
    assert main(["reproduce", "--out", str(out), "--backend", "serial", "--replicates", "2",
                 "--set", "step_order=vertical"]) == 0
    assert "at least 2 of the 2 replicates" in capsys.readouterr().out
    text = (out / "REPORT.md").read_text()
    assert "`step_order=vertical` (not the default of docs/worlds.md)" in text
    assert main(["reproduce", "--out", str(out), "--replicates", "0"]) == 2
    assert "--replicates must be a whole number >= 1, not 0" in capsys.readouterr().err


def test_reproduce_extended_adds_the_arms_beyond_the_paper_to_the_report(
    tmp_path, capsys, monkeypatch
):
    from rhtn.lab import extended

    def small_paper_grid(base_seed=0):
        return Grid(("oreschu", "monster"), PAPER_VARIANTS, (0.0, 0.5), 2, base_seed)

    def small_arm_grid(arm, base_seed=0):
        return Grid(("oreschu", "monster"), arm.agents, (0.0, 0.5), 2, base_seed)

    monkeypatch.setattr(grid_module, "paper_grid", small_paper_grid)
    monkeypatch.setattr(extended, "arm_grid", small_arm_grid)
    out = tmp_path / "results"
    assert main(["reproduce", "--out", str(out), "--backend", "serial", "--extended",
                 "--replicates", "1"]) == 0
    printed = capsys.readouterr().out
    assert "base: 40 episodes" in printed and "wind-0.1: 40 episodes" in printed
    assert (out / "extended" / "timing.json").exists()
    text = (out / "REPORT.md").read_text()
    assert "## Beyond the paper" in text and "| lookahead 3 | adaptive-wait |" in text
    assert "figures/extended-base/oreschu_goals.png" in text
    assert len(list((out / "figures").glob("*.png"))) == 7  # the paper's figures unchanged
