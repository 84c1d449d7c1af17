"""An HDDL problem with directives and events as a world of ``rhtn sweep``.

The world is called :data:`HDDL_WORLD` (``"hddl"``). Its settings name four files,
``domain``, ``problem``, ``directives`` and ``events`` (the last two optional), and may
set ``max_ticks`` (default 1000) and ``lookahead`` (default 1). One episode is
``rhtn act``'s (:class:`rhtn.hddl.online.OnlineEpisode`), and its measures are
:data:`rhtn.hddl.online.MEASURES`.

What p means here. The swept probability ``p`` is the probability of every
``(each-tick P (pred ...))`` event that makes a fact true (a town floods, a red zone
appears: the hazard "respawns"); the file's ``P`` is replaced. The ``not`` forms (a town
dries) and the scheduled ``(at T ...)`` events keep the file's values. An events file
without such an event leaves p nothing to set, and is refused.

Configuration hash. The hash is taken over the content of the four files (their sha256,
not their paths), ``max_ticks`` and ``lookahead``: a changed file is never mixed with
results made from the old one, and a file moved elsewhere unchanged resumes. Every
episode re-checks the hash of the files it reads, so a file edited during a sweep stops
the sweep rather than mixing two versions in one results file.

Seeds. Episode ``k`` seeds the events' stream with ``world_seed(base_seed, "hddl", k)``:
the same for every agent and p, as in the grid worlds.
"""

from __future__ import annotations

import copy
import dataclasses
import hashlib
import json
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

from rhtn.errors import ConfigError
from rhtn.worlds.variants import PAPER_VARIANTS, variant_named

HDDL_WORLD = "hddl"
"""The world's name in ``--world``, the results store and the figures."""

FILES: tuple[str, ...] = ("domain", "problem", "directives", "events")
"""The file settings, in order; ``domain`` and ``problem`` are required."""

DEFAULTS: dict[str, int] = {"max_ticks": 1000, "lookahead": 1}
"""The whole-number settings and their defaults."""

AGENTS: tuple[str, ...] = PAPER_VARIANTS
"""The agent variants an HDDL world runs: the paper's three."""

#: Raised when what an HDDL episode means changes, so old results are never mixed in.
SEMANTICS = 1


@dataclass(frozen=True, slots=True)
class _Measure:
    key: str
    label: str

    def bound_of(self, config: object) -> int | None:
        """No bound: it depends on the problem, not on a default configuration."""
        return None


class HDDLWorldInfo:
    """What the lab reads of the HDDL world: its title, measures and labels.

    The same attributes as :class:`rhtn.worlds.registry.WorldInfo` that the store, the
    report and the figures read; the measures and labels are
    :data:`rhtn.hddl.online.MEASURES`' (``ticks`` is every world's, not a measure).
    """

    name = HDDL_WORLD
    title = "HDDL"
    hazard_kind = "positive each-tick event"  # what p sets, for the figures' x label

    def __init__(self) -> None:
        from rhtn.hddl.online import MEASURES

        self.measures = tuple(
            _Measure(key, f"{label.split(' (')[0]} per episode")
            for key, label in MEASURES if key != "ticks"
        )

    @property
    def x_axis(self) -> str:
        """The figures' x-axis label, worded as a grid world's by default."""
        from rhtn.worlds.registry import DEFAULT_X_LABEL

        return DEFAULT_X_LABEL.format(hazards=f"{self.hazard_kind}s")

    @property
    def measure_keys(self) -> tuple[str, ...]:
        """The measures' keys, in the order of :data:`rhtn.hddl.online.MEASURES`."""
        return tuple(m.key for m in self.measures)

    def measure(self, key: str) -> _Measure:
        """The measure called ``key``; ConfigError naming the measures otherwise."""
        from rhtn.worlds.registry import measure_named

        return measure_named(HDDL_WORLD, self.measures, key)

    def label(self, key: str) -> str:
        """The axis label of measure ``key``."""
        return self.measure(key).label

    def config(self) -> None:
        """No default configuration: the files are the configuration."""
        return None


@lru_cache(maxsize=1)
def hddl_info() -> HDDLWorldInfo:
    """The HDDL world's :class:`HDDLWorldInfo` (one per process)."""
    return HDDLWorldInfo()


