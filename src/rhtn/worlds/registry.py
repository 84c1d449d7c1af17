"""The worlds by name: what ``run_episode``, the CLI and the adapters look a world up in."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from types import MappingProxyType

from rhtn.errors import ConfigError
from rhtn.htn.domain import Domain
from rhtn.worlds.config import MonsterConfig, OreschuConfig
from rhtn.worlds.monster import Monster, monster_domain
from rhtn.worlds.oreschu import Oreschu, oreschu_domain
from rhtn.worlds.simulator import GridWorld


@dataclass(frozen=True, slots=True)
class WorldInfo:
    """One world: its simulator class, configuration class, domain factory and measures.

    Attributes:
        name: ``"oreschu"`` or ``"monster"``.
        simulator: the :class:`~rhtn.worlds.simulator.GridWorld` subclass.
        config: its configuration dataclass.
        domain: builds a fresh copy of its HTN domain.
        hazard_kind: ``"red zone"`` or ``"monster"``.
        measures: the measure keys of ``rhtn run --json`` after ``ticks``, in order.
    """

    name: str
    simulator: type[GridWorld]
    config: type
    domain: Callable[[], Domain]
    hazard_kind: str
    measures: tuple[str, ...]


WORLDS: Mapping[str, WorldInfo] = MappingProxyType(
    {
        "oreschu": WorldInfo(
            "oreschu", Oreschu, OreschuConfig, oreschu_domain, "red zone",
            ("goals", "discrepancies", "penalty"),
        ),
        "monster": WorldInfo(
            "monster", Monster, MonsterConfig, monster_domain, "monster",
            ("goals", "discrepancies", "gold", "deaths"),
        ),
    }
)
"""Read-only: world name -> :class:`WorldInfo`."""


def world_named(name: object) -> WorldInfo:
    """The world called ``name``, or :class:`ConfigError` listing the worlds."""
    info = WORLDS.get(name) if isinstance(name, str) else None
    if info is None:
        raise ConfigError(f"unknown world {name!r}; choose one of {', '.join(WORLDS)}")
    return info
