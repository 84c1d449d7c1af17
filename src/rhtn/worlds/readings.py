"""The readings the paper leaves open (docs/worlds.md), as named world parameters.

Each reading is a setting of :class:`~rhtn.worlds.config.OreschuConfig` and/or
:class:`~rhtn.worlds.config.MonsterConfig`; its default is semantics version 2's value. This
module holds what the worlds, the lab and the docs share about them: the values each
may take (:data:`STEP_ORDERS`, :data:`TIE_ORDERS`, ...), one :class:`Reading` record per
reading in :data:`READINGS` (its parameter name in each world, values, semantics v2 default,
semantics v1 value and what the text says), and :class:`ReadingMemory`, what the random and
history-dependent readings need to know beyond the planning state.

Random readings (``step_order=random``, ``repair_ties=random``) draw one number per
agent per tick from their own seeded stream (:mod:`rhtn.worlds.streams`), always, so the
draws line up tick by tick whatever the agents do, and turning one on leaves every other
stream as it was.

>>> [r.name for r in READINGS][:3]
['step_order', 'abandon_covered_goal', 'repair_ties']
>>> reading_named("zone_gap").parameter("monster")
'monster_gap'
"""

from __future__ import annotations

import itertools
import random
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

from rhtn.errors import ConfigError

Cell = tuple[int, int]

#: The semantics version of the worlds' code: raised whenever a rule changes what an
#: episode does under a configuration that hashes as before. It is part of every
#: configuration hash, so results of older rules are never mixed with new ones.
#: 1: semantics version 1 (vertical step first, no abandoning of a covered destination, no
#: reading parameters); 2: semantics version 2 (section 5's readings as parameters).
SEMANTICS_VERSION = 2

# -- the values of each reading ---------------------------------------------------------

LARGER = "larger"
"""Step order: reduce the larger remaining axis first, the vertical one on a tie."""
VERTICAL = "vertical"
"""Step order: reduce the vertical distance first (semantics v1)."""
HORIZONTAL = "horizontal"
"""Step order: reduce the horizontal distance first."""
ALTERNATE = "alternate"
"""Step order: alternate the axes, vertical first from cells with x + y even."""
RANDOM = "random"
"""Step order or repair ties: a fresh random choice per agent and tick."""

#: ``step_order``'s values, the default first: which of the two distances a step of
#: ``reach`` reduces when both are non-zero. Every order walks a shortest path.
STEP_ORDERS: tuple[str, ...] = (LARGER, VERTICAL, HORIZONTAL, ALTERNATE, RANDOM)

UDLR = "up-down-left-right"
"""Repair ties: the first of up, down, left, right (semantics v1 and v2)."""
LRUD = "left-right-up-down"
"""Repair ties: the first of left, right, up, down."""

#: ``repair_ties``' values: the order in which the Adaptive repair breaks ties between
#: equally close safe moves; ``random`` draws a fresh order per agent and tick.
TIE_ORDERS: tuple[str, ...] = (UDLR, LRUD, RANDOM)

MANHATTAN = "manhattan"
"""Repair distance: Manhattan distance from the move's cell to the goal (the paper's)."""
PATH = "path"
"""Repair distance: the length of a shortest path to the goal through cells free of hazards."""

#: ``repair_distance``'s values: how the Adaptive repair measures a safe move's distance.
DISTANCES: tuple[str, ...] = (MANHATTAN, PATH)

AFTER = "after"
"""Respawn timing: each tick, the hazards respawn after the agents have moved (docs/worlds.md)."""
BEFORE = "before"
"""Respawn timing: each tick, the hazards respawn before the agents move."""

#: ``respawn_timing``'s values.
RESPAWN_TIMINGS: tuple[str, ...] = (AFTER, BEFORE)

#: The four moves that change cell in each fixed tie order.
TIE_STEPS: Mapping[str, tuple[str, ...]] = MappingProxyType(
    {UDLR: ("up", "down", "left", "right"), LRUD: ("left", "right", "up", "down")}
)

