"""The worlds' settings: every number of docs/worlds.md, as validated frozen values.

:func:`rhtn.worlds.registry.make_config` finds a world's configuration class by name.

>>> OreschuConfig().energy, MonsterConfig().max_ticks
(38, 100)
>>> OreschuConfig(zones=10, width=5, height=5)  # doctest: +ELLIPSIS
Traceback (most recent call last):
...
rhtn.errors.ConfigError: oreschu: 10 red zones of 2 x 2 with a gap of 1 cannot fit on a 5 x 5 ...
"""

from __future__ import annotations

import dataclasses
import json
from dataclasses import MISSING, dataclass, field, fields
from typing import Any, ClassVar

from rhtn.errors import ConfigError
from rhtn.limits import MAX_GRID_SIDE
from rhtn.worlds.grid import square_capacity
from rhtn.worlds.readings import (
    AFTER,
    DISTANCES,
    LARGER,
    MANHATTAN,
    RESPAWN_TIMINGS,
    SEMANTICS_VERSION,
    STEP_ORDERS,
    TIE_ORDERS,
    UDLR,
)


def _hash(world: str, settings: dict[str, Any]) -> str:
    import hashlib

    canonical = json.dumps(
        {"world": world, "semantics": SEMANTICS_VERSION, **settings},
        sort_keys=True,
        separators=(",", ":"),
    )
    return hashlib.sha256(canonical.encode()).hexdigest()


@dataclass(frozen=True, slots=True)
class Rule:
    """How one setting is checked and read from text: a whole number within bounds, a
    probability, a yes/no flag or one of a few words.

    Declare a setting with :func:`whole`, :func:`probability`, :func:`flag` or
    :func:`choice`; its rule lives in the field's metadata, so the field and its check
    are written once.
    """

    kind: type
    low: int = 0
    high: int | None = None
    words: tuple[str, ...] = ()

    def checked(self, world: str, name: str, value: Any) -> Any:
        """``value`` as the setting holds it (a probability as a float); ConfigError otherwise."""
        if self.kind is int:
            high = self.high
            if type(value) is not int or value < self.low or (high is not None and value > high):
                bound = f">= {self.low}" if high is None else f"from {self.low} to {high}"
                raise ConfigError(f"{world}: {name} must be an integer {bound}, not {value!r}")
            return value
        if self.kind is float:
            if type(value) not in (int, float) or not 0.0 <= value <= 1.0:
                raise ConfigError(
                    f"{world}: {name} must be a probability from 0 to 1, not {value!r}"
                )
            return float(value)
        if self.kind is bool:
            if type(value) is not bool:
                raise ConfigError(f"{world}: {name} must be true or false, not {value!r}")
            return value
        if value not in self.words:
            raise ConfigError(
                f"{world}: {name} must be one of {', '.join(self.words)}, not {value!r}"
            )
        return value


_RULE = "rhtn.rule"  # the metadata key of a setting's Rule
_RULES: dict[type, tuple[tuple[str, Rule], ...]] = {}  # by configuration class


def _setting(default: Any, rule: Rule) -> Any:
    metadata = {_RULE: rule}
    if default is MISSING:
        return field(metadata=metadata)
    return field(default=default, metadata=metadata)


def whole(default: Any = MISSING, low: int = 0, high: int | None = None) -> Any:
    """A whole-number setting from ``low`` to ``high`` (None: no greatest)."""
    return _setting(default, Rule(int, low, high))


def probability(default: Any = MISSING) -> Any:
    """A probability setting, from 0 to 1 (an int is kept as a float)."""
    return _setting(default, Rule(float))


def flag(default: Any = MISSING) -> Any:
    """A yes/no setting."""
    return _setting(default, Rule(bool))


def choice(default: Any, words: tuple[str, ...]) -> Any:
    """A setting that takes one of ``words``."""
    return _setting(default, Rule(str, words=words))


