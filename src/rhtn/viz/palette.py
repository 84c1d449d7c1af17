"""The colours of every episode picture, shared by the painter and the replay page.

One table, so a PNG, a GIF frame, a Gymnasium ``rgb_array`` and the browser canvas show
the same red for a red zone. The replay page receives :data:`PALETTE` as JSON.
"""

from __future__ import annotations

import re

PALETTE: dict[str, str] = {
    "background": "#ffffff",
    "grid": "#d4d4d4",
    "zone": "#e53935",  # a red zone cell (O-RESCHU)
    "zone_edge": "#8e1b18",
    "monster": "#4a148c",  # a monster's cells (MONSTER)
    "monster_edge": "#12002e",
    "start": "#546e7a",  # the start cell, labelled "5s" as in the paper's Figure 1
    "start_text": "#ffffff",
    "agent_idle": "#bdbdbd",  # an agent with no goal: abandoned, or not yet assigned
    "agent_edge": "#000000",
    "caption": "#263238",
    "caption_text": "#ffffff",
    "highlight": "#ffd600",  # the agent and zone an explained event is about
    "rejected": "#d50000",  # the move a directive refused
    "chosen": "#00a152",  # the move the repair took instead
    "badge": "#263238",  # the count of agents sharing a cell
    "badge_text": "#ffffff",
}
"""Named colours as CSS hex strings."""

GOAL_FALLBACK: tuple[str, ...] = (
    "#ff69b4",  # pink
    "#8b4513",  # brown
    "#1a237e",  # dark blue
    "#2e7d32",  # green
    "#fb8c00",  # orange
    "#fdd835",  # yellow
    "#00acc1",  # cyan
)
"""Goal colours used when a trace gives none (or one that is not a colour), by goal index."""

_HEX = re.compile(r"#([0-9a-fA-F]{3}|[0-9a-fA-F]{6})")

RGB = tuple[int, int, int]


def hex_to_rgb(value: str) -> RGB:
    """``"#e53935"`` or ``"#e53"`` as an ``(r, g, b)`` tuple; ValueError for anything else.

    >>> hex_to_rgb("#ff8000")
    (255, 128, 0)
    """
    match = _HEX.fullmatch(value)
    if match is None:
        raise ValueError(f"not a #rgb or #rrggbb colour: {value!r}")
    digits = match.group(1)
    if len(digits) == 3:
        digits = "".join(d * 2 for d in digits)
    return (int(digits[0:2], 16), int(digits[2:4], 16), int(digits[4:6], 16))


def rgb(name: str) -> RGB:
    """The palette colour ``name`` as an ``(r, g, b)`` tuple."""
    return hex_to_rgb(PALETTE[name])


def goal_rgb(color: object, index: int) -> RGB:
    """The colour of goal ``index``: the trace's CSS colour if it is one, else the fallback.

    Any CSS colour Pillow knows (``"#ff69b4"``, ``"pink"``) is accepted: traces are data
    from elsewhere, so a colour that is not one falls back instead of failing the picture.
    """
    if isinstance(color, str):
        from PIL import ImageColor

        try:
            return ImageColor.getrgb(color)[:3]
        except ValueError:
            pass
    return hex_to_rgb(GOAL_FALLBACK[index % len(GOAL_FALLBACK)])


def darker(color: RGB, factor: float = 0.6) -> RGB:
    """``color`` scaled towards black, for path lines that must show on a light cell."""
    r, g, b = color
    return (int(r * factor), int(g * factor), int(b * factor))


def lighter(color: RGB, factor: float = 0.65) -> RGB:
    """``color`` blended towards white by ``factor``, for a gold cell already emptied."""
    r, g, b = color
    return (
        int(r + (255 - r) * factor),
        int(g + (255 - g) * factor),
        int(b + (255 - b) * factor),
    )


def text_on(color: RGB) -> RGB:
    """Black or white, whichever reads better on ``color`` (by perceived luminance)."""
    r, g, b = color
    return (0, 0, 0) if 0.299 * r + 0.587 * g + 0.114 * b > 150 else (255, 255, 255)
