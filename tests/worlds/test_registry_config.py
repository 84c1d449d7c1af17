"""One base for every world's configuration: the shared settings declared once, each
setting's check beside it, one validation path."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import ClassVar

import pytest

from rhtn.errors import ConfigError
from rhtn.worlds.config import MonsterConfig, OreschuConfig, WorldConfig, flag, whole

SHARED = ("width", "height", "max_ticks", "p", "step_order", "repair_ties", "repair_stay",
          "repair_no_reversal", "repair_distance", "respawn_timing")


def test_the_settings_every_grid_world_has_are_declared_once_in_the_base():
    assert tuple(f.name for f in dataclasses.fields(WorldConfig)) == SHARED
    for config in (OreschuConfig, MonsterConfig):
        assert config.field_names()[: len(SHARED)] == SHARED
        for name in SHARED:
            assert config.rule(name) == WorldConfig.rule(name), (config.__name__, name)


def test_a_world_that_changes_a_default_keeps_the_bases_check():
    assert (OreschuConfig().max_ticks, MonsterConfig().max_ticks) == (200, 100)
    for config in (OreschuConfig, MonsterConfig):
        with pytest.raises(ConfigError, match="max_ticks must be an integer >= 0, not -1"):
            config(max_ticks=-1)
    with pytest.raises(ConfigError, match="monster: width must be an integer from 1 to 1000"):
        MonsterConfig(width=1001)


def test_each_kind_of_setting_is_read_and_checked_by_its_rule():
    assert [OreschuConfig.field_type(n) for n in ("agents", "wind", "repair_stay",
                                                   "step_order")] == [int, float, bool, str]
    assert type(OreschuConfig(wind=1).wind) is float  # a probability is kept as a float
    with pytest.raises(ConfigError, match="oreschu: repair_stay must be true or false, not 1"):
        OreschuConfig(repair_stay=1)
    with pytest.raises(ConfigError, match="oreschu: step_order must be one of larger, "):
        OreschuConfig(step_order="diagonal")


@dataclass(frozen=True, kw_only=True)
class _Tiny(WorldConfig):
    world: ClassVar[str] = "tiny"
    max_ticks: int = 9
    lamps: int = whole(2, 1)
    lit: bool = flag(True)
    _layout_names: ClassVar[tuple[str, str, str]] = ("lamps", "lamps", "lamps")
    _goal_count: ClassVar[str] = "lamps"


def test_a_world_of_ones_own_declares_only_its_own_settings():
    tiny = _Tiny(lamps=3)
    assert tiny.to_dict() == {
        "width": 20, "height": 20, "max_ticks": 9, "p": 0.0, "step_order": "larger",
        "repair_ties": "up-down-left-right", "repair_stay": False, "repair_no_reversal": False,
        "repair_distance": "manhattan", "respawn_timing": "after", "lamps": 3, "lit": True,
    }
    with pytest.raises(ConfigError, match="tiny: lamps must be an integer >= 1, not 0"):
        _Tiny(lamps=0)


def test_a_setting_declared_without_a_check_is_refused_naming_it():
    @dataclass(frozen=True, kw_only=True)
    class Loose(WorldConfig):
        world: ClassVar[str] = "loose"
        max_ticks: int = 5
        speed: int = 3

    with pytest.raises(ConfigError, match=r"Loose.speed has no check: declare it with whole\(\)"):
        Loose()


def test_a_world_must_state_its_tick_cap():
    @dataclass(frozen=True, kw_only=True)
    class Endless(WorldConfig):
        world: ClassVar[str] = "endless"

    with pytest.raises(TypeError, match="max_ticks"):
        Endless()
