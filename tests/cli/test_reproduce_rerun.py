"""A second ``rhtn reproduce`` on a finished results directory simulates nothing and
draws no figure: it only reads the store back and rewrites the report."""

from rhtn.cli import main
from rhtn.lab import figures
from rhtn.lab import grid as grid_module
from rhtn.lab.grid import Grid
from rhtn.worlds.variants import PAPER_VARIANTS


def test_reproduce_again_runs_no_episode_and_draws_no_figure(tmp_path, capsys, monkeypatch):
    def small_paper_grid(base_seed=0):
        return Grid(("oreschu", "monster"), PAPER_VARIANTS, (0.0, 0.5), 2, base_seed)

    monkeypatch.setattr(grid_module, "paper_grid", small_paper_grid)
    out = tmp_path / "results"
    argv = ["reproduce", "--out", str(out), "--backend", "serial", "--replicates", "2"]
    assert main(argv) == 0
    report = (out / "REPORT.md").read_text()
    pictures = {p.name: p.stat().st_mtime_ns for p in (out / "figures").glob("*.png")}
    assert len(pictures) == 7
    capsys.readouterr()

    def no_episode(*args, **kwargs):
        raise AssertionError("a finished store needs no simulation")

    def no_figure(*args, **kwargs):
        raise AssertionError("unchanged data needs no figure drawn")

    monkeypatch.setattr("rhtn.run_episode", no_episode)
    monkeypatch.setattr("rhtn.worlds.episode.Episode.run", no_episode)
    monkeypatch.setattr(figures, "_draw", no_figure)
    assert main(argv) == 0
    assert "0 run now, 24 already stored" in capsys.readouterr().out
    assert (out / "REPORT.md").read_text() == report
    assert {p.name: p.stat().st_mtime_ns for p in (out / "figures").glob("*.png")} == pictures
