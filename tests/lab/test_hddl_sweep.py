"""``rhtn sweep --world hddl``: an HDDL problem with directives and events as a sweep's world.

On examples/hddl/trucks: the rows stored, a rerun that runs nothing, a process pool of 2
that stores exactly the serial rows, what p sets, a changed file refused, the report and
figures, and one-line errors for missing or malformed files.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from rhtn.cli import main
from rhtn.lab.grid import world_seed
from rhtn.lab.hddl_world import HDDL_WORLD, parse_settings, run_hddl_episode
from rhtn.lab.store import ResultsStore

TRUCKS = Path(__file__).parents[2] / "examples" / "hddl" / "trucks"
MEASURES = ("achieved", "abandoned", "failed", "discrepancies", "actions")


def _sets(folder: Path, *names: str) -> list[str]:
    out = []
    for name in names or ("domain", "problem", "directives", "events"):
        out += ["--set", f"{name}={folder / (name + '.hddl')}"]
    return out


def _sweep(out: Path, *extra: str, folder: Path = TRUCKS, sets: list[str] | None = None) -> int:
    return main(["sweep", "--world", "hddl", *(_sets(folder) if sets is None else sets),
                 "--p", "0,0.3", "--episodes", "3", "--out", str(out), *extra])


def _rows(out: Path) -> list[tuple]:
    with ResultsStore.open(out) as store:
        rows = store.rows()
    return sorted((r["agent"], r["p"], r["episode"], r["seed"], r["ticks"],
                   *(r[m] for m in MEASURES)) for r in rows)


def test_a_sweep_stores_every_episode_and_a_rerun_runs_nothing(tmp_path, capsys):
    assert _sweep(tmp_path / "r", "--backend", "serial") == 0
    assert "18 episodes" in capsys.readouterr().out
    rows = _rows(tmp_path / "r")
    assert len(rows) == 3 * 2 * 3
    assert {r[0] for r in rows} == {"compliant", "nonadaptive", "adaptive"}
    assert {r[3] for r in rows} == {world_seed(0, HDDL_WORLD, k) for k in range(3)}
    # Nonadaptive and Adaptive never end an action in a violating state on trucks.
    assert all(r[8] == 0 for r in rows if r[0] != "compliant")
    assert _sweep(tmp_path / "r", "--backend", "serial") == 0
    assert "0 run now, 18 already stored" in capsys.readouterr().out
    assert _rows(tmp_path / "r") == rows


def test_two_workers_store_the_serial_rows(tmp_path, capsys):
    assert _sweep(tmp_path / "serial", "--backend", "serial") == 0
    assert _sweep(tmp_path / "pool", "--backend", "process", "--workers", "2", "--chunk", "2") == 0
    assert _rows(tmp_path / "pool") == _rows(tmp_path / "serial")


def test_a_sweep_cut_short_resumes_to_the_same_rows(tmp_path, capsys):
    assert _sweep(tmp_path / "whole", "--backend", "serial") == 0
    part = tmp_path / "part"
    assert main(["sweep", "--world", "hddl", *_sets(TRUCKS), "--p", "0", "--episodes", "2",
                 "--agents", "adaptive", "--out", str(part), "--backend", "serial"]) == 0
    assert _sweep(part, "--backend", "serial") == 0
    assert "16 run now, 2 already stored" in capsys.readouterr().out.splitlines()[-1]
    assert _rows(part) == _rows(tmp_path / "whole")


def test_p_sets_the_events_that_make_a_fact_true():
    settings = parse_settings([f"{k}={TRUCKS / (k + '.hddl')}"
                               for k in ("domain", "problem", "directives", "events")])
    seed = world_seed(0, HDDL_WORLD, 0)
    calm = run_hddl_episode(HDDL_WORLD, "compliant", 0.0, seed, **settings)
    stormy = run_hddl_episode(HDDL_WORLD, "compliant", 1.0, seed, **settings)
    assert calm == run_hddl_episode(HDDL_WORLD, "compliant", 0.0, seed, **settings)
    assert calm["seed"] == seed and set(MEASURES) <= set(calm)
    assert stormy != calm  # a town floods every tick at p = 1


def test_a_changed_file_is_refused_and_the_results_kept(tmp_path, capsys):
    folder = tmp_path / "trucks"
    shutil.copytree(TRUCKS, folder)
    out = tmp_path / "r"
    assert _sweep(out, "--backend", "serial", folder=folder) == 0
    before = _rows(out)
    moved = tmp_path / "elsewhere"
    shutil.copytree(folder, moved)  # the same content from other paths: the same results
    assert _sweep(out, "--backend", "serial", folder=moved) == 0
    assert "0 run now, 18 already stored" in capsys.readouterr().out
    events = folder / "events.hddl"
    events.write_text(events.read_text().replace("0.05", "0.06"))
    capsys.readouterr()
    assert _sweep(out, "--backend", "serial", folder=folder) == 2
    err = capsys.readouterr().err
    assert "another hddl configuration" in err and "sha256" in err
    assert _rows(out) == before


def test_report_and_plot_draw_the_hddl_figures(tmp_path, capsys):
    out = tmp_path / "r"
    assert _sweep(out, "--backend", "serial") == 0
    assert main(["report", str(out)]) == 0
    figures = sorted(p.name for p in (out / "figures").glob("*.png"))
    assert figures == sorted(f"hddl_{m}.png" for m in MEASURES)
    summary = (out / "summary.csv").read_text()
    assert "hddl,adaptive,0.3,achieved," in summary
    assert "HDDL" in (out / "REPORT.md").read_text()


def _one_line_error(capsys, *fragments: str) -> None:
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1, err
    for fragment in fragments:
        assert fragment in err, err


def test_a_missing_file_exits_2_with_one_line_and_writes_nothing(tmp_path, capsys):
    missing = f"problem={tmp_path / 'nowhere.hddl'}"
    sets = [*_sets(TRUCKS, "domain", "directives", "events"), "--set", missing]
    assert _sweep(tmp_path / "r", sets=sets) == 2
    _one_line_error(capsys, "nowhere.hddl", "cannot read")
    assert not (tmp_path / "r").exists()


def test_a_malformed_file_exits_2_naming_the_file_and_line(tmp_path, capsys):
    folder = tmp_path / "trucks"
    shutil.copytree(TRUCKS, folder)
    (folder / "events.hddl").write_text(
        "(define (events bad) (:domain trucks)\n  (each-tick 2 (flooded ?l)))\n")
    assert _sweep(tmp_path / "r", folder=folder) == 2
    _one_line_error(capsys, "events.hddl:2")
    assert not (tmp_path / "r").exists()


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--set", "colour=red"], "no setting 'colour'"),
        (["--set", "max_ticks=zero"], "max_ticks takes a whole number"),
        (["--agents", "adaptive-wait"], "not adaptive-wait"),
        (["--gap", "0"], "--gap is a grid worlds' option"),
    ],
)
def test_bad_hddl_options_exit_2_with_one_line(tmp_path, capsys, argv, message):
    assert _sweep(tmp_path / "r", *argv) == 2
    _one_line_error(capsys, message)
    assert not (tmp_path / "r").exists()


def test_domain_and_problem_are_required_and_hddl_runs_alone(tmp_path, capsys):
    assert _sweep(tmp_path / "r", sets=_sets(TRUCKS, "domain")) == 2
    _one_line_error(capsys, "--set problem=FILE")
    assert main(["sweep", "--world", "hddl,oreschu", *_sets(TRUCKS), "--out",
                 str(tmp_path / "r")]) == 2
    _one_line_error(capsys, "hddl is swept alone")


def test_an_events_file_without_a_fact_setting_each_tick_event_is_refused(tmp_path, capsys):
    folder = tmp_path / "trucks"
    shutil.copytree(TRUCKS, folder)
    (folder / "events.hddl").write_text(
        "(define (events dry) (:domain trucks)\n  (at 1 (flooded north)))\n")
    assert _sweep(tmp_path / "r", folder=folder) == 2
    _one_line_error(capsys, "(each-tick P (pred ...))", "there is none")
