"""The sweep grid: which (world, agent, p, episode) to run, and the seed of each.

Seeds. The episode with index ``k`` of world ``w`` runs with the world seed
``world_seed(base_seed, w, k)``, a hash of those three values alone. It does not depend
on the agent, so the three agents are compared on the same maps (docs/worlds.md), and it
does not depend on ``p`` either, so every point of a curve starts from the same 100 maps:
the map-to-map noise is common to all the points, and what changes along the curve is the
respawn probability alone. It does not depend on the position of the episode in the grid,
so a wider grid reuses the seeds of the episodes already run.

Probabilities. ``p`` is kept as a canonical decimal text (``p_key``): ``0.15`` reached as
``0 + 3 * 0.05`` and ``0.15`` typed in a list are the same key, with no float drift.
"""

from __future__ import annotations

import hashlib
import math
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass
from decimal import Decimal, InvalidOperation

from rhtn.errors import ConfigError
from rhtn.limits import MAX_SWEEP_EPISODES

#: The respawn probabilities of the paper: 0, 0.05, ..., 0.5.
PAPER_PROBABILITIES: tuple[float, ...] = tuple(float(Decimal(i) / 20) for i in range(11))
#: Episodes per (world, agent, p) in the paper.
PAPER_EPISODES = 100

# p is compared at this many decimal places: finer than any grid anyone types.
_P_DECIMALS = 9


def p_key(p: float | str | Decimal) -> str:
    """The canonical text of a probability: ``0.15000000000000002`` -> ``"0.15"``, 0 -> ``"0"``.

    Rounds to 1e-9, then writes the shortest decimal of that number, so the same
    probability reached by different arithmetic always gives the same key.
    """
    try:
        value = float(p)
    except (TypeError, ValueError):
        raise ConfigError(f"probability {p!r} is not a number") from None
    if not math.isfinite(value):
        raise ConfigError(f"probability {p!r} is not a finite number")
    text = format(Decimal(repr(round(value, _P_DECIMALS))).normalize(), "f")
    return "0" if text in ("-0", "0") else text


def _decimal(text: str, what: str, source: str) -> Decimal:
    """``text`` as an exact Decimal, or a ConfigError naming ``what`` inside ``source``."""
    try:
        value = Decimal(text.strip())
    except InvalidOperation:
        raise ConfigError(f"--p {source!r}: {what} {text.strip()!r} is not a number") from None
    if not value.is_finite():
        raise ConfigError(f"--p {source!r}: {what} {text.strip()!r} is not a finite number")
    return value


def parse_probabilities(text: str) -> tuple[float, ...]:
    """Parse ``--p``: ``start:stop:step`` (both ends included) or a comma-separated list.

    ``0:0.5:0.05`` gives the paper's 11 values, computed in exact decimal arithmetic.
    The result is sorted and free of duplicates; every value must lie in [0, 1].

    Raises:
        ConfigError: naming the offending part of ``text``.
    """
    source = text
    text = text.strip()
    if not text:
        raise ConfigError("--p is empty; give start:stop:step (e.g. 0:0.5:0.05) or a list")
    if ":" in text:
        parts = text.split(":")
        if len(parts) != 3:
            raise ConfigError(
                f"--p {source!r}: a range is start:stop:step (three numbers), got {len(parts)}"
            )
        start, stop, step = (
            _decimal(part, name, source)
            for part, name in zip(parts, ("start", "stop", "step"), strict=True)
        )
        if step <= 0:
            raise ConfigError(f"--p {source!r}: step must be positive, got {step}")
        if stop < start:
            raise ConfigError(f"--p {source!r}: stop {stop} is below start {start}")
        steps = (stop - start) / step
        if steps != steps.to_integral_value():
            raise ConfigError(
                f"--p {source!r}: stop {stop} is not start {start} plus a whole number of "
                f"steps {step}, so it cannot be included"
            )
        if steps > 100_000:
            raise ConfigError(f"--p {source!r}: {steps} steps is more than anyone means")
        values = [start + i * step for i in range(int(steps) + 1)]
    else:
        values = []
        for part in text.split(","):
            if not part.strip():
                raise ConfigError(f"--p {source!r}: empty item in the list")
            values.append(_decimal(part, "value", source))
    for value in values:
        if not 0 <= value <= 1:
            raise ConfigError(f"--p {source!r}: probability {value} is outside [0, 1]")
    unique = {p_key(value): float(p_key(value)) for value in values}
    return tuple(sorted(unique.values()))


def _names(text: str, what: str, flag: str, known: Sequence[str]) -> tuple[str, ...]:
    """A comma-separated list of names, each in ``known``, duplicates dropped, order kept."""
    names: list[str] = []
    for part in text.split(","):
        name = part.strip().lower()
        if not name:
            raise ConfigError(f"{flag} {text!r}: empty item in the list")
        if name not in known:
            raise ConfigError(
                f"{flag} {text!r}: unknown {what} {name!r}; choose from {', '.join(known)}"
            )
        if name not in names:
            names.append(name)
    return tuple(names)


