"""REPORT.md and summary.csv, written from a results file of known rows."""

import csv
import math

from rhtn.lab.grid import EpisodeSpec
from rhtn.lab.report import SUMMARY_COLUMNS, write_report
from rhtn.lab.store import ResultsStore, episode_row


def _fill(directory, goals_by_agent, ps=("0", "0.25", "0.5"), episodes=4):
    with ResultsStore.open(directory, create=True) as store:
        store.bind_base_seed(0)
        store.bind_world("oreschu", "h1", {"energy": 38})
        rows = []
        for agent, goals in goals_by_agent.items():
            for p in ps:
                for k in range(episodes):
                    spec = EpisodeSpec("oreschu", agent, p, k, seed=k)
                    result = {"ticks": 10, "goals": goals + k % 2, "penalty": 100 - 10 * k,
                              "discrepancies": 0}  # fmt: skip
                    rows.append(episode_row(spec, result, "h1"))
        store.write(rows)


def test_summary_csv_has_the_exact_columns_and_one_line_per_cell(tmp_path):
    _fill(tmp_path, {"compliant": 2, "adaptive": 4})
    files = write_report(tmp_path)
    with files.summary.open() as handle:
        lines = list(csv.reader(handle))
    assert tuple(lines[0]) == SUMMARY_COLUMNS == (
        "world", "agent", "p", "measure", "mean", "ci_low", "ci_high", "n"
    )  # fmt: skip
    body = lines[1:]
    assert len(body) == 2 * 3 * 3  # agents x p x measures
    first = dict(zip(SUMMARY_COLUMNS, body[0], strict=True))
    assert (first["world"], first["agent"], first["p"], first["measure"]) == (
        "oreschu", "adaptive", "0", "goals"
    )  # fmt: skip
    # goals 4, 5, 4, 5: mean 4.5, s = sqrt(1/3), half = t(0.975, 3) * s / 2
    half = 3.1824463 * math.sqrt(1 / 3) / 2
    assert float(first["mean"]) == 4.5
    assert math.isclose(float(first["ci_low"]), 4.5 - half, abs_tol=1e-6)
    assert first["n"] == "4"


def test_report_has_configuration_claims_figures_and_tables(tmp_path):
    _fill(tmp_path, {"compliant": 2, "nonadaptive": 2, "adaptive": 4})
    files = write_report(tmp_path)
    text = files.report.read_text()
    assert "## Configuration" in text and "base seed: 0" in text
    assert "configuration hash `h1`" in text and '"energy": 38' in text
    assert "## The paper's claims against the measured values" in text
    assert "| O-RESCHU | goals | Adaptive | 4-4.5 |" in text
    assert "![O-RESCHU: goals achieved per episode (of 5)](figures/oreschu_goals.png)" in text
    assert "| 0.25 | 2.5 [" in text
    assert all(path.exists() for path in files.figures)
    assert len(files.figures) == 3
    # every claim that does not hold carries a sentence on why
    for verdict in files.verdicts:
        assert (verdict.status == "holds") == (verdict.why == "")


def test_claims_are_marked_on_the_report_of_a_small_sweep(tmp_path):
    _fill(tmp_path, {"compliant": 2, "nonadaptive": 2, "adaptive": 4})
    verdicts = {v.claim.ident: v for v in write_report(tmp_path).verdicts}
    assert verdicts["oreschu.goals.adaptive"].status == "holds"  # 4-5, CI overlaps 4-4.5
    assert verdicts["oreschu.discrepancies.adaptive"].status == "holds"
    assert verdicts["oreschu.penalty.nonadaptive"].status == "does not hold"  # ties Compliant
    assert verdicts["monster.goals.adaptive"].status == "not tested"


def test_a_single_episode_cell_has_empty_bounds_in_the_csv(tmp_path):
    _fill(tmp_path, {"adaptive": 4}, ps=("0",), episodes=1)
    files = write_report(tmp_path)
    row = files.summary.read_text().splitlines()[1].split(",")
    assert row[5:] == ["", "", "1"]
    assert "4 (n=1)" in files.report.read_text()


def test_an_interval_is_clipped_to_the_measures_bounds_and_the_results_path_is_relative(
    tmp_path,
):
    _fill(tmp_path, {"adaptive": 4})  # goals 4, 5, 4, 5 of 5: the t interval reaches 5.42
    files = write_report(tmp_path)
    with files.summary.open() as handle:
        goals = [r for r in csv.DictReader(handle) if r["measure"] == "goals"]
    assert goals and all(float(r["ci_high"]) == 5.0 for r in goals)
    assert all(float(r["ci_low"]) < 4.5 for r in goals)
    text = files.report.read_text()
    assert "- results file: `results.sqlite`," in text
    assert str(tmp_path) not in text
