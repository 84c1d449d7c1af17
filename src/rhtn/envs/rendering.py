"""The environments' two render modes: ``rgb_array`` (the shared painter) and ``ansi`` (text).

Both reuse what the rest of rhtn draws with, so an environment's picture of a state is
the one ``rhtn run`` and ``rhtn render`` give: ``rgb_array`` is
:func:`rhtn.viz.painter.paint` of the trace records the simulator writes (the paths the
agents took included), ``ansi`` is :func:`rhtn.worlds.ascii.render`, the text grid of
``rhtn run --ascii``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from rhtn.envs.driver import WorldDriver

if TYPE_CHECKING:
    import numpy as np

RENDER_MODES: tuple[str, ...] = ("rgb_array", "ansi")
"""The render modes both environments support."""


def check_render_mode(render_mode: str | None) -> str | None:
    """``render_mode`` if it is None or one of :data:`RENDER_MODES`, else ValueError."""
    if render_mode is not None and render_mode not in RENDER_MODES:
        raise ValueError(
            f"unknown render_mode {render_mode!r}; choose one of {', '.join(RENDER_MODES)} "
            f"or None"
        )
    return render_mode


def render(driver: WorldDriver, render_mode: str | None, cell_px: int) -> np.ndarray | str | None:
    """The current tick in ``render_mode``: an RGB array, a text grid, or None (no mode)."""
    if render_mode is None:
        return None
    if render_mode == "rgb_array":
        from rhtn.viz.painter import paint

        return paint(
            driver.episode_record(),
            driver.world.tick_record(),
            paths=driver.paths,
            cell_px=cell_px,
        )
    from rhtn.worlds.ascii import render as text_grid

    return text_grid(driver.world) + "\n"
