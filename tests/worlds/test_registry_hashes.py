"""The configuration hashes results are filed under never change by a refactor.

The results store refuses a sweep whose configuration hash differs from the file's, so
a refactor of the configuration classes that changed a hash would orphan every results
directory made before it. These digests were taken before the configuration classes
shared their settings' declarations; only a deliberate change of the worlds' semantics
(:data:`rhtn.worlds.readings.SEMANTICS_VERSION`) or of a default may change them.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from rhtn.lab.sweep import world_configs
from rhtn.worlds.config import MonsterConfig, OreschuConfig

PLUGIN_SRC = Path(__file__).resolve().parents[2] / "examples" / "plugin-world" / "src"


@pytest.mark.parametrize(
    ("config", "digest"),
    [
        (OreschuConfig(), "2727dc7b0886a166bb45ebe8fde055213e86d51ef455c8c9f015262f4690695c"),
        (MonsterConfig(), "49e1db9ad300f86417f831568d387e11a6f100c6a52a2e8117aeb923adeeee57"),
        (OreschuConfig(p=0.35), "2727dc7b0886a166bb45ebe8fde055213e86d51ef455c8c9f015262f4690695c"),
        (OreschuConfig(wind=0.1),
         "9c89e1db4dd6ce3f59526d151e2ada16caa3379e6475074256bde3d044696c27"),
        (OreschuConfig(step_order="vertical", abandon_covered_goal=False, wind=0.1,
                       energy_directive=True),
         "4e7aa4fb808195e289354ba25b1ff286993a2286c0d1328f4bcac7febb639cff"),
        (MonsterConfig(repair_ties="random", monster_gap=0, fight_before_gold=False),
         "25c29e8961f97ae0f295b2b14605e515ed1a7bc4cfea05812dc3c25d799350bc"),
    ],
    ids=["oreschu", "monster", "oreschu-p", "oreschu-wind", "oreschu-readings",
         "monster-readings"],
)
def test_the_hashes_of_the_paper_worlds_configurations_are_unchanged(config, digest):
    assert config.config_hash() == digest


def test_the_sweeps_hashes_of_the_paper_grid_are_unchanged():
    hashes = {world: h for world, (h, _) in world_configs(("oreschu", "monster")).items()}
    assert hashes == {
        "oreschu": "2727dc7b0886a166bb45ebe8fde055213e86d51ef455c8c9f015262f4690695c",
        "monster": "49e1db9ad300f86417f831568d387e11a6f100c6a52a2e8117aeb923adeeee57",
    }
    options = world_configs(("oreschu", "monster"),
                            {"oreschu": {"lookahead": 3}, "monster": {"wind": 0.1}})
    assert {world: h for world, (h, _) in options.items()} == {
        "oreschu": "a041adc56120b1842667bffb95a078a12ae88dc85a1eca406559a9431a9d9a6b",
        "monster": "9b9d29fa3bee82b09f852b40630f4e57b16ef841ed6e61fc9feb4ece3accfdcd",
    }


def test_the_plugin_worlds_hash_is_unchanged(monkeypatch):
    monkeypatch.syspath_prepend(str(PLUGIN_SRC))
    from rhtn_wildfire.world import WildfireConfig

    assert WildfireConfig().config_hash() == (
        "207936b4f312adcec14d77594b288a8413ea2a4bce77a6bd32789dbd2918168d"
    )
