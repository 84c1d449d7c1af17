"""rhtn.envs: registered with Gymnasium on import, its classes loaded on first use."""

from __future__ import annotations

import subprocess
import sys

import gymnasium
import pytest

import rhtn.envs
from rhtn.envs.monster import MonsterEnv


def test_importing_rhtn_envs_registers_monster_with_gymnasium():
    spec = gymnasium.spec("rhtn/Monster-v0")
    assert spec.entry_point == "rhtn.envs.monster:MonsterEnv"
    assert isinstance(gymnasium.make("rhtn/Monster-v0").unwrapped, MonsterEnv)


def test_registering_again_changes_nothing():
    before = gymnasium.spec(rhtn.envs.MONSTER_ID)
    rhtn.envs.register()
    assert gymnasium.spec(rhtn.envs.MONSTER_ID) is before


def test_every_export_loads_and_an_unknown_name_is_an_attribute_error():
    for name in rhtn.envs.__all__:
        assert getattr(rhtn.envs, name) is not None
    assert callable(rhtn.envs.oreschu_env)  # the function, not its module
    assert set(rhtn.envs.__all__) <= set(dir(rhtn.envs))
    with pytest.raises(AttributeError, match="no attribute 'Cartpole'"):
        rhtn.envs.Cartpole  # noqa: B018


def test_import_rhtn_alone_registers_nothing():
    code = (
        "import rhtn, gymnasium\n"
        "print('rhtn/Monster-v0' in gymnasium.registry)\n"
        "import rhtn.envs\n"
        "print('rhtn/Monster-v0' in gymnasium.registry)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, timeout=60)
    assert out.stdout.split() == ["False", "True"]
