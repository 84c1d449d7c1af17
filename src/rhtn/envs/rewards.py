"""The reward terms the environments take as constructor parameters, checked in one place."""

from __future__ import annotations

import math

from rhtn.errors import ConfigError


def reward_term(name: str, value: object) -> float:
    """``value`` as a finite float, or one :class:`~rhtn.errors.ConfigError` naming ``name``.

    >>> reward_term("goal_reward", 2)
    2.0
    """
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise ConfigError(f"{name} must be a finite number, not {value!r}")
    return float(value)
