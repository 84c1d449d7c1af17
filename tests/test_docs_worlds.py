"""docs/worlds.md matches the code: every setting and reading named, every default right."""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

from rhtn.worlds.config import MonsterConfig, OreschuConfig
from rhtn.worlds.readings import READINGS

ROOT = Path(__file__).resolve().parents[1]
DOC = (ROOT / "docs" / "worlds.md").read_text()
CONFIGS = (OreschuConfig, MonsterConfig)


def shown(value: object) -> str:
    """A default as the page writes it: true/false, 0.5, 20."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float) and value.is_integer():
        return str(int(value))
    return str(value)


def test_every_setting_of_both_worlds_is_named():
    for config in CONFIGS:
        for field in dataclasses.fields(config):
            assert f"`{field.name}`" in DOC, f"{config.__name__}.{field.name}"


def test_every_default_written_beside_a_setting_is_the_codes():
    defaults: dict[str, set[str]] = {}
    for config in CONFIGS:
        for field in dataclasses.fields(config):
            defaults.setdefault(field.name, set()).add(shown(field.default))
    written = re.findall(r"`(\w+)` \(([^);]*)[);]", DOC)
    checked = [(name, value) for name, value in written if name in defaults]
    assert len(checked) >= 30
    for name, value in checked:
        assert value in defaults[name], f"`{name}` ({value}): the code says {defaults[name]}"


def test_every_reading_is_in_the_table_with_its_values_default_first():
    table = [line.split("|") for line in DOC.splitlines() if line.startswith("| ")]
    rows = [cells for cells in table if len(cells) == 6 and " / " in cells[2]
            and cells[1].strip() not in ("reading", "---")]
    assert len(rows) == len(READINGS)
    for reading in READINGS:
        (row,) = [cells for cells in rows
                  if any(f"`{name}`" in cells[2] for name in reading.worlds.values())]
        values = row[3].strip()
        first = reading.values[0]
        assert values.startswith((f"`{first}`", shown(first))), (reading.name, values)


def test_nothing_points_outside_the_repository():
    for path in [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]:
        text = path.read_text()
        assert "SPEC section" not in text and "SPEC.md" not in text, path
        assert not re.search(r"\bissue \d+", text), path


def test_no_source_file_cites_the_spec_users_do_not_have():
    # Docstrings, help texts and the reports' sentences cite docs/worlds.md instead.
    shipped = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md")),
               *sorted(p for p in (ROOT / "src" / "rhtn").rglob("*")
                       if p.suffix in (".py", ".md", ".js", ".html", ".css", ".csv"))]
    citing = [str(path.relative_to(ROOT)) for path in shipped
              if re.search(r"\bSPEC\b", path.read_text())]
    assert citing == []


def test_the_report_cites_only_what_the_repository_ships(tmp_path):
    from rhtn.lab.grid import EpisodeSpec
    from rhtn.lab.report import write_report
    from rhtn.lab.store import ResultsStore, episode_row

    with ResultsStore.open(tmp_path, create=True) as store:
        store.bind_base_seed(0)
        store.bind_world("oreschu", "h1", {"energy": 38})
        store.write([
            episode_row(EpisodeSpec("oreschu", agent, p, k, seed=k),
                        {"ticks": 10, "goals": 2 + k % 2, "penalty": 150, "discrepancies": 5},
                        "h1")
            for agent in ("compliant", "nonadaptive", "adaptive")
            for p in ("0", "0.25", "0.5") for k in range(4)
        ])
    text = write_report(tmp_path).report.read_text()
    assert "docs/worlds.md" in text
    assert "SPEC" not in text and not re.search(r"\bissue \d+", text)