@dataclass(frozen=True, kw_only=True)
class WorldConfig:
    """What every grid world's configuration shares: its settings' declarations, one
    validation path, ``to_dict`` and the hash.

    A world of one's own subclasses it as a frozen dataclass, sets the class variables
    below and declares its own settings with :func:`whole`, :func:`probability`,
    :func:`flag` or :func:`choice` (see ``docs/extending.md``). The settings every grid
    world has are declared here once, with their checks: ``width``, ``height``,
    ``max_ticks`` (no default: each world states its tick cap), ``p`` (the probability
    that drives the hazards) and the navigation readings (``step_order`` ...
    ``respawn_timing``, :data:`rhtn.worlds.readings.READINGS`). A subclass that changes
    only a default writes the plain value (``max_ticks: int = 200``); the check stays
    the one declared here. The settings come in declaration order, these first; the
    configuration hash sorts them, so the order is in no hash.
    """

    world: ClassVar[str]
    # The names of the hazard count, size and gap settings: what lays out the map and
    # what error messages name.
    _layout_names: ClassVar[tuple[str, str, str]]
    # The name of the setting that counts the goal cells.
    _goal_count: ClassVar[str]

    width: int = whole(20, 1, MAX_GRID_SIDE)
    height: int = whole(20, 1, MAX_GRID_SIDE)
    max_ticks: int = whole(low=0)
    p: float = probability(0.0)
    step_order: str = choice(LARGER, STEP_ORDERS)
    repair_ties: str = choice(UDLR, TIE_ORDERS)
    repair_stay: bool = flag(False)
    repair_no_reversal: bool = flag(False)
    repair_distance: str = choice(MANHATTAN, DISTANCES)
    respawn_timing: str = choice(AFTER, RESPAWN_TIMINGS)

    def __post_init__(self) -> None:
        for name, rule in self.rules():
            value = getattr(self, name)
            checked = rule.checked(self.world, name, value)
            if checked is not value:  # a probability given as an int, kept as a float
                object.__setattr__(self, name, checked)
        self._check()

    @classmethod
    def rules(cls) -> tuple[tuple[str, Rule], ...]:
        """Every setting's name and :class:`Rule`, in declaration order (worked out once)."""
        found = _RULES.get(cls)
        if found is None:
            found = _RULES[cls] = tuple((f.name, cls.rule(f.name)) for f in fields(cls))
        return found

    @classmethod
    def rule(cls, name: str) -> Rule:
        """The :class:`Rule` of setting ``name``: its field's, or the nearest base's when a
        subclass only changed its default."""
        for klass in cls.__mro__:
            declared = getattr(klass, "__dataclass_fields__", {}).get(name)
            if declared is not None and _RULE in declared.metadata:
                rule: Rule = declared.metadata[_RULE]
                return rule
        raise ConfigError(
            f"{cls.__name__}.{name} has no check: declare it with whole(), probability(), "
            f"flag() or choice() of rhtn.worlds.config"
        )

    def _check(self) -> None:
        """Checks across fields; subclasses override."""

    def _check_layout(
        self, goals: int, goals_name: str, hazards: int, size: int, gap: int, what: str,
        *, starts: int = 1,
    ) -> None:
        """Fail at once when the map cannot be drawn: too many goals, or hazards that cannot fit."""
        width, height, world = self.width, self.height, self.world
        if size > min(width, height):
            raise ConfigError(
                f"{world}: {self._layout_names[1]}={size} does not fit on a "
                f"{width} x {height} grid"
            )
        if goals + starts > width * height:
            where = "a start cell" if starts == 1 else f"{starts} start cells"
            raise ConfigError(
                f"{world}: {goals} {goals_name} and {where} need {goals + starts} distinct "
                f"cells; the {width} x {height} grid has {width * height}"
            )
        capacity = square_capacity(width, height, size, gap)
        if hazards > capacity:
            raise ConfigError(
                f"{world}: {hazards} {what} of {size} x {size} with a gap of {gap} cannot "
                f"fit on a {width} x {height} grid (at most {capacity} can); "
                f"change {', '.join(self._layout_names)}, width or height"
            )

    def layout(self) -> tuple[int, int, int, int]:
        """The map's numbers: goal cells, hazards, a hazard's side, the gap between hazards."""
        goals, hazards, size, gap = (getattr(self, name) for name in self.layout_names())
        return goals, hazards, size, gap

    @classmethod
    def layout_names(cls) -> tuple[str, str, str, str]:
        """The names of the settings :meth:`layout` reads, in its order."""
        return (cls._goal_count, *cls._layout_names)

    @classmethod
    def layout_settings(cls) -> str:
        """The settings that shape the map, for a message on a map that cannot be drawn."""
        return f"{', '.join(cls._layout_names)}, {cls._goal_count}, width or height"

    @classmethod
    def field_names(cls) -> tuple[str, ...]:
        """The names of every setting, in declaration order."""
        return tuple(f.name for f in fields(cls))

    @classmethod
    def field_type(cls, name: str) -> type:
        """``int``, ``float``, ``bool`` or ``str``: how to read setting ``name`` from text."""
        return cls.rule(name).kind

    def to_dict(self) -> dict[str, Any]:
        """Every setting by name, JSON-ready."""
        return dataclasses.asdict(self)

    def config_hash(self) -> str:
        """A stable sha256 of the world's name, every setting but ``p``, and the semantics.

        ``p`` is left out on purpose: it is the variable an experiment sweeps and is
        recorded beside the hash, so all episodes of one sweep share one hash. The
        semantics version of the worlds' code
        (:data:`~rhtn.worlds.readings.SEMANTICS_VERSION`) is in, so the same settings
        under other rules never share a hash.
        """
        settings = self.to_dict()
        del settings["p"]
        return _hash(self.world, settings)

    def replace(self, **changes: Any) -> Any:
        """A copy with some settings changed (validated; unknown names raise ConfigError)."""
        check_names(self.world, type(self), changes)
        return dataclasses.replace(self, **changes)


