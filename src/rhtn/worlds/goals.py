"""The names and colours of goal cells: O-RESCHU's destinations and MONSTER's gold cells.

Goal ``i`` has the ``i``-th colour; sentences call it by the colour's name ("9 steps from
pink") and pictures paint it in the CSS colour. The first seven follow the viewer's
fallback palette, so a picture looks the same whether or not the trace names colours.
"""

from __future__ import annotations

GOAL_COLORS: tuple[tuple[str, str], ...] = (
    ("pink", "#ff69b4"),
    ("brown", "#8b4513"),
    ("dark blue", "#1a237e"),
    ("green", "#2e7d32"),
    ("orange", "#fb8c00"),
    ("yellow", "#fdd835"),
    ("cyan", "#00acc1"),
    ("purple", "#7b1fa2"),
    ("olive", "#827717"),
    ("grey", "#757575"),
    ("teal", "#00796b"),
    ("maroon", "#880e4f"),
)
"""(name, CSS colour) of the goals, by goal index."""


def goal_name(index: int) -> str:
    """The name of goal ``index``: its colour, or ``goal N`` past the named colours.

    >>> goal_name(0), goal_name(20)
    ('pink', 'goal 20')
    """
    if 0 <= index < len(GOAL_COLORS):
        return GOAL_COLORS[index][0]
    return f"goal {index}"


def goal_color(index: int) -> str:
    """The CSS colour of goal ``index`` (the palette repeats past its end)."""
    return GOAL_COLORS[index % len(GOAL_COLORS)][1]
