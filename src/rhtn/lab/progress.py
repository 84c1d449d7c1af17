"""The progress bar of a sweep, on stderr: episodes done of total, rate, time left.

It stays quiet when its stream is not a terminal (a log file, a pipe, CI), so output
captured from ``rhtn sweep`` holds only what the command means to say.
"""

from __future__ import annotations

import sys
from typing import IO, Any


def progress_bar(
    total: int, done: int = 0, *, stream: IO[str] | None = None, desc: str = ""
) -> Any:
    """A tqdm bar over ``total`` episodes, ``done`` of them already stored.

    Disabled (every call a no-op) when ``stream`` (default stderr) is not a terminal.
    Use it as a context manager and call ``update(n)`` as episodes finish.
    """
    from tqdm import tqdm

    class _Bar(tqdm):
        # No monitor thread: the process pool forks its workers while the bar is up, and
        # a forked child should not inherit a thread's state.
        monitor_interval = 0

    stream = sys.stderr if stream is None else stream
    is_terminal = bool(getattr(stream, "isatty", lambda: False)())
    return _Bar(
        total=total,
        initial=done,
        desc=desc or None,
        unit="ep",
        file=stream,
        disable=not is_terminal,
        dynamic_ncols=True,
        smoothing=0.1,
    )
