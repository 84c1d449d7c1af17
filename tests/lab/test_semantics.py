"""A results file made under other world rules (another semantics version) is refused."""

from __future__ import annotations

import json
import sqlite3

import pytest

from rhtn.lab.grid import Grid
from rhtn.lab.store import ResultsFileError
from rhtn.lab.sweep import run_sweep, world_configs
from rhtn.worlds.readings import SEMANTICS_VERSION

GRID = Grid(("oreschu",), ("compliant",), (0.0,), 2)


def _as_version_1(path):
    """Rewrite the stored configuration as the rules before version 2 recorded it."""
    db = sqlite3.connect(path)
    (text,) = db.execute("SELECT config_json FROM worlds WHERE world = 'oreschu'").fetchone()
    config = json.loads(text)
    for name in ("semantics", "step_order", "abandon_covered_goal", "repair_ties"):
        config.pop(name)
    db.execute("UPDATE worlds SET config_json = ?, config_hash = 'old'", (json.dumps(config),))
    db.commit()
    db.close()


def test_the_settings_record_the_semantics_version():
    (_, settings), = world_configs(("oreschu",)).values()
    assert settings["semantics"] == SEMANTICS_VERSION == 2


def test_a_file_of_semantics_version_1_is_refused_naming_what_differs_and_how_to_start_over(
    tmp_path,
):
    result = run_sweep(GRID, tmp_path, backend="serial")
    _as_version_1(result.path)
    before = result.path.read_bytes()
    with pytest.raises(ResultsFileError) as err:
        run_sweep(Grid(("oreschu",), ("compliant",), (0.0, 0.5), 2), tmp_path, backend="serial")
    message = str(err.value)
    assert "made under the worlds' semantics version 1, and this rhtn runs version 2" in message
    assert "abandon_covered_goal, repair_ties, step_order" in message
    assert "never mixed" in message and "another --out directory" in message
    assert result.path.read_bytes() == before


def test_a_file_of_the_same_semantics_resumes(tmp_path):
    run_sweep(GRID, tmp_path, backend="serial")
    again = run_sweep(GRID, tmp_path, backend="serial")
    assert again.ran == 0 and again.already_stored == 2