def parse_agents(text: str) -> tuple[str, ...]:
    """Parse ``--agents``: comma-separated variants of :data:`rhtn.worlds.variants.VARIANTS`."""
    from rhtn.worlds.variants import VARIANTS

    return _names(text, "agent", "--agents", tuple(VARIANTS))


def parse_worlds(text: str, available: Sequence[str] | None = None) -> tuple[str, ...]:
    """Parse ``--world``: one world, a comma-separated list, or ``all``.

    ``available`` defaults to the worlds of :data:`rhtn.worlds.WORLDS`.
    """
    if available is None:
        from rhtn.worlds import WORLDS

        available = tuple(WORLDS)
    if text.strip().lower() == "all":
        return tuple(available)
    return _names(text, "world", "--world", tuple(available))


def world_seed(base_seed: int, world: str, episode: int) -> int:
    """The world seed of episode ``episode`` of ``world``: the same for every agent and p.

    A 63-bit integer from a BLAKE2b hash of ``(base_seed, world, episode)``: stable
    across Python versions and processes (unlike ``hash``), and unrelated between
    neighbouring episodes.
    """
    digest = hashlib.blake2b(
        f"rhtn-world-seed:{int(base_seed)}:{world}:{int(episode)}".encode(), digest_size=8
    ).digest()
    return int.from_bytes(digest, "big") >> 1


@dataclass(frozen=True, slots=True)
class EpisodeSpec:
    """One episode of a sweep: what to run and with which world seed.

    ``p`` is the canonical key of :func:`p_key`; :attr:`p_value` is its float.
    """

    world: str
    agent: str
    p: str
    episode: int
    seed: int

    @property
    def p_value(self) -> float:
        """The respawn probability as a float, as passed to the episode function."""
        return float(self.p)

    @property
    def key(self) -> tuple[str, str, str, int]:
        """``(world, agent, p, episode)``: what identifies the episode inside one configuration."""
        return (self.world, self.agent, self.p, self.episode)


@dataclass(frozen=True)
class Grid:
    """A sweep: every (world, agent, p, episode) of the product, seeded from ``base_seed``."""

    worlds: tuple[str, ...]
    agents: tuple[str, ...]
    probabilities: tuple[float, ...]
    episodes: int
    base_seed: int = 0

    def __post_init__(self) -> None:
        for name in ("worlds", "agents", "probabilities"):
            if not getattr(self, name):
                raise ConfigError(f"a sweep needs at least one of {name}")
        if isinstance(self.episodes, bool) or not isinstance(self.episodes, int):
            raise ConfigError(f"--episodes must be a whole number, got {self.episodes!r}")
        if self.episodes < 1:
            raise ConfigError(f"--episodes must be at least 1, got {self.episodes}")
        if isinstance(self.base_seed, bool) or not isinstance(self.base_seed, int):
            raise ConfigError(f"--seed must be a whole number, got {self.base_seed!r}")
        if self.base_seed < 0:
            raise ConfigError(f"--seed must be 0 or more, got {self.base_seed}")
        if len(self) > MAX_SWEEP_EPISODES:
            raise ConfigError(
                f"the sweep would hold {len(self):,} episodes ({len(self.worlds)} worlds x "
                f"{len(self.agents)} agents x {len(self.probabilities)} p x {self.episodes:,} "
                f"episodes), more than the {MAX_SWEEP_EPISODES:,} one sweep may; split it "
                f"into several sweeps into one --out"
            )

    @property
    def p_keys(self) -> tuple[str, ...]:
        """The probabilities as canonical keys, in order."""
        return tuple(p_key(p) for p in self.probabilities)

    def __len__(self) -> int:
        return len(self.worlds) * len(self.agents) * len(self.probabilities) * self.episodes

    def specs(self, worlds: Iterable[str] | None = None) -> Iterator[EpisodeSpec]:
        """Every episode of the grid (or of the given worlds), world by world, lazily."""
        for world in self.worlds if worlds is None else worlds:
            for agent in self.agents:
                for p in self.p_keys:
                    for k in range(self.episodes):
                        yield EpisodeSpec(world, agent, p, k, world_seed(self.base_seed, world, k))


def paper_grid(base_seed: int = 0) -> Grid:
    """The paper's experiment: both worlds, three agents, 11 probabilities, 100 episodes."""
    # Lazily: the store imports this module, and stays below the worlds.
    from rhtn.worlds.registry import PAPER_WORLDS
    from rhtn.worlds.variants import PAPER_VARIANTS

    return Grid(PAPER_WORLDS, PAPER_VARIANTS, PAPER_PROBABILITIES, PAPER_EPISODES, base_seed)
