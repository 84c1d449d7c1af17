"""The worlds' configurations: SPEC's numbers as defaults, validation, the stable hash."""

from __future__ import annotations

import pytest

from rhtn.errors import ConfigError
from rhtn.worlds import MonsterConfig, OreschuConfig, make_config
from rhtn.worlds.registry import gap_setting, settings_from_text


def test_oreschu_defaults_are_spec_section_2():
    c = OreschuConfig()
    assert (c.width, c.height, c.agents, c.destinations, c.zones, c.zone_size) == (
        20, 20, 5, 7, 10, 2)
    assert (c.zone_gap, c.energy, c.step_cost, c.red_cost, c.max_ticks, c.p) == (
        1, 38, 1, 20, 200, 0.0)


def test_monster_defaults_are_spec_section_3():
    c = MonsterConfig()
    assert (c.width, c.height, c.gold_cells, c.coins, c.monsters, c.monster_size) == (
        20, 20, 7, 5, 10, 2)
    assert (c.npc_hp, c.monster_hp, c.monster_hit_chance, c.goals, c.max_ticks) == (
        10, 10, 0.5, 2, 100)


def test_an_impossible_layout_fails_at_once_naming_the_parameters():
    with pytest.raises(ConfigError) as err:
        make_config("oreschu", zones=10, width=5, height=5)
    assert str(err.value) == (
        "oreschu: 10 red zones of 2 x 2 with a gap of 1 cannot fit on a 5 x 5 grid "
        "(at most 4 can); change zones, zone_size, zone_gap, width or height"
    )
    with pytest.raises(ConfigError, match="monsters, monster_size, monster_gap"):
        make_config("monster", monsters=50)


@pytest.mark.parametrize(
    ("world", "settings", "message"),
    [
        ("oreschu", {"agents": 0}, "oreschu: agents must be an integer >= 1, not 0"),
        ("oreschu", {"energy": -1}, "oreschu: energy must be an integer >= 0, not -1"),
        ("oreschu", {"energy": 2.5}, "energy must be an integer >= 0, not 2.5"),
        ("oreschu", {"zones": True}, "zones must be an integer >= 0, not True"),
        ("oreschu", {"p": 1.5}, "oreschu: p must be a probability from 0 to 1, not 1.5"),
        ("oreschu", {"p": "0.2"}, "p must be a probability from 0 to 1, not '0.2'"),
        ("oreschu", {"destinations": 4}, "destinations must be at least 5, not 4"),
        ("oreschu", {"zone_size": 30}, "zone_size=30 does not fit on a 20 x 20 grid"),
        ("oreschu", {"width": 2, "height": 2}, "7 destinations and a start cell need 8"),
        ("monster", {"monster_hit_chance": -0.1}, "monster_hit_chance must be a probability"),
        ("monster", {"goals": 8}, "assigns 8 different gold cells, but there are only"),
        ("monster", {"npc_hp": 0}, "npc_hp must be an integer >= 1, not 0"),
    ],
)
def test_bad_settings_are_refused_by_name(world, settings, message):
    with pytest.raises(ConfigError, match=message.replace("(", r"\(").replace(")", r"\)")):
        make_config(world, **settings)


def test_unknown_settings_and_worlds_name_the_valid_ones():
    with pytest.raises(ConfigError, match="unknown oreschu setting 'zone'; valid settings: "
                                          "width, height, max_ticks, p, step_order"):
        make_config("oreschu", zone=3)
    with pytest.raises(ConfigError, match="unknown world 'mars'; choose one of oreschu, monster"):
        make_config("mars")


def test_the_hash_is_stable_ignores_p_and_tells_worlds_and_settings_apart():
    base = OreschuConfig().config_hash()
    assert base == OreschuConfig(p=0.3).config_hash()
    assert base == make_config("oreschu").config_hash()
    assert base != OreschuConfig(energy=39).config_hash()
    assert base != MonsterConfig().config_hash()
    assert len(base) == 64
    # Pinned: stored results are matched to their configuration by this hash. It changed
    # with semantics version 2 (SPEC v2: the readings of section 5 are settings).
    assert base == "2727dc7b0886a166bb45ebe8fde055213e86d51ef455c8c9f015262f4690695c"


def test_to_dict_and_replace():
    config = MonsterConfig(p=0.25)
    assert config.to_dict()["p"] == 0.25 and config.to_dict()["coins"] == 5
    assert config.replace(coins=3).coins == 3
    with pytest.raises(ConfigError, match="unknown monster setting 'coin'"):
        config.replace(coin=3)
    with pytest.raises(ConfigError, match="coins must be an integer >= 0"):
        config.replace(coins=-3)


def test_settings_from_text_reads_each_field_as_its_type():
    assert settings_from_text("monster", ["coins=3", "monster_hit_chance=0.25"]) == {
        "coins": 3, "monster_hit_chance": 0.25}
    with pytest.raises(ConfigError, match="--set 'coins=many': coins takes an integer"):
        settings_from_text("monster", ["coins=many"])
    with pytest.raises(ConfigError, match="write a setting as key=value"):
        settings_from_text("monster", ["coins"])


def test_settings_beyond_the_paper_leave_its_hash_alone_until_they_are_set():
    base = OreschuConfig().config_hash()
    assert OreschuConfig(wind=0.0, energy_directive=False).config_hash() == base
    assert OreschuConfig(wind=0.1).config_hash() != base
    assert OreschuConfig(energy_directive=True).config_hash() != base
    assert MonsterConfig(wind=0.2).config_hash() != MonsterConfig().config_hash()
    assert OreschuConfig().to_dict()["wind"] == 0.0


def test_the_world_neutral_gap_names_each_worlds_own_setting():
    assert gap_setting("oreschu", 0) == {"zone_gap": 0}
    assert gap_setting("monster", 2) == {"monster_gap": 2}
    for bad in (-1, 0.5, True):
        with pytest.raises(ConfigError, match="gap must be a whole number >= 0"):
            gap_setting("oreschu", bad)


def test_yes_no_settings_are_read_from_text():
    assert settings_from_text("oreschu", ["energy_directive=true", "wind=0.2"]) == {
        "energy_directive": True, "wind": 0.2}
    with pytest.raises(ConfigError, match="energy_directive takes true or false"):
        settings_from_text("oreschu", ["energy_directive=maybe"])
