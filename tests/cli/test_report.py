"""``rhtn report DIR``: REPORT.md, summary.csv and figures from a small real sweep."""

import csv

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
