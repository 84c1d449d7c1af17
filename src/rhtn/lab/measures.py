"""The measures of each world, named as in ``rhtn run --json``, with their labels.

The order is the order of the paper's figures (Section 6): O-RESCHU goals, penalty
points, D-discrepancies; MONSTER goals, gold, deaths, D-discrepancies.
"""

from __future__ import annotations

from types import MappingProxyType

#: Every measure column of the results store, in a fixed order.
MEASURE_COLUMNS: tuple[str, ...] = ("goals", "penalty", "gold", "deaths", "discrepancies")

#: The measures of each world, in the order of the paper's figures.
WORLD_MEASURES: MappingProxyType[str, tuple[str, ...]] = MappingProxyType(
    {
        "oreschu": ("goals", "penalty", "discrepancies"),
        "monster": ("goals", "gold", "deaths", "discrepancies"),
    }
)

#: How the figures and the report name each world.
WORLD_TITLES: MappingProxyType[str, str] = MappingProxyType(
    {"oreschu": "O-RESCHU", "monster": "MONSTER"}
)

#: The y-axis label of each measure, per world where the wording differs.
_LABELS: MappingProxyType[tuple[str, str], str] = MappingProxyType(
    {
        ("oreschu", "goals"): "goals achieved per episode (of 5)",
        ("monster", "goals"): "goals achieved per episode (of 2)",
        ("oreschu", "penalty"): "penalty points per episode",
        ("monster", "gold"): "gold collected per episode (of 35)",
        ("monster", "deaths"): "NPC deaths per episode",
        ("oreschu", "discrepancies"): "D-discrepancies per episode",
        ("monster", "discrepancies"): "D-discrepancies per episode",
    }
)

#: The keys of an episode result that are not measures.
RESULT_KEYS: frozenset[str] = frozenset({"domain", "agent", "p", "seed", "ticks"})


def world_title(world: str) -> str:
    """The paper's name of ``world`` (``oreschu`` -> ``O-RESCHU``)."""
    return WORLD_TITLES.get(world, world.upper())


def measures_of(world: str) -> tuple[str, ...]:
    """The measures of ``world``; an unknown world gets every measure column."""
    return WORLD_MEASURES.get(world, MEASURE_COLUMNS)


def measure_label(world: str, measure: str) -> str:
    """The axis label of ``measure`` in ``world``."""
    return _LABELS.get((world, measure), measure)
