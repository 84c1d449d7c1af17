"""The one painter: an episode record and a tick record in, an RGB picture out.

It draws a tick the way the paper's Figures 1 and 2 draw O-RESCHU: the grid, the red
zones (or MONSTER's monsters) as squares of red cells, the start cell labelled with the
number of agents on it ("5s"), each destination (or gold cell) in its own colour, each
agent as a disc in its goal's colour with its id, and the path each agent has taken.

PNG and GIF files (:mod:`rhtn.viz.images`) and the environments' ``rgb_array``
rendering all call :func:`paint`, so every picture of a state agrees.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from functools import lru_cache
from typing import TYPE_CHECKING, Any

from rhtn.viz.palette import RGB, darker, goal_rgb, lighter, rgb, text_on

if TYPE_CHECKING:  # numpy and Pillow load only when a picture is drawn
    import numpy as np
    from PIL import ImageDraw, ImageFont


def paint(
    episode: Mapping[str, Any],
    tick: Mapping[str, Any],
    *,
    paths: Mapping[Any, Sequence[Sequence[int]]] | None = None,
    cell_px: int = 24,
) -> np.ndarray:
    """Draw one tick of an episode as an RGB ``uint8`` array of shape (H, W, 3).

    Args:
        episode: the trace's ``episode`` record (docs/trace-format.md): ``width``,
            ``height``, ``start``, ``goals``, ``agents``, ``hazard_kind``.
        tick: one ``tick`` record: ``hazards``, ``agents`` (cell, status, goal) and, for
            MONSTER, ``gold``.
        paths: agent id -> the cells it has visited so far, oldest first (see
            :meth:`rhtn.viz.records.EpisodeTrace.paths`); None draws no paths.
        cell_px: the side of one cell in pixels (at least 8).

    Returns:
        An array of shape ``(height * cell_px, width * cell_px, 3)``: cell ``[x, y]``
        covers rows ``y * cell_px`` to ``(y + 1) * cell_px - 1`` and the matching columns.

    >>> episode = {"width": 3, "height": 2, "start": [0, 0], "hazard_kind": "red zone",
    ...            "goals": [], "agents": [{"id": 0, "name": "0", "goal": None}]}
    >>> tick = {"tick": 0, "hazards": [], "agents": [], "measures": {}}
    >>> paint(episode, tick, cell_px=10).shape
    (20, 30, 3)
    """
    import numpy as np
    from PIL import Image, ImageDraw

    if cell_px < 8:
        raise ValueError(f"cell_px must be at least 8 to draw an agent's id, got {cell_px}")
    width, height = int(episode["width"]), int(episode["height"])
    c = cell_px
    image = Image.new("RGB", (width * c, height * c), rgb("background"))
    draw = ImageDraw.Draw(image)
    _grid(draw, width, height, c)

    monsters = world_look(episode)[1] == "monster"
    covered: set[tuple[int, int]] = set()
    for hazard in tick.get("hazards", ()):
        covered |= _hazard(draw, hazard, monsters, width, height, c)

    goals = list(episode.get("goals", ()))
    gold = tick.get("gold")
    for index, goal in enumerate(goals):
        coins = gold[index] if isinstance(gold, list) and index < len(gold) else None
        _goal(draw, goal, index, coins, tuple(goal["cell"]) in covered, c)

    agents = list(tick.get("agents", ()))
    colours = {a["id"]: agent_rgb(episode, a) for a in agents}
    if paths:
        _paths(draw, paths, colours, c)
    # The start cell goes over the paths, which all leave from it, so its label stays legible.
    start = tuple(episode["start"])
    on_start = sum(1 for a in agents if tuple(a["cell"]) == start)
    _start(draw, start, on_start, start in covered, c)
    _agents(draw, agents, colours, start, c)
    return np.asarray(image, dtype=np.uint8).copy()


def world_look(episode: Mapping[str, Any]) -> tuple[str, str]:
    """The title of an episode's world and how its hazards are drawn (``"zone"``, ``"monster"``).

    Both come from the world's registry entry; a trace of a world that is not installed
    gets its domain's name and, as rhtn's traces have always said, ``"monster"`` for
    hazards of that kind, else ``"zone"``.
    """
    from rhtn.worlds.registry import WORLDS

    domain = str(episode.get("domain"))
    info = WORLDS.get(domain)
    if info is not None:
        return info.title, info.hazard_drawing
    return domain, "monster" if episode.get("hazard_kind") == "monster" else "zone"


def agent_rgb(episode: Mapping[str, Any], agent: Mapping[str, Any]) -> RGB:
    """An agent's colour: its current goal's, or grey when it has none (abandoned, unset)."""
    goal = agent.get("goal")
    goals = episode.get("goals", ())
    if isinstance(goal, int) and 0 <= goal < len(goals):
        return goal_rgb(goals[goal].get("color"), goal)
    return rgb("agent_idle")


def cell_box(cell: Sequence[int], cell_px: int) -> tuple[int, int, int, int]:
    """The pixel box ``(left, top, right, bottom)`` inside the grid lines of ``cell``."""
    x, y = int(cell[0]), int(cell[1])
    return (x * cell_px + 1, y * cell_px + 1, (x + 1) * cell_px - 1, (y + 1) * cell_px - 1)


def _grid(draw: ImageDraw.ImageDraw, width: int, height: int, c: int) -> None:
    colour = rgb("grid")
    for x in range(width + 1):
        left = min(x * c, width * c - 1)  # the last line sits on the image's last column
        draw.line([(left, 0), (left, height * c - 1)], fill=colour)
    for y in range(height + 1):
        top = min(y * c, height * c - 1)
        draw.line([(0, top), (width * c - 1, top)], fill=colour)


def _hazard(
    draw: ImageDraw.ImageDraw,
    hazard: Mapping[str, Any],
    monster: bool,
    width: int,
    height: int,
    c: int,
) -> set[tuple[int, int]]:
    """Draw a hazard's square and its id; return the cells it covers."""
    hx, hy = hazard["cell"]
    size = int(hazard.get("size", 1))
    fill = rgb("monster" if monster else "zone")
    edge = rgb("monster_edge" if monster else "zone_edge")
    cells = {
        (x, y) for x in range(hx, min(hx + size, width)) for y in range(hy, min(hy + size, height))
    }
    right = min(hx + size, width) * c - 1
    bottom = min(hy + size, height) * c - 1
    if monster:  # one creature: a solid square, so its hp label reads
        draw.rectangle((hx * c, hy * c, right, bottom), fill=fill)
    else:  # a square of red cells, the grid showing through, as in Figure 1
        for cell in cells:
            draw.rectangle(cell_box(cell, c), fill=fill)
    draw.rectangle((hx * c, hy * c, right, bottom), outline=edge, width=max(1, c // 12))
    # The zone's id: directives and explanations name zones by it ("red zone 7").
    small = load_font(max(8, c // 2 - 2))
    _text(
        draw,
        (hx * c + c // 6, hy * c + c // 8),
        str(hazard.get("id", "")),
        small,
        text_on(fill),
        anchor="la",
    )
    if monster and "hp" in hazard and size > 1:
        _text(
            draw,
            ((hx + size / 2) * c, (hy + size / 2 + 0.35) * c),
            f"{hazard['hp']} hp",
            small,
            text_on(fill),
        )
    return cells


def _goal(
    draw: ImageDraw.ImageDraw,
    goal: Mapping[str, Any],
    index: int,
    coins: int | None,
    covered: bool,
    c: int,
) -> None:
    """A destination fills its cell; under a hazard it is drawn inset so both show."""
    colour = goal_rgb(goal.get("color"), index)
    if coins == 0:  # MONSTER: the gold was collected, only a pale mark remains
        colour = lighter(colour)
    left, top, right, bottom = cell_box(goal["cell"], c)
    if covered:
        inset = max(2, c // 5)
        left, top, right, bottom = left + inset, top + inset, right - inset, bottom - inset
    draw.rectangle((left, top, right, bottom), fill=colour, outline=darker(colour, 0.75))
    if coins is not None:
        _text(
            draw,
            ((left + right) / 2, (top + bottom) / 2),
            str(coins),
            load_font(max(8, c // 2)),
            text_on(colour),
        )


def _start(
    draw: ImageDraw.ImageDraw, start: tuple[int, ...], on_start: int, covered: bool, c: int
) -> None:
    """The start cell with its "5s" label: the agents standing on it and "s" for start.

    A zone that respawned over the start shows around it: the start is drawn inset.
    """
    left, top, right, bottom = cell_box(start, c)
    if covered:
        inset = max(2, c // 6)
        left, top, right, bottom = left + inset, top + inset, right - inset, bottom - inset
    draw.rectangle((left, top, right, bottom), fill=rgb("start"))
    label = f"{on_start}s" if on_start else "s"
    _text(
        draw,
        ((left + right) / 2, (top + bottom) / 2),
        label,
        load_font(max(8, c // 2 - (2 if covered else 0))),
        rgb("start_text"),
    )


def _paths(
    draw: ImageDraw.ImageDraw,
    paths: Mapping[Any, Sequence[Sequence[int]]],
    colours: Mapping[Any, RGB],
    c: int,
) -> None:
    """Each path through the cell centres, nudged per agent so that shared legs stay apart."""
    ids = list(paths)
    spread = max(1, c // 10)
    line = max(2, c // 8)
    for k, ident in enumerate(ids):
        cells = paths[ident]
        if len(cells) < 2:
            continue
        shift = (k - (len(ids) - 1) / 2) * spread
        points = [(x * c + c / 2 + shift, y * c + c / 2 + shift) for x, y in cells]
        colour = darker(colours.get(ident, rgb("agent_idle")))
        draw.line(points, fill=colour, width=line, joint="curve")


def _agents(
    draw: ImageDraw.ImageDraw,
    agents: Sequence[Mapping[str, Any]],
    colours: Mapping[Any, RGB],
    start: tuple[int, ...],
    c: int,
) -> None:
    """Agents as discs with their ids; several on one cell show as one disc and a count.

    The disc is that of the agent with the lowest id, full size, and a badge in the
    cell's top-right corner says how many share the cell (tiny discs side by side could
    not be told apart). Agents on the start cell are counted by its "5s" label instead,
    as in the paper.
    """
    by_cell: dict[tuple[int, int], list[Mapping[str, Any]]] = {}
    for agent in agents:
        cell = (int(agent["cell"][0]), int(agent["cell"][1]))
        if cell != start:
            by_cell.setdefault(cell, []).append(agent)
    for (x, y), group in by_cell.items():
        first = min(group, key=lambda agent: str(agent["id"]))
        # Keep a visible disc however small the cell: a margin may not eat the radius.
        radius = max(1.0, c / 2 - max(1.5, c / 12))
        _disc(draw, first, colours[first["id"]], x * c + c / 2, y * c + c / 2, radius, c)
        if len(group) > 1:
            _badge(draw, len(group), x, y, c)


def _badge(draw: ImageDraw.ImageDraw, count: int, x: int, y: int, c: int) -> None:
    """A small dark circle with ``count`` in it, in the top-right corner of cell (x, y)."""
    r = max(4.0, c * 0.22)
    cx, cy = (x + 1) * c - r, y * c + r
    draw.ellipse((cx - r, cy - r, cx + r, cy + r), fill=rgb("badge"), outline=rgb("background"))
    _text(draw, (cx, cy), str(count), load_font(max(7, int(r * 1.4))), rgb("badge_text"))


def _disc(
    draw: ImageDraw.ImageDraw,
    agent: Mapping[str, Any],
    colour: RGB,
    cx: float,
    cy: float,
    radius: float,
    c: int,
) -> None:
    edge = max(1, round(c / 16))
    draw.ellipse(
        (cx - radius, cy - radius, cx + radius, cy + radius),
        fill=colour,
        outline=rgb("agent_edge"),
        width=edge,
    )
    _text(draw, (cx, cy), str(agent["id"]), load_font(max(7, int(radius * 1.2))), text_on(colour))
    if agent.get("status") == "dead":  # a cross over the disc: the NPC lost its fight
        r = radius * 0.8
        for sign in (1, -1):
            draw.line(
                [(cx - r, cy - sign * r), (cx + r, cy + sign * r)],
                fill=rgb("agent_edge"),
                width=max(2, edge + 1),
            )


@lru_cache(maxsize=16)
def load_font(size: int) -> ImageFont.FreeTypeFont | ImageFont.ImageFont:
    """Pillow's bundled default font at ``size`` px (no download, no system font needed)."""
    from PIL import ImageFont

    try:
        return ImageFont.load_default(size=size)
    except (OSError, ValueError):  # Pillow built without FreeType: the fixed bitmap font
        return ImageFont.load_default()


def _text(
    draw: ImageDraw.ImageDraw,
    at: tuple[float, float],
    text: str,
    font: Any,
    fill: RGB,
    anchor: str = "mm",
) -> None:
    """Draw ``text`` centred on ``at`` (``"mm"``) or from its top-left (``"la"``).

    Placed from the measured box rather than by Pillow anchors, which the bitmap
    fallback font does not support.
    """
    left, top, right, bottom = draw.textbbox((0, 0), text, font=font)
    if anchor == "mm":
        x = at[0] - (left + right) / 2
        y = at[1] - (top + bottom) / 2
    else:
        x, y = at[0] - left, at[1] - top
    draw.text((x, y), text, font=font, fill=fill)
