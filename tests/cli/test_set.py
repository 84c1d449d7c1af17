"""``--set`` on run and sweep: SPEC section 5's readings as settings from the command line."""

from __future__ import annotations

import json

import pytest

from rhtn.cli import main


def test_run_takes_a_reading_and_it_changes_the_episode(capsys):
    runs = []
    for seed in range(6):
        main(["run", "oreschu", "--seed", str(seed), "--json"])
        default = json.loads(capsys.readouterr().out)
        main(["run", "oreschu", "--seed", str(seed), "--json", "--set", "step_order=vertical",
              "--set", "abandon_covered_goal=false"])
        runs.append(default != json.loads(capsys.readouterr().out))
    assert any(runs)


def test_sweep_applies_a_reading_only_to_the_worlds_that_have_it(tmp_path, capsys):
    out = tmp_path / "r"
    assert main(["sweep", "--episodes", "1", "--p", "0", "--backend", "serial",
                 "--set", "fight_before_gold=no", "--out", str(out)]) == 0
    from rhtn.lab.store import ResultsStore

    with ResultsStore.open(out) as store:
        configs = store.world_configs()
    assert configs["monster"][1]["fight_before_gold"] is False
    assert "fight_before_gold" not in configs["oreschu"][1]


@pytest.mark.parametrize(
    ("item", "message"),
    [
        ("colour=red", "--set 'colour=red': no world of this run (oreschu, monster) has a "
                       "setting 'colour'"),
        ("step_order=up", "oreschu: step_order must be one of larger, vertical, horizontal, "
                          "alternate, random, not 'up'"),
        ("repair_stay", "--set 'repair_stay': write a setting as key=value"),
        ("p=0.2", "--set p=...: p is swept, give it with --p"),
    ],
)
def test_sweep_refuses_a_bad_setting_in_one_line(tmp_path, capsys, item, message):
    code = main(["sweep", "--episodes", "1", "--p", "0", "--set", item, "--out", str(tmp_path)])
    assert code == 2
    assert message in capsys.readouterr().err
    assert not (tmp_path / "results.sqlite").exists()
