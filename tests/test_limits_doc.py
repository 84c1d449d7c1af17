"""docs/limits.md lists every bound of rhtn.limits with its value, so the two agree."""

from __future__ import annotations

from pathlib import Path

import pytest

from rhtn import limits

DOC = (Path(__file__).resolve().parents[1] / "docs" / "limits.md").read_text(encoding="utf-8")
BOUNDS = [name for name in vars(limits) if name.isupper()]


def _shown(value: int) -> set[str]:
    shown = {f"{value:,}", str(value)}
    if value % 2**20 == 0:
        shown.add(f"{value // 2**20} MiB")
    return shown


@pytest.mark.parametrize("name", BOUNDS)
def test_every_bound_has_its_row_with_its_value(name):
    rows = [line for line in DOC.splitlines() if f"`{name}`" in line]
    assert rows, f"docs/limits.md has no row for {name}"
    assert any(text in rows[0] for text in _shown(getattr(limits, name))), rows[0]
