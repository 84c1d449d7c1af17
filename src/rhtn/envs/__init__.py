"""The two worlds through the standard environment APIs, and a directive shield for any policy.

- :func:`oreschu_env` (:class:`OreschuEnv`): O-RESCHU as a PettingZoo ``ParallelEnv``.
- :class:`MonsterEnv`: MONSTER as a Gymnasium ``Env``, registered as ``rhtn/Monster-v0``.
- :class:`DirectiveShield`: checks every proposed action with R-HTN's RepairTasksIfNeeded
  and repairs it (``"adaptive"``) or abandons the goal (``"nonadaptive"``).

Needs the optional extra: ``pip install 'rhtn[envs]'`` (Gymnasium and PettingZoo).
``import rhtn`` never imports this package; importing it registers ``rhtn/Monster-v0``
with Gymnasium (Gymnasium 1.x no longer reads plugin entry points), after which
``gymnasium.make("rhtn/Monster-v0", p=0.2)`` works. Without importing it first, name the
module in the id: ``gymnasium.make("rhtn.envs:rhtn/Monster-v0")``. The environment classes
load on first use.
"""

from __future__ import annotations

from importlib import import_module
from typing import Any

from rhtn.extras import require

require("envs", "rhtn.envs")  # the optional extra is missing: say how to get it
import gymnasium  # noqa: E402

MONSTER_ID = "rhtn/Monster-v0"
"""MONSTER's Gymnasium id."""

WORLD_ID = "rhtn/World-v0"
"""The Gymnasium id of any registered world, a plugin's included: ``world=NAME``."""

_EXPORTS = {
    "DirectiveCheck": "rhtn.envs.shield",
    "DirectiveShield": "rhtn.envs.shield",
    "Intervention": "rhtn.envs.shield",
    "MonsterEnv": "rhtn.envs.monster",
    "OreschuEnv": "rhtn.envs.oreschu",
    "Order": "rhtn.envs.driver",
    "ParallelDirectiveShield": "rhtn.envs.shield",
    "WorldDriver": "rhtn.envs.driver",
    "WorldEnv": "rhtn.envs.world",
    "oreschu_env": "rhtn.envs.oreschu",
}

__all__ = ["MONSTER_ID", "WORLD_ID", *sorted(_EXPORTS)]


def register() -> None:
    """Register ``rhtn/Monster-v0`` and ``rhtn/World-v0`` with Gymnasium (no-ops when there)."""
    if MONSTER_ID not in gymnasium.registry:
        gymnasium.register(id=MONSTER_ID, entry_point="rhtn.envs.monster:MonsterEnv")
    if WORLD_ID not in gymnasium.registry:
        gymnasium.register(id=WORLD_ID, entry_point="rhtn.envs.world:WorldEnv")


def __getattr__(name: str) -> Any:
    """Load an environment class or the shield on first use."""
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'rhtn.envs' has no attribute {name!r}")
    return getattr(import_module(module), name)


def __dir__() -> list[str]:
    return sorted([*globals(), *_EXPORTS])


register()