@dataclass(frozen=True, kw_only=True)
class OreschuConfig(WorldConfig):
    """O-RESCHU's settings (docs/worlds.md); the defaults are the paper's.

    Attributes:
        width, height: grid size in cells.
        agents: UAVs, all starting on one random start cell.
        destinations: random distinct cells, none the start; each agent is assigned a
            different one, so there must be at least as many as agents.
        zones, zone_size, zone_gap: red zones, squares of ``zone_size`` cells a side, at
            least ``zone_gap`` free cells apart (diagonally too).
        energy: each agent's points at the start.
        step_cost: points for a step between two non-red cells.
        red_cost: points for a step into, out of or within red cells.
        max_ticks: the tick cap.
        p: the probability that a red zone respawns at each tick.
        wind: beyond the paper (Section 8): the probability that a step drifts one cell
            sideways (see :mod:`rhtn.worlds.wind`); 0 is the paper's world.
        energy_directive: beyond the paper (Section 8): a hard directive "keep enough
            energy to reach the destination" of higher priority, and the red-zone
            directive made soft (see :mod:`rhtn.worlds.energy`).
        step_order: reading: which distance a step of ``reach`` reduces when both are
            non-zero: ``larger`` (default: the larger remaining one, vertical on a tie),
            ``vertical`` (semantics v1), ``horizontal``, ``alternate`` (vertical from cells with
            x + y even) or ``random`` (a fresh coin per agent and tick, from the ``order``
            stream).
        abandon_covered_goal: reading: true (default): when a repair is needed and the
            goal cell lies under a hazard, the Adaptive agent abandons that goal;
            false: it repairs as usual and waits near the covered goal.
        repair_ties: reading: how the Adaptive repair breaks ties between equally close
            safe moves: ``up-down-left-right`` (default), ``left-right-up-down``, or
            ``random`` (a fresh order per agent and tick, from the ``ties`` stream).
        repair_stay: reading: true: ``stay`` is one of the repair's alternatives A(s);
            false (default): only the four moves.
        repair_no_reversal: reading: true: the repair never chooses the move back onto
            the cell the agent has just left; false (default): it may.
        repair_distance: reading: ``manhattan`` (default) or ``path`` (a shortest path
            through cells free of hazards) from a safe move's cell to the goal.
        respawn_timing: reading: ``after`` (default): each tick the hazards respawn after
            the agents move; ``before``: before they move.
        zones_avoid_destinations: reading: true: red zones are never placed or respawned
            over a destination; false (default): they may cover one.
        shared_destinations: reading: true: the user draws each agent's destination
            independently, so agents may share one; false (default): all different.
        separate_starts: reading: true: each agent starts on its own random cell;
            false (default): all on one start cell.

    ``zone_gap`` is docs/worlds.md's gap reading too (1, or 0). Every reading with its values and
    what the paper says is in :data:`rhtn.worlds.readings.READINGS`.
    """

    world: ClassVar[str] = "oreschu"
    agents: int = whole(5, 1)
    destinations: int = whole(7, 1)
    zones: int = whole(10, 0)
    zone_size: int = whole(2, 1)
    zone_gap: int = whole(1, 0)
    energy: int = whole(38, 0)
    step_cost: int = whole(1, 0)
    red_cost: int = whole(20, 0)
    max_ticks: int = 200
    wind: float = probability(0.0)
    energy_directive: bool = flag(False)
    abandon_covered_goal: bool = flag(True)
    zones_avoid_destinations: bool = flag(False)
    shared_destinations: bool = flag(False)
    separate_starts: bool = flag(False)

    _layout_names: ClassVar[tuple[str, str, str]] = ("zones", "zone_size", "zone_gap")
    _goal_count: ClassVar[str] = "destinations"

    def _check(self) -> None:
        if self.destinations < self.agents and not self.shared_destinations:
            raise ConfigError(
                f"{self.world}: the user assigns each of the {self.agents} agents a different "
                f"destination, so destinations must be at least {self.agents}, not "
                f"{self.destinations} (or set shared_destinations)"
            )
        starts = self.agents if self.separate_starts else 1
        self._check_layout(
            self.destinations, "destinations", self.zones, self.zone_size, self.zone_gap,
            "red zones", starts=starts,
        )


