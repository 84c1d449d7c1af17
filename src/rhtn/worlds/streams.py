"""Seeded random streams: one independent generator per kind of chance in an episode.

An episode's seed gives eight ``random.Random`` streams, each seeded from the text
``"rhtn/<seed>/<stream>"`` (``random.Random`` hashes text seeds with SHA-512, the same on
every platform and Python version since 3.2):

- ``map``: the start cell, the goal cells and the hazards' first places;
- ``user``: the simulated user's choice of goals;
- ``respawn``: each hazard's respawn coin (one draw per hazard per tick, always, so the
  coins line up tick by tick whatever the agents do);
- ``place``: where a respawning hazard lands;
- ``fight``: MONSTER's fight rounds;
- ``wind``: whether and which way each step drifts (the ``wind`` setting, beyond the
  paper); drawn only when wind is on, and from its own stream, so turning wind on
  leaves every other stream's draws as they were;
- ``order``: each agent's coin per tick for the reading ``step_order=random``;
- ``ties``: each agent's tie order per tick for the reading ``repair_ties=random``
  (both drawn only under those readings, one number per agent per tick, always).

So the same (world, configuration, seed) lays out the same map and makes the same user
choices for every agent variant, and the respawn coins agree for as long as the episodes
both run. Where a hazard lands depends on where the agents stand, so those draws agree
only until the agents' paths part. ``random.Random`` rather than numpy: its scalar draws
are several times cheaper, and these loops draw one number at a time.
"""

from __future__ import annotations

import random
from dataclasses import dataclass

from rhtn.errors import ConfigError

STREAMS = ("map", "user", "respawn", "place", "fight", "wind", "order", "ties")


def check_seed(seed: object) -> int:
    """``seed`` if it is a non-negative integer, else :class:`ConfigError`."""
    if type(seed) is not int or seed < 0:
        raise ConfigError(f"the seed must be a non-negative integer, not {seed!r}")
    return seed


@dataclass(frozen=True, slots=True)
class Streams:
    """The independent random streams of one episode (see the module docstring)."""

    map: random.Random
    user: random.Random
    respawn: random.Random
    place: random.Random
    fight: random.Random
    wind: random.Random
    order: random.Random
    ties: random.Random

    @classmethod
    def from_seed(cls, seed: int) -> Streams:
        """The streams of the episode with this seed."""
        check_seed(seed)
        return cls(*(random.Random(f"rhtn/{seed}/{name}") for name in STREAMS))
