"""The optional extras of the rhtn package, and the one message for a missing one.

``pip install rhtn`` is the planner, the worlds and the command line; each extra adds
what one part needs (``pyproject.toml`` lists the same):

=========  ===========================  ============================================
``plot``   matplotlib                   figures: ``rhtn plot``, ``rhtn reproduce``
``envs``   gymnasium, pettingzoo        :mod:`rhtn.envs`
``ray``    ray                          ``--backend ray``
=========  ===========================  ============================================
"""

from __future__ import annotations

import importlib.util
import sys
from collections.abc import Mapping
from types import MappingProxyType

from rhtn.errors import RhtnError

EXTRAS: Mapping[str, tuple[str, ...]] = MappingProxyType(
    {"plot": ("matplotlib",), "envs": ("gymnasium", "pettingzoo"), "ray": ("ray",)}
)
"""Each optional extra and the modules it installs."""


class MissingExtraError(RhtnError, ImportError):
    """An optional part of rhtn is not installed; the message names the extra to install."""


def missing_modules(extra: str) -> list[str]:
    """The modules of ``extra`` that cannot be imported (without importing them)."""
    missing = []
    for module in EXTRAS[extra]:
        if module in sys.modules:
            if sys.modules[module] is None:  # blocked, as a test may do
                missing.append(module)
        elif importlib.util.find_spec(module) is None:
            missing.append(module)
    return missing


def require(extra: str, what: str) -> None:
    """Raise :class:`MissingExtraError` in one line when ``extra`` is not installed.

    ``what`` says what needs it: ``require("plot", "rhtn plot")`` raises
    ``"rhtn plot needs matplotlib: pip install 'rhtn[plot]'"``.
    """
    missing = missing_modules(extra)
    if missing:
        raise MissingExtraError(
            f"{what} needs {' and '.join(missing)}: pip install 'rhtn[{extra}]'"
        )
