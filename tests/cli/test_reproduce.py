"""``rhtn reproduce``: the paper's grid, then the figures and the report, in one command.

The paper's grid itself (6,600 episodes) is pinned in tests/lab/test_grid.py; here it is
swapped for a small one so the test takes a second, and the command's wiring is checked.
"""

from rhtn.cli import main
from rhtn.lab import grid as grid_module
from rhtn.lab.grid import PAPER_AGENTS, Grid


def test_reproduce_sweeps_the_paper_grid_then_writes_figures_and_report(
    tmp_path, capsys, monkeypatch
):
    asked = []

    def small_paper_grid(base_seed=0):
        asked.append(base_seed)
        return Grid(("oreschu", "monster"), PAPER_AGENTS, (0.0, 0.25, 0.5), 2, base_seed)

    monkeypatch.setattr(grid_module, "paper_grid", small_paper_grid)
    out = tmp_path / "results"
    assert main(["reproduce", "--out", str(out), "--backend", "serial", "--seed", "4"]) == 0
    assert asked == [4]
    printed = capsys.readouterr().out
    assert "36 episodes" in printed and "paper's claims:" in printed
    assert (out / "results.sqlite").exists()
    assert (out / "summary.csv").exists()
    assert len(list((out / "figures").glob("*.png"))) == 7
    text = (out / "REPORT.md").read_text()
    assert "| MONSTER | deaths | Compliant | over 0.5 |" in text
    # a second run finds every episode stored
    assert main(["reproduce", "--out", str(out), "--backend", "serial", "--seed", "4"]) == 0
    assert "0 run now, 36 already stored" in capsys.readouterr().out