#: Every order of the four moves, for ``repair_ties=random`` (a draw picks one).
_PERMUTATIONS: tuple[tuple[str, ...], ...] = tuple(
    itertools.permutations(("up", "down", "left", "right"))
)


def tie_order(ties: str, draw: float) -> tuple[str, ...]:
    """The four moves in the order ``ties`` breaks ties; ``draw`` in [0, 1) picks a random one.

    >>> tie_order(LRUD, 0.0), tie_order(RANDOM, 0.99)
    (('left', 'right', 'up', 'down'), ('right', 'left', 'down', 'up'))
    """
    fixed = TIE_STEPS.get(ties)
    if fixed is not None:
        return fixed
    return _PERMUTATIONS[int(draw * len(_PERMUTATIONS))]


def vertical_first(order: str, cell: Cell, dx: int, dy: int, draw: float) -> bool:
    """Whether a step from ``cell`` with both distances ``dx``, ``dy`` non-zero goes vertically.

    ``larger``: the larger of ``|dx|`` and ``|dy|`` (vertical on a tie); ``alternate``:
    vertically from cells whose ``x + y`` is even, so that consecutive steps alternate;
    ``random``: vertically when ``draw < 0.5``.
    """
    if order == LARGER:
        return abs(dy) >= abs(dx)
    if order == VERTICAL:
        return True
    if order == HORIZONTAL:
        return False
    if order == ALTERNATE:
        return (cell[0] + cell[1]) % 2 == 0
    return draw < 0.5


# -- the registry of readings -------------------------------------------------------------


@dataclass(frozen=True)
class Reading:
    """One open reading of docs/worlds.md.

    Attributes:
        name: the reading's name, which is its O-RESCHU parameter where it has one.
        label: a few words for tables.
        values: every value, semantics v2's default first.
        v1: the value semantics version 1 (the first implementation) used, per world.
        text: what the paper says about it.
        help: what the parameter does, for ``--help``, ``rhtn ablate --list`` and the docs.
        worlds: the parameter's name in each world where the reading applies.
    """

    name: str
    label: str
    values: tuple[Any, ...]
    v1: Mapping[str, Any]
    text: str
    help: str
    worlds: Mapping[str, str] = field(default_factory=dict)

    @property
    def default(self) -> Any:
        """Semantics version 2's value."""
        return self.values[0]

    def parameter(self, world: str) -> str | None:
        """This reading's setting in ``world``, or None when it does not apply there."""
        return self.worlds.get(world)


def _both(name: str, monster: str | None = None) -> Mapping[str, str]:
    return MappingProxyType({"oreschu": name, "monster": monster or name})


def _only(world: str, name: str) -> Mapping[str, str]:
    return MappingProxyType({world: name})


