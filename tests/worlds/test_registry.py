"""The worlds by name."""

from __future__ import annotations

import pytest

from rhtn.errors import ConfigError
from rhtn.worlds import WORLDS, Monster, MonsterConfig, Oreschu, OreschuConfig, world_named


def test_both_worlds_are_registered_read_only():
    assert list(WORLDS) == ["oreschu", "monster"]
    assert WORLDS["oreschu"].simulator is Oreschu and WORLDS["oreschu"].config is OreschuConfig
    assert WORLDS["monster"].simulator is Monster and WORLDS["monster"].config is MonsterConfig
    assert WORLDS["monster"].measure_keys == ("goals", "gold", "deaths", "discrepancies")
    with pytest.raises(TypeError):
        WORLDS["mars"] = WORLDS["oreschu"]  # type: ignore[index]


def test_labels_titles_and_bounds_come_from_the_entry():
    oreschu, monster = WORLDS["oreschu"], WORLDS["monster"]
    assert (oreschu.title, monster.title) == ("O-RESCHU", "MONSTER")
    assert oreschu.label("goals") == "goals achieved per episode (of 5)"
    assert monster.label("gold") == "gold collected per episode (of 35)"
    assert monster.label("deaths") == "NPC deaths per episode"
    assert monster.measure("gold").bound_of(MonsterConfig(coins=2)) == 14
    assert oreschu.layer_names == ("own", "others", "red_zones", "destination")
    assert monster.layer_names == ("npc", "monsters", "goal", "gold")
    with pytest.raises(ConfigError, match="world oreschu has no measure 'gold'; its measures: "
                                          "goals, penalty, discrepancies"):
        oreschu.measure("gold")


def test_each_world_builds_its_own_domain_with_one_directive():
    for info in WORLDS.values():
        first, second = info.domain(), info.domain()
        assert first is not second
        assert [d.name for d in first.directives] == [
            "red_zone" if info.name == "oreschu" else "monster"]
        assert [m.name for m in first.methods_for("reach")] == [
            "navigate_distant", "navigate_close"]


def test_an_unknown_world_is_refused_by_name():
    with pytest.raises(ConfigError, match="unknown world 'mars'; choose one of oreschu, monster"):
        world_named("mars")


def test_the_papers_worlds_are_the_builtin_entries_flagged_paper():
    from rhtn.lab.grid import paper_grid
    from rhtn.worlds.registry import BUILTIN_WORLDS, PAPER_WORLDS

    assert PAPER_WORLDS == ("oreschu", "monster")
    assert tuple(info.name for info in BUILTIN_WORLDS if info.paper) == PAPER_WORLDS
    assert paper_grid().worlds == PAPER_WORLDS


def test_a_worlds_name_is_its_configurations_and_its_x_axis_names_its_hazards():
    from rhtn.worlds.registry import DEFAULT_X_LABEL, ORESCHU

    assert Oreschu.name == OreschuConfig.world == "oreschu"
    assert Monster.name == MonsterConfig.world == "monster"
    assert DEFAULT_X_LABEL.format(hazards="red zones") == ORESCHU.x_axis
    assert ORESCHU.x_axis == "respawn probability p of the red zones (per tick)"
