"""Every bound rhtn puts on its input, in one place: ``docs/limits.md`` lists them all.

A bound keeps a command from running out of memory or time on input nobody means (a
100,000-cell-wide map drawn at 24 pixels a cell, a billion-episode sweep, a trace
nested 100,000 deep). Each is checked before any work or any write, and going past one
is a :class:`~rhtn.errors.ConfigError` (or a ``TraceError``) that names the bound, the
value given and what to do instead. This module is a leaf: it imports only the errors.
"""

from __future__ import annotations

import math

from rhtn.errors import ConfigError

#: The most cells along either side of a world's grid (``width``, ``height``).
MAX_GRID_SIDE = 1000
#: The most pixels of one picture (a PNG, or one frame of a GIF): 16 megapixels.
MAX_IMAGE_PIXELS = 16_000_000
#: The most pixels of all the frames of one GIF together (they are held in memory).
MAX_GIF_PIXELS = 200_000_000
#: The most episodes one sweep grid may hold (worlds x agents x p x episodes).
MAX_SWEEP_EPISODES = 10_000_000
#: The largest trace file ``rhtn replay`` and ``rhtn render --from-trace`` read, in bytes.
MAX_TRACE_BYTES = 32 * 1024 * 1024
#: The deepest nesting of lists and objects in one trace record.
MAX_TRACE_DEPTH = 32
#: The expansion budget of one :meth:`rhtn.rebel.agent.Agent.decide` unless given.
DEFAULT_DECISION_EXPANSIONS = 100_000


def check_image_size(width: int, height: int, cell_px: int, *, frames: int = 1) -> None:
    """Refuse a picture of ``width`` x ``height`` cells at ``cell_px`` beyond the image bounds.

    Raises:
        ConfigError: one frame would exceed :data:`MAX_IMAGE_PIXELS`, or ``frames`` of
            them :data:`MAX_GIF_PIXELS`.
    """
    pixels = (width * cell_px) * (height * cell_px)
    if pixels > MAX_IMAGE_PIXELS:
        raise ConfigError(
            f"the picture would be {width * cell_px} x {height * cell_px} pixels ({width} x "
            f"{height} cells at --cell-px {cell_px}), more than the {MAX_IMAGE_PIXELS:,} "
            f"pixels an image may have; use a smaller --cell-px"
        )
    if pixels * frames > MAX_GIF_PIXELS:
        raise ConfigError(
            f"the GIF would hold {frames} frames of {pixels:,} pixels, more than the "
            f"{MAX_GIF_PIXELS:,} pixels of all frames together; use a smaller --cell-px or "
            f"draw single ticks with --out"
        )


def check_max_expansions(value: object, what: str = "max_expansions") -> int | None:
    """``value`` as an expansion budget: None (no bound) or a whole number >= 1.

    Raises:
        ConfigError: a bool, a float (``1.5``, ``nan``), a string, or a number below 1.
    """
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, int):
        raise ConfigError(
            f"{what} must be a whole number >= 1 or None, not {value!r} "
            f"({type(value).__name__})"
        )
    if value < 1:
        raise ConfigError(f"{what} must be a whole number >= 1 or None, not {value}")
    return value


def check_time_limit(value: object, what: str = "time_limit") -> float | None:
    """``value`` as a time budget in seconds: None (no bound) or a finite number > 0.

    Raises:
        ConfigError: a bool, a string, ``nan``, an infinity, or a number <= 0.
    """
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ConfigError(
            f"{what} must be a number of seconds > 0 or None, not {value!r} "
            f"({type(value).__name__})"
        )
    if not math.isfinite(value) or value <= 0:
        raise ConfigError(f"{what} must be a finite number of seconds > 0 or None, not {value}")
    return float(value)