READINGS: tuple[Reading, ...] = (
    Reading(
        "step_order", "step order", STEP_ORDERS,
        MappingProxyType({"oreschu": VERTICAL, "monster": VERTICAL}),
        '"each agent to follow a shortest path": any monotone path',
        "which distance a step of reach reduces when both the horizontal and the "
        "vertical one are non-zero: larger (the larger remaining one, vertical on a tie: "
        "the grid's straight line), vertical, horizontal, alternate (vertical from cells "
        "with x + y even, else horizontal) or random (a fresh coin per agent and tick)",
        _both("step_order"),
    ),
    Reading(
        "abandon_covered_goal", "covered destination abandoned", (True, False),
        MappingProxyType({"oreschu": False, "monster": True}),
        '"preventing such agents from reaching them (i.e., to not violate D)"',
        "true: when a repair is needed and the agent's goal cell lies under a hazard "
        "(a red zone; in MONSTER a monster: the Coward), the Adaptive agent abandons "
        "that goal; false: it repairs as usual and waits near the covered goal",
        _both("abandon_covered_goal"),
    ),
    Reading(
        "repair_ties", "repair ties", TIE_ORDERS,
        MappingProxyType({"oreschu": UDLR, "monster": UDLR}),
        "silent",
        "the order in which the Adaptive repair breaks ties between equally close safe "
        "moves: up-down-left-right, left-right-up-down, or random (a fresh order per "
        "agent and tick)",
        _both("repair_ties"),
    ),
    Reading(
        "repair_stay", "stay in A(s)", (False, True),
        MappingProxyType({"oreschu": False, "monster": False}),
        "the example lists A(s) = {up, left, right}: no stay",
        "true: the Adaptive repair's alternatives A(s) include stay (waiting where it "
        "is, at the current distance), so an agent with no safe move that gets closer "
        "waits instead of stepping aside; false: only the four moves",
        _both("repair_stay"),
    ),
    Reading(
        "repair_no_reversal", "no immediate reversal", (False, True),
        MappingProxyType({"oreschu": False, "monster": False}),
        '"may not be permitted to retrace its steps" is future work',
        "true: the Adaptive repair never chooses the move back onto the cell the agent "
        "has just come from (with no other safe move it stops); false: it may",
        _both("repair_no_reversal"),
    ),
    Reading(
        "repair_distance", "repair distance", DISTANCES,
        MappingProxyType({"oreschu": MANHATTAN, "monster": MANHATTAN}),
        '"in this case we use Manhattan distance"',
        "how the Adaptive repair measures how close a safe move leaves the agent to "
        "its goal: manhattan, or path (the length of a shortest path through cells "
        "free of hazards, as they stand; no such path counts as farther than any)",
        _both("repair_distance"),
    ),
    Reading(
        "respawn_timing", "respawn timing", RESPAWN_TIMINGS,
        MappingProxyType({"oreschu": AFTER, "monster": AFTER}),
        "silent",
        "when in a tick the hazards respawn: after the agents have moved, or before "
        "they move (so the first respawn comes before the first move)",
        _both("respawn_timing"),
    ),
    Reading(
        "zones_avoid_destinations", "hazards avoid goal cells", (False, True),
        MappingProxyType({"oreschu": False, "monster": False}),
        '"they may spawn on top of destination locations"',
        "true: hazards are never placed or respawned over a goal cell (a destination, "
        "a gold cell); false: they may cover one",
        _both("zones_avoid_destinations", "monsters_avoid_gold"),
    ),
    Reading(
        "zone_gap", "hazard gap", (1, 0),
        MappingProxyType({"oreschu": 1, "monster": 1}),
        '"such that there is a gap between them"',
        "the least number of free cells between two hazards, diagonally too: 1, or 0 "
        "(they may touch, never overlap)",
        _both("zone_gap", "monster_gap"),
    ),
    Reading(
        "shared_destinations", "shared destinations", (False, True),
        MappingProxyType({"oreschu": False}),
        '"never assigns two or more agents to the same location"',
        "true: the user draws each agent's destination independently, so two agents "
        "may share one; false: each agent gets a different one",
        _only("oreschu", "shared_destinations"),
    ),
    Reading(
        "separate_starts", "separate start cells", (False, True),
        MappingProxyType({"oreschu": False}),
        '"all agents begin at the same location"',
        "true: each agent starts on its own random cell (distinct, none a destination); "
        "false: all start on one random start cell",
        _only("oreschu", "separate_starts"),
    ),
    Reading(
        "fight_before_gold", "fight before gold", (True, False),
        MappingProxyType({"monster": True}),
        "silent",
        "true: stepping onto a monster on a gold cell, the NPC fights first and takes "
        "the gold (and reaches its goal) only if it survives; false: it takes the gold "
        "and reaches its goal first, then fights",
        _only("monster", "fight_before_gold"),
    ),
    Reading(
        "reassign_abandoned_gold", "abandoned gold reassigned", (False, True),
        MappingProxyType({"monster": False}),
        "silent",
        "true: the user's next gold cell may be one the NPC abandoned before (any cell "
        "still holding gold); false: never a gold cell assigned before",
        _only("monster", "reassign_abandoned_gold"),
    ),
)
"""Every reading of docs/worlds.md, in its table's order."""

