"""Episode pictures as files: one tick as a PNG, the whole episode as an animated GIF.

Both draw each tick with :func:`rhtn.viz.painter.paint` and put a caption strip above
the map: the episode (domain, agent, p, seed) and the tick with its measures so far.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

from rhtn.errors import ConfigError
from rhtn.viz.painter import load_font, paint, world_look
from rhtn.viz.palette import rgb
from rhtn.viz.records import EpisodeTrace

if TYPE_CHECKING:
    import numpy as np


def caption_height(cell_px: int) -> int:
    """The height in pixels of the caption strip drawn above a map of ``cell_px`` cells."""
    return 2 * (_caption_font_px(cell_px) + 4) + 4


def frame(
    trace: EpisodeTrace, index: int, *, cell_px: int = 24, caption: bool = True
) -> np.ndarray:
    """Tick ``trace.ticks[index]`` with the paths so far, as an RGB array.

    With ``caption`` the array is :func:`caption_height` rows taller than the map: the
    caption strip sits on top.
    """
    import numpy as np

    picture = paint(trace.episode, trace.ticks[index], paths=trace.paths(index), cell_px=cell_px)
    if not caption:
        return picture
    strip = _caption(trace, index, picture.shape[1], cell_px)
    return np.concatenate([strip, picture], axis=0)


def resolve_tick(trace: EpisodeTrace, tick: int | None) -> int:
    """The index in ``trace.ticks`` of tick number ``tick`` (None: the last tick).

    Raises :class:`~rhtn.errors.ConfigError` for a tick the episode does not have.
    """
    if tick is None:
        return len(trace.ticks) - 1
    last = trace.ticks[-1]["tick"]
    if tick < 0:
        raise ConfigError(f"--tick must be 0 or more, got {tick}")
    if tick > last:
        raise ConfigError(
            f"--tick {tick} is beyond the episode's end: it ended at tick {last} "
            f"(choose 0 to {last})"
        )
    try:
        return trace.tick_index(tick)
    except KeyError:
        raise ConfigError(f"the trace has no record of tick {tick}") from None


def write_png(
    trace: EpisodeTrace,
    path: str | Path,
    *,
    tick: int | None = None,
    cell_px: int = 24,
    caption: bool = True,
) -> Path:
    """Write tick number ``tick`` (None: the last) of ``trace`` as a PNG; returns the path."""
    from PIL import Image

    index = resolve_tick(trace, tick)
    path = Path(path)
    image = Image.fromarray(frame(trace, index, cell_px=cell_px, caption=caption), "RGB")
    _save(image, path, format="PNG", optimize=True)
    return path


def write_gif(
    trace: EpisodeTrace,
    path: str | Path,
    *,
    cell_px: int = 24,
    frame_ms: int = 250,
    end_ms: int = 2000,
) -> Path:
    """Write the whole episode as an animated GIF, one frame per tick; returns the path.

    Each frame shows ``frame_ms`` milliseconds, the last one ``end_ms`` so a looping
    animation pauses on the outcome. Frames always carry the caption: its tick number
    keeps consecutive frames distinct, which GIF writers would otherwise merge.
    """
    from PIL import Image

    if frame_ms <= 0 or end_ms <= 0:
        raise ConfigError(f"frame durations must be positive, got {frame_ms} and {end_ms} ms")
    frames = [
        _to_palette(Image.fromarray(frame(trace, i, cell_px=cell_px), "RGB"))
        for i in range(len(trace.ticks))
    ]
    durations = [frame_ms] * (len(frames) - 1) + [end_ms]
    path = Path(path)
    _save(
        frames[0],
        path,
        format="GIF",
        save_all=True,
        append_images=frames[1:],
        duration=durations,
        loop=0,
        disposal=1,
    )
    return path


def _to_palette(image: Any) -> Any:
    """One adaptive palette per frame, without dithering: flat colours stay exact."""
    from PIL import Image

    return image.quantize(colors=256, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE)


def _save(image: Any, path: Path, **options: Any) -> None:
    try:
        image.save(path, **options)
    except OSError as err:
        raise ConfigError(f"cannot write {path}: {err.strerror or err}") from None


def _caption_font_px(cell_px: int) -> int:
    return max(10, min(14, cell_px // 2))


def _caption(trace: EpisodeTrace, index: int, width: int, cell_px: int) -> np.ndarray:
    """The strip above the map: what episode this is, and the tick with its measures."""
    import numpy as np
    from PIL import Image, ImageDraw

    episode, tick = trace.episode, trace.ticks[index]
    size = _caption_font_px(cell_px)
    font = load_font(size)
    title = world_look(episode)[0]
    head = f"{title} · {episode.get('agent')} · p={episode.get('p')} · seed {episode.get('seed')}"
    measures = tick.get("measures") or {}
    line = f"tick {tick['tick']}/{trace.ticks[-1]['tick']}"
    if measures:
        line += " · " + " · ".join(f"{k} {_number(v)}" for k, v in measures.items())
    strip = Image.new("RGB", (width, caption_height(cell_px)), rgb("caption"))
    draw = ImageDraw.Draw(strip)
    for row, text in enumerate((head, line)):
        text = _fit(draw, text, font, width - 8)
        draw.text((4, 4 + row * (size + 4)), text, font=font, fill=rgb("caption_text"))
    return np.asarray(strip, dtype=np.uint8)


def _number(value: Any) -> str:
    return f"{value:.4g}" if isinstance(value, float) else str(value)


def _fit(draw: Any, text: str, font: Any, room: int) -> str:
    """``text`` cut with an ellipsis so it fits ``room`` pixels: a narrow map keeps its caption."""
    if draw.textlength(text, font=font) <= room:
        return text
    while text and draw.textlength(text + "…", font=font) > room:
        text = text[:-1]
    return text + "…"
