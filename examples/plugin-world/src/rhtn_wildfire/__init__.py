"""rhtn-wildfire: a third rhtn world and an agent variant, as a plugin.

rhtn finds both through the entry points of this package's ``pyproject.toml``:
:data:`WILDFIRE` in the group ``rhtn.worlds`` and :data:`HOLD` in ``rhtn.variants``.
"""

from __future__ import annotations

from rhtn.rebel.policies import Adaptive
from rhtn.worlds.registry import GOAL, HAZARDS, OTHERS, OWN, Measure, WorldInfo
from rhtn.worlds.variants import Drawing, Variant
from rhtn_wildfire.hold import HoldRepair
from rhtn_wildfire.world import Wildfire, WildfireConfig, wildfire_domain

WILDFIRE = WorldInfo(
    simulator=Wildfire,
    title="WILDFIRE",
    domain=wildfire_domain,
    measures=(
        Measure("goals", "destinations reached per episode (of {bound})", lambda c: c.agents,
                score=+1),
        Measure("lost", "UAVs lost to the fire per episode (of {bound})", lambda c: c.agents),
        Measure("burning", "cells burning at the end (of {bound})", lambda c: c.fires),
        Measure("discrepancies", "D-discrepancies per episode"),
    ),
    goal_kind="destinations",
    hazard_char="^",
    hazard_drawing="zone",
    layers=(OWN, OTHERS, HAZARDS, GOAL),
    x_label="probability p that a burning cell spreads (per tick)",
)
"""WILDFIRE's entry in rhtn's world registry."""

HOLD = Variant(
    "adaptive-hold",
    policy=Adaptive,
    repair=HoldRepair(),
    summary="adaptive that holds its position while the fire blocks its step",
    drawing=Drawing("#ff7f0e", "P"),
)
"""An Adaptive variant whose repair holds position instead of stepping around."""

__all__ = ["HOLD", "WILDFIRE", "HoldRepair", "Wildfire", "WildfireConfig", "wildfire_domain"]
