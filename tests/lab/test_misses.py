"""The report names, for each claim not reproduced, the readings that reproduce it."""

from __future__ import annotations

from rhtn.lab import ablation
from rhtn.lab.ablation import AblationTable, misses_section
from rhtn.lab.claims import CLAIMS, FAILS, HOLDS
from rhtn.lab.replicates import Tally

CONFIGS = {"oreschu": ("h", {"semantics": 2, "step_order": "larger"})}


def tallies():
    a, b = CLAIMS[:2]
    return [Tally(a, (HOLDS,) * 5), Tally(b, (FAILS, FAILS, HOLDS, FAILS, FAILS))]


TABLE = AblationTable(
    5,
    {"spec-v2": {CLAIMS[1].ident: 1}, "step_order=vertical": {CLAIMS[1].ident: 4},
     "repair_stay=true": {CLAIMS[1].ident: 2}},
    "a recorded ablation",
)


def test_a_miss_names_the_readings_that_reproduce_it(tmp_path, monkeypatch):
    monkeypatch.setattr(ablation, "recorded_table", lambda: TABLE)
    monkeypatch.setattr(ablation, "_is_spec_v2", lambda configs: True)
    lines = misses_section(tmp_path, tallies(), CONFIGS)
    assert "these lines come from a recorded ablation" in " ".join(lines)
    assert lines[-1] == (
        "- O-RESCHU goals, Nonadaptive (holds in 1 of 5): reproduced under "
        "`step_order=vertical` (4 of 5)"
    )


def test_without_any_ablation_the_report_says_it_cannot_name_readings(tmp_path, monkeypatch):
    monkeypatch.setattr(ablation, "recorded_table", lambda: None)
    lines = misses_section(tmp_path, tallies(), CONFIGS)
    assert "No ablation was run beside these results, and none recorded" in " ".join(lines)
    assert lines[-1] == "- O-RESCHU goals, Nonadaptive (holds in 1 of 5): not known"


def test_an_ablation_beside_the_results_is_linked_and_read(tmp_path):
    (tmp_path / "ablation").mkdir()
    ident = CLAIMS[1].ident
    (tmp_path / "ablation" / "ablation.csv").write_text(
        f"arm,replicates,reproduced,tested,k:{ident}\nspec-v2,5,0,1,1\nzone_gap=0,5,0,1,3\n"
    )
    lines = misses_section(tmp_path, tallies(), CONFIGS)
    assert "[ablation/ABLATION.md](ablation/ABLATION.md)" in " ".join(lines)
    assert lines[-1].endswith("no reading of docs/worlds.md flips it")
