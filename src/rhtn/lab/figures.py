"""The paper's seven figures (Section 6) as PNG files, drawn from stored results.

O-RESCHU: goals, penalty points, D-discrepancies; MONSTER: goals, gold, deaths,
D-discrepancies. Each has x = the probability p that drives the hazards (labelled as the
world's registry entry says), one line per agent with its 95% confidence band, labelled
axes, a legend and a title. matplotlib is imported here only, through its object API
with the Agg canvas: no pyplot, so no global figure state and no display is ever
touched.

A figure is drawn only when its data changed: each PNG's key (a sha256 of everything
drawn on it: the series, the labels, the style, matplotlib's version) is kept beside the
figures in :data:`DRAWN_FILE`, and a figure whose file is there, the size it was written
with, under the same key is left as it is. So a report rerun on unchanged results draws
nothing, and does not even import matplotlib.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from rhtn.lab.measures import measure_label, measures_of, world_title
from rhtn.lab.stats import Cell
from rhtn.worlds.variants import PAPER_VARIANTS

if TYPE_CHECKING:
    from rhtn.worlds.variants import Drawing

#: Width and height of every figure in inches, and its resolution: 800 x 560 pixels.
FIGURE_INCHES = (8.0, 5.6)
FIGURE_DPI = 100
#: The folder of the figures inside a results directory.
FIGURES_DIR = "figures"
#: The file, inside a figures folder, of the key and size each figure was drawn with.
DRAWN_FILE = ".drawn.json"
#: Raised whenever the drawing code changes what a figure looks like, to redraw them all.
STYLE_VERSION = 1

def figure_name(world: str, measure: str) -> str:
    """The file name of the figure of ``measure`` in ``world``, e.g. ``oreschu_goals.png``."""
    return f"{world}_{measure}.png"


def _x_axis(world: str) -> str:
    """The x-axis label of ``world``'s figures, from its registry entry (an unknown world's:
    the default label, of "obstacles")."""
    from rhtn.lab.measures import world_info
    from rhtn.worlds.registry import DEFAULT_X_LABEL

    info = world_info(world)
    return DEFAULT_X_LABEL.format(hazards="obstacles") if info is None else info.x_axis


def _drawing(agent: str) -> Drawing:
    """How ``agent``'s line is drawn: its variant's drawing (the default for an unknown name)."""
    from rhtn.worlds.variants import VARIANTS
    from rhtn.worlds.variants import Drawing as Default

    variant = VARIANTS.get(agent)
    return Default() if variant is None else variant.drawing


def _agent_order(agents: set[str]) -> list[str]:
    """The paper's agents in the paper's order, then any other agent by name."""
    return [a for a in PAPER_VARIANTS if a in agents] + sorted(agents - set(PAPER_VARIANTS))


def plot_figures(
    cells: Sequence[Cell], out_dir: str | Path, subtitle: str = "", *, redraw: bool = False
) -> list[Path]:
    """Draw one PNG per (world, measure) present in ``cells`` into ``out_dir``.

    Returns the paths of every figure, in the paper's order (world by world, measures in
    the order of :func:`rhtn.lab.measures.measures_of`). ``subtitle`` (e.g. ``"wind q =
    0.1"``) is added to every title, for figures of a configuration beyond the paper's.
    A figure already drawn from the same data is kept, not drawn again (see the module
    docstring); ``redraw`` draws every one regardless.
    """
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    drawn = {} if redraw else _read_drawn(out_dir)
    matplotlib = _matplotlib_version()
    worlds = list(dict.fromkeys(cell.world for cell in cells))
    paths = []
    changed = False
    for world in worlds:
        for measure in measures_of(world):
            series = [c for c in cells if c.world == world and c.measure == measure]
            if not series:
                continue
            path = out_dir / figure_name(world, measure)
            key = _figure_key(world, measure, subtitle, series, matplotlib)
            known = drawn.get(path.name)
            if known is None or known.get("key") != key or not _same_size(path, known):
                _draw(world, measure, subtitle, series, path)
                drawn[path.name] = {"key": key, "size": path.stat().st_size}
                changed = True
            paths.append(path)
    if changed:
        (out_dir / DRAWN_FILE).write_text(json.dumps(drawn, indent=1, sort_keys=True) + "\n")
    return paths


def _read_drawn(out_dir: Path) -> dict[str, Any]:
    """The keys the figures in ``out_dir`` were drawn with; empty when unknown or unreadable."""
    try:
        drawn = json.loads((out_dir / DRAWN_FILE).read_text())
    except (OSError, ValueError):
        return {}
    return drawn if isinstance(drawn, dict) else {}


def _same_size(path: Path, known: dict[str, Any]) -> bool:
    """True when ``path`` exists with the size it was written with (not replaced since)."""
    try:
        return path.stat().st_size == known.get("size")
    except OSError:
        return False


def _matplotlib_version() -> str:
    """matplotlib's version, read without importing it ("absent" when not installed: the
    first figure to draw then says which extra to install)."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("matplotlib")
    except PackageNotFoundError:
        return "absent"


def _figure_key(
    world: str, measure: str, subtitle: str, series: Sequence[Cell], matplotlib: str
) -> str:
    """A sha256 of everything the figure of ``series`` shows and how it is drawn."""
    content = {
        "style": [STYLE_VERSION, FIGURE_INCHES, FIGURE_DPI,
                  {agent: dataclasses.astuple(_drawing(agent))
                   for agent in sorted({c.agent for c in series})}],
        "matplotlib": matplotlib,
        "title": [world_title(world), measure_label(world, measure), subtitle,
                  _x_axis(world)],
        "series": sorted(
            (c.agent, c.p, c.summary.mean, c.summary.ci_low, c.summary.ci_high, c.summary.n)
            for c in series
        ),
    }
    text = json.dumps(content, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()


def _draw(world: str, measure: str, subtitle: str, series: Sequence[Cell], path: Path) -> None:
    """Draw the figure of one (world, measure) from its cells into ``path``."""
    from rhtn.extras import require

    require("plot", "drawing figures")
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    figure = Figure(figsize=FIGURE_INCHES, dpi=FIGURE_DPI)
    FigureCanvasAgg(figure)
    axes = figure.add_subplot()
    for agent in _agent_order({c.agent for c in series}):
        points = sorted((float(c.p), c.summary) for c in series if c.agent == agent)
        xs = [x for x, _ in points]
        means = [s.mean for _, s in points]
        drawing = _drawing(agent)
        colour = drawing.colour
        axes.plot(
            xs,
            means,
            marker=drawing.marker,
            linestyle=drawing.linestyle,
            zorder=drawing.zorder,
            color=colour,
            label=agent.capitalize(),
        )
        banded = [(x, s) for x, s in points if not math.isnan(s.ci_low)]
        if banded:
            axes.fill_between(
                [x for x, _ in banded],
                [s.ci_low for _, s in banded],
                [s.ci_high for _, s in banded],
                color=colour,
                alpha=0.18,
                linewidth=0,
            )
    axes.set_xlabel(_x_axis(world))
    axes.set_ylabel(measure_label(world, measure))
    where = f", {subtitle}" if subtitle else ""
    axes.set_title(
        f"{world_title(world)}{where}: {measure_label(world, measure)} (mean and 95% CI)"
    )
    axes.set_ylim(bottom=min(0.0, axes.get_ylim()[0]))
    axes.grid(True, alpha=0.3)
    axes.legend(title="agent")
    figure.tight_layout()
    figure.savefig(path, dpi=FIGURE_DPI)
