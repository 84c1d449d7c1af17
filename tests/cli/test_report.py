"""``rhtn report DIR``: REPORT.md, summary.csv and figures from a small real sweep."""

import csv

import pytest

from rhtn.cli import main
from rhtn.lab.claims import CLAIMS


def test_report_of_a_small_sweep_writes_the_report_csv_and_figures(tmp_path, capsys):
    sweep = ["sweep", "--world", "oreschu", "--p", "0:0.5:0.25", "--episodes", "4"]
    assert main([*sweep, "--out", str(tmp_path), "--backend", "serial"]) == 0
    assert main(["report", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "paper's claims:" in out
    text = (tmp_path / "REPORT.md").read_text()
    # every claim of the paper's table has its row, with a verdict
    rows = [line for line in text.splitlines() if line.startswith("| O-RESCHU |")
            or line.startswith("| MONSTER |")]  # fmt: skip
    assert len(rows) == len(CLAIMS)
    assert all(
        any(mark in row for mark in ("| holds |", "| **does not hold** |", "| not tested |"))
        for row in rows
    )
    with (tmp_path / "summary.csv").open() as handle:
        lines = list(csv.DictReader(handle))
    assert len(lines) == 3 * 3 * 3  # agents x p x O-RESCHU measures
    assert {line["measure"] for line in lines} == {"goals", "penalty", "discrepancies"}
    assert all(line["n"] == "4" for line in lines)
    assert len(list((tmp_path / "figures").glob("*.png"))) == 3


def test_report_refuses_a_foreign_database(tmp_path, capsys):
    import sqlite3

    db = sqlite3.connect(tmp_path / "results.sqlite")
    db.execute("CREATE TABLE t (x)")
    db.commit()
    db.close()
    assert main(["report", str(tmp_path)]) == 2
    assert "SQLite database of another kind" in capsys.readouterr().err
    assert not (tmp_path / "REPORT.md").exists()


def _small_results(tmp_path):
    sweep = ["sweep", "--world", "oreschu", "--p", "0", "--episodes", "2", "--agents", "adaptive"]
    assert main([*sweep, "--out", str(tmp_path), "--backend", "serial"]) == 0


def _snapshot(directory):
    return {p: p.read_bytes() if p.is_file() else None for p in directory.rglob("*")}


@pytest.mark.parametrize("blocker", ["REPORT.md", "summary.csv", "figures/oreschu_goals.png"])
def test_a_folder_in_place_of_an_output_is_refused_before_anything_is_written(
    tmp_path, capsys, blocker
):
    _small_results(tmp_path)
    (tmp_path / blocker).mkdir(parents=True)
    before = _snapshot(tmp_path)
    assert main(["report", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"{blocker}: it is a folder" in err
    assert _snapshot(tmp_path) == before


def test_a_report_over_an_earlier_one_keeps_it_when_an_output_is_blocked(tmp_path, capsys):
    _small_results(tmp_path)
    assert main(["report", str(tmp_path)]) == 0
    (tmp_path / "figures" / "oreschu_penalty.png").unlink()
    (tmp_path / "figures" / "oreschu_penalty.png").mkdir()
    before = _snapshot(tmp_path)
    assert main(["report", str(tmp_path)]) == 2
    assert _snapshot(tmp_path) == before  # summary.csv and REPORT.md were not rewritten


def test_a_file_in_place_of_the_figures_folder_is_refused(tmp_path, capsys):
    _small_results(tmp_path)
    (tmp_path / "figures").write_text("not a folder")
    for command in ("report", "plot"):
        assert main([command, str(tmp_path)]) == 2
        assert "figures: it is a file, not a folder" in capsys.readouterr().err
    assert not (tmp_path / "REPORT.md").exists() and not (tmp_path / "summary.csv").exists()
