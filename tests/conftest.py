"""Shared fixtures: small hand-drawn grid domains, so scenarios read as pictures."""

from __future__ import annotations

import sys
from pathlib import Path

# The tests' own helpers (ascii maps for the core tests) live beside them.
sys.path.insert(0, str(Path(__file__).parent))