def parse_settings(items: Sequence[str]) -> dict[str, Any]:
    """The HDDL world's settings from ``--set key=value`` items, checked, files loaded once.

    File paths are made absolute and each file's sha256 is recorded under ``sha256``;
    the four files are read and checked together (:func:`rhtn.hddl.world.load_world`),
    so a missing or malformed file fails here, before the results directory is touched.

    Raises:
        ConfigError: an unknown setting, a bad value, or ``domain``/``problem`` missing.
        HDDLError: a file that cannot be read or is not valid, naming the file and line.
    """
    known = (*FILES, *DEFAULTS)
    given: dict[str, str] = {}
    for item in items:
        key, sep, text = item.partition("=")
        key = key.strip()
        if not sep or not key:
            raise ConfigError(f"--set {item!r}: write a setting as key=value, e.g. "
                              f"domain=examples/hddl/trucks/domain.hddl")
        if key == "p":
            raise ConfigError("--set p=...: p is swept, give it with --p")
        if key not in known:
            raise ConfigError(f"--set {item!r}: the hddl world has no setting {key!r}; "
                              f"its settings: {', '.join(known)}")
        given[key] = text.strip()
    missing = [name for name in ("domain", "problem") if not given.get(name)]
    if missing:
        raise ConfigError(f"--world hddl needs --set {'=FILE and --set '.join(missing)}=FILE "
                          f"(and optionally directives=FILE, events=FILE)")
    settings: dict[str, Any] = {}
    for name in FILES:
        if given.get(name):
            settings[name] = str(Path(given[name]).resolve())
    for name, default in DEFAULTS.items():
        text = given.get(name, str(default))
        try:
            value = int(text)
        except ValueError:
            raise ConfigError(f"--set {name}={text}: {name} takes a whole number") from None
        if value < 1:
            raise ConfigError(f"--set {name}={text}: {name} must be at least 1")
        settings[name] = value
    settings["sha256"] = {name: _sha256(settings[name]) for name in FILES if name in settings}
    world = _load(tuple(settings.get(name) for name in FILES),
                  tuple(sorted(settings["sha256"].items())))
    events = world.events_model
    if events is None or not any(e.positive for e in events.each_tick):
        raise ConfigError(
            f"{settings.get('events', 'no events file')}: p is the probability of the "
            f"(each-tick P (pred ...)) events that make a fact true, and there is none; "
            f"add one to the events file (rhtn act runs a world without them)"
        )
    return settings


def world_config(settings: Mapping[str, Any]) -> tuple[str, dict[str, Any]]:
    """``(config hash, settings to record)`` of settings from :func:`parse_settings`.

    The hash covers the files' content, ``max_ticks``, ``lookahead`` and
    :data:`SEMANTICS`, never the paths.
    """
    recorded = {**settings, "semantics": SEMANTICS}
    hashed = {key: value for key, value in recorded.items() if key not in FILES}
    text = json.dumps({"world": HDDL_WORLD, **hashed}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest(), recorded


def run_hddl_episode(
    world: str, agent: str, p: float, seed: int, **settings: Any
) -> dict[str, Any]:
    """One online episode of the HDDL world (the sweep's episode function).

    ``settings`` are :func:`parse_settings`'; returns ``{"agent", "seed", "ticks", ...}``
    with the measures of :data:`rhtn.hddl.online.MEASURES`.

    Raises:
        ConfigError: ``world`` is not the HDDL world, an agent it does not run, or a file
            whose content changed since the sweep began.
    """
    from rhtn.hddl.online import OnlineEpisode

    if world != HDDL_WORLD:
        raise ConfigError(f"run_hddl_episode runs the {HDDL_WORLD} world, not {world!r}")
    if agent not in AGENTS:
        raise ConfigError(f"the {HDDL_WORLD} world runs the agents {', '.join(AGENTS)}, "
                          f"not {agent!r}")
    base = _load(tuple(settings.get(name) for name in FILES),
                 tuple(sorted(settings["sha256"].items())))
    episode = OnlineEpisode(_with_p(base, p), variant_named(agent).policy(),
                            lookahead=settings["lookahead"], seed=seed,
                            max_ticks=settings["max_ticks"])
    for _ in episode.run():
        pass
    return {"agent": agent, "seed": seed, **episode.measures()}


def _with_p(world: Any, p: float) -> Any:
    """A shallow copy of ``world`` whose positive each-tick events have probability ``p``."""
    events = world.events_model
    each_tick = tuple(dataclasses.replace(e, probability=p) if e.positive else e
                      for e in events.each_tick)
    out = copy.copy(world)
    out.events_model = dataclasses.replace(events, each_tick=each_tick)
    return out


@lru_cache(maxsize=4)
def _load(paths: tuple[str | None, ...], sha256: tuple[tuple[str, str], ...]) -> Any:
    """The compiled world of ``paths``, once per process, refusing files that changed."""
    from rhtn.hddl.world import load_world

    for name, digest in sha256:
        path = paths[FILES.index(name)]
        if path is not None and _sha256(path) != digest:
            raise ConfigError(f"{path} changed since the sweep began (its {name} file); "
                              f"sweep again into another --out directory")
    domain, problem, directives, events = paths
    assert domain is not None and problem is not None
    return load_world(domain, problem, directives, events)


def _sha256(path: str) -> str:
    """The sha256 of a file's bytes; HDDLError naming it when it cannot be read."""
    from rhtn.errors import HDDLError

    try:
        return hashlib.sha256(Path(path).read_bytes()).hexdigest()
    except OSError as err:
        raise HDDLError(f"cannot read the file: {err.strerror or err}", path) from None

