"""Seeded random streams: independent, and the same for the same seed."""

from __future__ import annotations

import pytest

from rhtn.errors import ConfigError
from rhtn.worlds.streams import Streams, check_seed


def test_the_same_seed_gives_the_same_streams_and_they_differ_from_each_other():
    first, again = Streams.from_seed(7), Streams.from_seed(7)
    draws = [s.random() for s in (first.map, first.user, first.respawn, first.place, first.fight)]
    assert draws == [s.random() for s in (again.map, again.user, again.respawn, again.place,
                                          again.fight)]
    assert len(set(draws)) == 5
    assert Streams.from_seed(8).map.random() != Streams.from_seed(7).map.random()


@pytest.mark.parametrize("seed", [-1, 1.5, "7", True])
def test_a_seed_is_a_non_negative_integer(seed):
    with pytest.raises(ConfigError, match="the seed must be a non-negative integer"):
        check_seed(seed)
