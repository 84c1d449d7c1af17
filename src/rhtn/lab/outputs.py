"""Check that every path a command writes can be written, before it writes any of them.

A command that writes several files (``rhtn report``: REPORT.md, summary.csv and the
figures) must not fail half-way and leave some rewritten and some not: it lists its
outputs first and calls :func:`check_outputs`, which only looks and writes nothing.
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from pathlib import Path

from rhtn.errors import ConfigError


def check_outputs(files: Iterable[str | Path] = (), dirs: Iterable[str | Path] = ()) -> None:
    """Refuse, naming the first culprit, unless every file and folder can be written.

    A file must be absent or a regular file this process may write; a folder absent or
    a folder it may write into; whatever is absent must have a writable folder as its
    nearest existing ancestor.

    Raises:
        ConfigError: e.g. ``"cannot write DIR/REPORT.md: it is a folder"``.
    """
    # Folders first: a file where a folder goes is named as such, not via a file in it.
    for path in map(Path, dirs):
        if path.exists() or path.is_symlink():
            if not path.is_dir():
                raise ConfigError(f"cannot write into {path}: it is a file, not a folder")
            if not os.access(path, os.W_OK | os.X_OK):
                raise ConfigError(f"cannot write into {path}: permission denied")
        else:
            _check_creatable(path)

    for path in map(Path, files):
        if path.is_dir():
            raise ConfigError(f"cannot write {path}: it is a folder (move it away)")
        if path.exists():
            if not path.is_file():
                raise ConfigError(f"cannot write {path}: it is not a regular file")
            if not os.access(path, os.W_OK):
                raise ConfigError(f"cannot write {path}: permission denied")
        else:
            _check_creatable(path)

def _check_creatable(path: Path) -> None:
    """``path`` is absent: its nearest existing ancestor must be a writable folder."""
    parent = path.parent
    while not parent.exists() and parent != parent.parent:
        parent = parent.parent
    if not parent.is_dir():
        raise ConfigError(f"cannot write {path}: {parent} is a file, not a folder")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise ConfigError(f"cannot write {path}: permission denied in {parent}")