_BY_NAME: Mapping[str, Reading] = MappingProxyType({r.name: r for r in READINGS})


def reading_named(name: str) -> Reading:
    """The reading called ``name`` (its O-RESCHU name), or :class:`ConfigError` listing them."""
    reading = _BY_NAME.get(name)
    if reading is None:
        raise ConfigError(f"unknown reading {name!r}; choose one of {', '.join(_BY_NAME)}")
    return reading


def world_readings(world: str) -> dict[str, Reading]:
    """``world``'s parameter name -> the reading it sets, for the readings that apply there."""
    return {r.worlds[world]: r for r in READINGS if world in r.worlds}


def v1_settings(world: str) -> dict[str, Any]:
    """The settings of semantics version 1 in ``world``: every reading at the value v1 used."""
    return {r.worlds[world]: r.v1[world] for r in READINGS if world in r.worlds}


# -- what random and history-dependent readings remember ----------------------------------


class ReadingMemory:
    """Per agent: this tick's random draws and the cell it last came from.

    A world owns one and hands it to the domains it builds; the simulator refreshes it
    (:meth:`start`, :meth:`new_tick`, :meth:`moved`). A domain built without a world
    gets an empty memory: draws of 0 and no cell come from.

    Attributes:
        order_draws: each agent's draw in [0, 1) for ``step_order=random`` this tick.
        tie_draws: each agent's draw for ``repair_ties=random`` this tick.
        came_from: each agent's cell before its last move, or None.
    """

    __slots__ = ("came_from", "order_draws", "tie_draws")

    def __init__(self) -> None:
        self.order_draws: list[float] = []
        self.tie_draws: list[float] = []
        self.came_from: list[Cell | None] = []

    def start(self, agents: int) -> None:
        """Forget the last episode: no draws yet, no agent has come from anywhere."""
        self.order_draws = [0.0] * agents
        self.tie_draws = [0.0] * agents
        self.came_from = [None] * agents

    def new_tick(self, order: random.Random | None, ties: random.Random | None) -> None:
        """Draw every agent's numbers for the coming tick from the streams given (None: keep 0)."""
        n = len(self.came_from)
        if order is not None:
            draw = order.random
            self.order_draws = [draw() for _ in range(n)]
        if ties is not None:
            draw = ties.random
            self.tie_draws = [draw() for _ in range(n)]

    def moved(self, agent: int, old: Cell) -> None:
        """Record that ``agent`` has just left ``old``."""
        self.came_from[agent] = old

    def order_draw(self, agent: int) -> float:
        """``agent``'s step-order draw this tick (0 when none was drawn)."""
        return self.order_draws[agent] if agent < len(self.order_draws) else 0.0

    def tie_draw(self, agent: int) -> float:
        """``agent``'s tie-order draw this tick (0 when none was drawn)."""
        return self.tie_draws[agent] if agent < len(self.tie_draws) else 0.0

    def last_cell(self, agent: int) -> Cell | None:
        """The cell ``agent`` came from with its last move, or None."""
        return self.came_from[agent] if agent < len(self.came_from) else None


@dataclass(frozen=True, slots=True)
class NavigationReadings:
    """The readings the shared navigation domain and its greedy repair follow.

    ``NavigationReadings()`` is semantics version 2's; :meth:`of` reads them off a world's
    configuration (both worlds have these five settings).
    """

    step_order: str = LARGER
    repair_ties: str = UDLR
    repair_stay: bool = False
    repair_no_reversal: bool = False
    repair_distance: str = MANHATTAN

    @classmethod
    def of(cls, config: Any) -> NavigationReadings:
        """The navigation readings of a world configuration."""
        return cls(
            config.step_order,
            config.repair_ties,
            config.repair_stay,
            config.repair_no_reversal,
            config.repair_distance,
        )
