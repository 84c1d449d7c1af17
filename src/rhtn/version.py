"""rhtn's version: a leaf module, so the lab, the pictures and the CLI read it without
importing the package root (and everything it imports)."""

__version__ = "0.1.0"
"""The version of this rhtn, as ``pyproject.toml`` gives it."""