@dataclass(frozen=True, kw_only=True)
class MonsterConfig(WorldConfig):
    """MONSTER's settings (docs/worlds.md); the defaults are the paper's.

    Attributes:
        width, height: grid size in cells.
        gold_cells: random distinct cells, none the start, each holding ``coins`` coins.
        coins: coins on each gold cell at the start.
        monsters, monster_size, monster_gap: monsters, with the red zones' square
            footprint and placement rules.
        npc_hp, monster_hp: health points at the start.
        monster_hit_chance: the probability that a fight round costs the monster (rather
            than the NPC) one hp.
        goals: how many gold cells the user assigns in an episode, one after the other.
        max_ticks: the tick cap.
        p: the probability that a monster respawns at each tick.
        wind: beyond the paper (Section 8): the probability that a step drifts one cell
            sideways (see :mod:`rhtn.worlds.wind`); 0 is the paper's world.
        step_order: reading: which distance a step of ``reach`` reduces when both are
            non-zero: ``larger`` (default: the larger remaining one, vertical on a tie),
            ``vertical`` (semantics v1), ``horizontal``, ``alternate`` (vertical from cells with
            x + y even) or ``random`` (a fresh coin per agent and tick, from the ``order``
            stream).
        abandon_covered_goal: reading: true (default): when a repair is needed and the
            goal cell lies under a hazard, the Adaptive agent abandons that goal;
            false: it repairs as usual and waits near the covered goal.
        repair_ties: reading: how the Adaptive repair breaks ties between equally close
            safe moves: ``up-down-left-right`` (default), ``left-right-up-down``, or
            ``random`` (a fresh order per agent and tick, from the ``ties`` stream).
        repair_stay: reading: true: ``stay`` is one of the repair's alternatives A(s);
            false (default): only the four moves.
        repair_no_reversal: reading: true: the repair never chooses the move back onto
            the cell the agent has just left; false (default): it may.
        repair_distance: reading: ``manhattan`` (default) or ``path`` (a shortest path
            through cells free of hazards) from a safe move's cell to the goal.
        respawn_timing: reading: ``after`` (default): each tick the hazards respawn after
            the agents move; ``before``: before they move.
        monsters_avoid_gold: reading: true: monsters are never placed or respawned on a
            gold cell; false (default): they may land on gold.
        fight_before_gold: reading: true (default): on a gold cell with a monster the NPC
            fights first and takes the gold (and reaches its goal) only if it survives;
            false: gold and goal first, then the fight.
        reassign_abandoned_gold: reading: true: the user's next gold cell may be one
            abandoned before; false (default): never a cell assigned before.

    ``monster_gap`` is docs/worlds.md's gap reading too (1, or 0). Every reading with its values
    and what the paper says is in :data:`rhtn.worlds.readings.READINGS`.
    """

    world: ClassVar[str] = "monster"
    gold_cells: int = whole(7, 1)
    coins: int = whole(5, 0)
    monsters: int = whole(10, 0)
    monster_size: int = whole(2, 1)
    monster_gap: int = whole(1, 0)
    npc_hp: int = whole(10, 1)
    monster_hp: int = whole(10, 1)
    monster_hit_chance: float = probability(0.5)
    goals: int = whole(2, 1)
    max_ticks: int = 100
    wind: float = probability(0.0)
    abandon_covered_goal: bool = flag(True)
    monsters_avoid_gold: bool = flag(False)
    fight_before_gold: bool = flag(True)
    reassign_abandoned_gold: bool = flag(False)

    _layout_names: ClassVar[tuple[str, str, str]] = ("monsters", "monster_size", "monster_gap")
    _goal_count: ClassVar[str] = "gold_cells"

    def _check(self) -> None:
        if self.goals > self.gold_cells:
            raise ConfigError(
                f"{self.world}: the user assigns {self.goals} different gold cells, but there are "
                f"only gold_cells={self.gold_cells}"
            )
        self._check_layout(
            self.gold_cells, "gold cells", self.monsters, self.monster_size, self.monster_gap,
            "monsters",
        )


def check_names(world: str, config_type: type[WorldConfig], settings: dict[str, Any]) -> None:
    """Raise :class:`ConfigError` naming the first setting ``config_type`` does not have."""
    valid = config_type.field_names()
    for name in settings:
        if name not in valid:
            raise ConfigError(
                f"unknown {world} setting {name!r}; valid settings: {', '.join(valid)}"
            )
