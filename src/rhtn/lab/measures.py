"""The measures of each world, named as in ``rhtn run --json``, with their labels.

Everything here is read from the worlds' registry (:data:`rhtn.worlds.registry.WORLDS`):
each world's measures in the order of its figures (the paper's Section 6: O-RESCHU goals,
penalty points, D-discrepancies; MONSTER goals, gold, deaths, D-discrepancies), their
labels and the world's title. The registry is imported on first use, so the results
store loads without the simulators.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from rhtn.lab.hddl_world import HDDLWorldInfo
    from rhtn.worlds.registry import WorldInfo

#: The measure columns of the results store's ``episodes`` table, in a fixed order: the
#: paper's worlds' measures. Any other world's measures are stored beside them
#: (:mod:`rhtn.lab.store`).
MEASURE_COLUMNS: tuple[str, ...] = ("goals", "penalty", "gold", "deaths", "discrepancies")

#: The keys of an episode result that are not measures.
RESULT_KEYS: frozenset[str] = frozenset({"domain", "agent", "p", "seed", "ticks"})


def world_info(world: str) -> WorldInfo | HDDLWorldInfo | None:
    """The registry's entry of ``world``; for ``hddl``, the HDDL world's (lab.hddl_world)."""
    from rhtn.lab.hddl_world import HDDL_WORLD, hddl_info
    from rhtn.worlds.registry import WORLDS

    return hddl_info() if world == HDDL_WORLD else WORLDS.get(world)


def world_title(world: str) -> str:
    """The world's title (``oreschu`` -> ``O-RESCHU``); an unknown world's name in capitals."""
    info = world_info(world)
    return world.upper() if info is None else info.title


def measures_of(world: str) -> tuple[str, ...]:
    """The measures of ``world`` in its figures' order; an unknown world gets every column."""
    info = world_info(world)
    return MEASURE_COLUMNS if info is None else info.measure_keys


def measure_label(world: str, measure: str) -> str:
    """The axis label of ``measure`` in ``world`` (the measure's key when it has none)."""
    info = world_info(world)
    if info is None or measure not in info.measure_keys:
        return measure
    return info.label(measure)


def measure_bounds(world: str, measure: str) -> tuple[float, float]:
    """The least and greatest value ``measure`` can take in an episode of ``world``.

    The paper's measures (:data:`MEASURE_COLUMNS`) are counts and points, never below
    0; the greatest is the measure's bound under the world's default configuration
    (goals of 5, gold of 10, deaths of 1), or none. Other worlds' measures are unbounded
    below unless their registry entry has a bound.
    """
    info = world_info(world)
    low = 0.0 if measure in MEASURE_COLUMNS else -math.inf
    if info is None or measure not in info.measure_keys:
        return low, math.inf
    bound = info.measure(measure).bound_of(info.config())
    return low, math.inf if bound is None else float(bound)
