"""The ablation recorded with rhtn (docs/ablation.md) covers every arm and every claim."""

from __future__ import annotations

from rhtn.lab.ablation import DEFAULTS, ablation_arms, recorded_table
from rhtn.lab.claims import CLAIMS


def test_the_recorded_ablation_has_every_arm_and_every_claim_of_its_worlds():
    table = recorded_table()
    assert table is not None and table.replicates == 5
    assert list(table.ks) == [arm.name for arm in ablation_arms()]
    for arm in ablation_arms():
        claims = {c.ident for c in CLAIMS if c.world in arm.worlds}
        assert set(table.ks[arm.name]) == claims, arm.name
        assert all(0 <= k <= 5 for k in table.ks[arm.name].values())
    assert DEFAULTS in table.ks
