"""Registries that plugins join through entry points: loading, and errors naming the entry point."""

from __future__ import annotations

import sys
import types
from dataclasses import dataclass
from importlib.metadata import EntryPoint

import pytest

from rhtn.errors import ConfigError, PluginError
from rhtn.worlds.plugins import Registry


@dataclass(frozen=True)
class Thing:
    name: str


@pytest.fixture
def plugin_module(monkeypatch):
    module = types.ModuleType("rhtn_test_plugin")
    module.GOOD = Thing("good")  # type: ignore[attr-defined]
    module.make = lambda: Thing("made")  # type: ignore[attr-defined]
    module.WRONG = 42  # type: ignore[attr-defined]
    module.MISNAMED = Thing("other")  # type: ignore[attr-defined]
    module.TAKEN = Thing("builtin")  # type: ignore[attr-defined]

    def broken() -> Thing:
        raise RuntimeError("the plugin's own bug")

    module.broken = broken  # type: ignore[attr-defined]
    monkeypatch.setitem(sys.modules, "rhtn_test_plugin", module)
    return module


def registry(*points: tuple[str, str]) -> Registry[Thing]:
    found = tuple(EntryPoint(name, value, "rhtn.things") for name, value in points)
    return Registry("thing", "rhtn.things", Thing, (Thing("builtin"),), find=lambda group: found)


def test_builtins_come_first_then_the_entry_points_an_object_or_a_factory(plugin_module):
    things = registry(("good", "rhtn_test_plugin:GOOD"), ("made", "rhtn_test_plugin:make"))
    assert list(things) == ["builtin", "good", "made"]
    assert things.named("made") == Thing("made")
    with pytest.raises(ConfigError, match="unknown thing 'mars'; choose one of builtin, good"):
        things.named("mars")


@pytest.mark.parametrize(
    ("point", "message"),
    [
        (("gone", "rhtn_no_such_module:X"),
         r"entry point gone = rhtn_no_such_module:X \(group rhtn.things\) cannot be loaded: "
         r"ModuleNotFoundError"),
        (("broken", "rhtn_test_plugin:broken"),
         r"entry point broken = .* cannot be loaded: RuntimeError: the plugin's own bug"),
        (("wrong", "rhtn_test_plugin:WRONG"), r"entry point wrong = .* gives int, not a Thing"),
        (("misnamed", "rhtn_test_plugin:MISNAMED"),
         r"gives the thing 'other'; name the entry point after it"),
        (("builtin", "rhtn_test_plugin:TAKEN"), r"the thing name 'builtin' is taken already"),
    ],
)
def test_a_plugin_that_cannot_load_is_named_in_one_error(plugin_module, point, message):
    with pytest.raises(PluginError, match=message):
        list(registry(point))


def test_the_real_groups_are_read_from_the_installed_distributions():
    from rhtn.worlds.registry import WORLDS
    from rhtn.worlds.variants import VARIANTS

    assert (WORLDS.group, VARIANTS.group) == ("rhtn.worlds", "rhtn.variants")
    assert list(WORLDS)[:2] == ["oreschu", "monster"]
