"""Replicate seed sets: each claim tested per replicate, "holds in k of R", the 4-of-5 rule."""

from __future__ import annotations

import pytest

from rhtn.errors import ConfigError
from rhtn.lab.claims import CLAIMS, FAILS, HOLDS, UNTESTED, Verdict, check_claims
from rhtn.lab.grid import Grid
from rhtn.lab.replicates import (
    found_replicates,
    replicate_dir,
    replicate_verdicts,
    reproduced_at,
    run_replicates,
    tally,
)
from rhtn.lab.report import load_cells, write_report
from rhtn.worlds.variants import PAPER_VARIANTS


def test_the_rule_is_four_fifths_rounded_up():
    assert [reproduced_at(r) for r in (1, 2, 3, 4, 5, 6, 10)] == [1, 2, 3, 4, 4, 5, 8]
    with pytest.raises(ConfigError, match="--replicates must be a whole number >= 1"):
        run_replicates(lambda seed: None, "x", 0)


def test_a_tally_counts_by_hand():
    claim_a, claim_b = CLAIMS[:2]

    def verdicts(a, b):
        return [Verdict(claim_a, a, "", ""), Verdict(claim_b, b, "", "")]

    per_replicate = [
        verdicts(HOLDS, FAILS),
        verdicts(HOLDS, HOLDS),
        verdicts(FAILS, HOLDS),
        verdicts(HOLDS, UNTESTED),
        verdicts(HOLDS, FAILS),
    ]
    a, b = tally(per_replicate)
    assert (a.holds, a.replicates, a.reproduced, a.text()) == (4, 5, True, "holds in 4 of 5")
    assert (b.holds, b.reproduced, b.tested) == (2, False, True)


def tiny(seed):
    return Grid(("oreschu", "monster"), PAPER_VARIANTS, (0.0, 0.5), 3, seed)


def test_replicates_run_on_their_own_seeds_and_the_report_counts_each(tmp_path):
    results = run_replicates(tiny, tmp_path, 3, base_seed=0, backend="serial")
    assert [r.ran for r in results] == [36, 36, 36]
    assert found_replicates(tmp_path) == 3
    assert replicate_dir(tmp_path, 2) == tmp_path / "replicates" / "replicate-2"
    # By hand: each replicate's own verdicts, counted claim by claim.
    own = [check_claims(load_cells(replicate_dir(tmp_path, r))[0]) for r in range(3)]
    seeds = [load_cells(replicate_dir(tmp_path, r))[2]["base_seed"] for r in range(3)]
    assert seeds == ["0", "1", "2"]
    expected = [sum(v[i].status == HOLDS for v in own) for i in range(len(CLAIMS))]
    files = write_report(tmp_path)
    assert [t.holds for t in files.tallies] == expected
    assert [t.replicates for t in files.tallies] == [3] * len(CLAIMS)
    assert any(0 < k < 3 for k in expected), "the replicates should disagree somewhere"
    text = files.report.read_text()
    reproduced = sum(k == 3 for k in expected)
    holding = sum(v.status == HOLDS for v in own[0])
    assert (f"{holding} of the 21 claims hold on replicate 0 (the paper's seed set); "
            f"{reproduced} of 21 are reproduced: they hold in at least 3 of the 3 "
            f"replicates") in text
    assert "holds in" in text
    # An explicit R reads only that many.
    assert [t.replicates for t in write_report(tmp_path, replicates=2).tallies] == [2] * 21


def test_a_replicate_of_another_configuration_is_refused(tmp_path):
    from rhtn.lab.store import ResultsFileError

    run_replicates(tiny, tmp_path, 1, backend="serial")
    run_replicates(tiny, tmp_path / "replicates" / "replicate-1", 1, backend="serial",
                   overrides={"oreschu": {"step_order": "vertical"}}, base_seed=1)
    with pytest.raises(ResultsFileError, match="the replicates of one report share one"):
        replicate_verdicts(tmp_path, worlds={"oreschu": load_cells(tmp_path)[1]["oreschu"][0]})
