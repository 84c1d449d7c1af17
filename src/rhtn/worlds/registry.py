"""The worlds by name: one :class:`WorldInfo` per world, and everything read from it.

Every part of rhtn that needs to know a world asks here: ``run_episode`` and
:func:`~rhtn.worlds.ascii.from_ascii` for the simulator, the CLI for its ``choices=``
and the bounds in ``rhtn run``'s table, the lab for the measures, their labels and the
figure titles, the painter for how hazards look, the environments for the observation
layers. A third-party world joins through the entry-point group ``rhtn.worlds``
(:mod:`rhtn.worlds.plugins`; ``docs/extending.md`` walks through one).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from typing import Any, Protocol, TypeVar

from rhtn.errors import ConfigError
from rhtn.htn.domain import Domain
from rhtn.worlds.config import WorldConfig, check_names
from rhtn.worlds.grid import Cell
from rhtn.worlds.monster import Monster, monster_domain
from rhtn.worlds.oreschu import Oreschu, oreschu_domain
from rhtn.worlds.plugins import Registry
from rhtn.worlds.simulator import GridWorld


@dataclass(frozen=True, slots=True)
class Measure:
    """One measure of a world, as ``rhtn run --json``, the store and the figures name it.

    Attributes:
        key: the result's key (``"goals"``).
        label: the figures' axis label; ``{bound}`` in it is replaced by the bound under
            the world's default configuration (``"goals achieved per episode (of {bound})"``).
        bound: the greatest value it can take in an episode of a configuration, for
            ``rhtn run``'s table (``"goals 4 of 5"``); None when it has none.
        score: how it scores an agent that does its job: +1 when more is better
            (goals), -1 when less is (penalty points), 0 when it is no score but a count
            of failures a careful variant never has (D-discrepancies, deaths). The
            extended report expects ``adaptive-plan`` to beat Adaptive on every score.
        short: its name in narrow table columns (default: its key).
    """

    key: str
    label: str
    bound: Callable[[Any], int] | None = None
    score: int = 0
    short: str = ""

    def __post_init__(self) -> None:
        if self.score not in (-1, 0, 1):
            raise ConfigError(f"measure {self.key}: score must be +1, -1 or 0, not {self.score!r}")

    @property
    def abbreviation(self) -> str:
        """Its name in narrow table columns: :attr:`short`, or its key."""
        return self.short or self.key

    def bound_of(self, config: Any) -> int | None:
        """The measure's bound under ``config``, or None."""
        return None if self.bound is None else self.bound(config)


def _cells_of_hazards(world: GridWorld, agent: int) -> Iterable[Cell]:
    board = world.board
    for k in range(len(board.hazards)):
        yield from board.cells_of(k)


def _own_cell(world: GridWorld, agent: int) -> Iterable[Cell]:
    return (world.state.cells[agent],)


def _other_agents(world: GridWorld, agent: int) -> Iterable[Cell]:
    return (cell for i, cell in enumerate(world.state.cells) if i != agent)


def _goal_cell(world: GridWorld, agent: int) -> Iterable[Cell]:
    target = world.state.goal_cell(agent)
    return () if target is None else (target,)


def _gold_left(world: GridWorld, agent: int) -> Iterable[Cell]:
    coins = getattr(world, "coins", ())
    return (cell for cell, left in zip(world.board.goal_cells, coins, strict=True) if left)


@dataclass(frozen=True, slots=True)
class Layer:
    """One layer of an agent's observation: the cells where its thing is.

    Attributes:
        name: the layer's name (``"red_zones"``).
        cells: ``cells(world, agent)``, the cells that hold 1 in ``agent``'s observation.
    """

    name: str
    cells: Callable[[GridWorld, int], Iterable[Cell]]


OWN = Layer("own", _own_cell)
"""The agent's own cell."""
OTHERS = Layer("others", _other_agents)
"""The other agents' cells."""
GOAL = Layer("goal", _goal_cell)
"""The agent's goal cell (none while it has no goal)."""
HAZARDS = Layer("hazards", _cells_of_hazards)
"""Every hazard's cells."""


class _Keyed(Protocol):
    @property
    def key(self) -> str: ...


KeyedT = TypeVar("KeyedT", bound=_Keyed)


def measure_named(world: str, measures: Iterable[KeyedT], key: str) -> KeyedT:
    """The measure called ``key`` among ``world``'s; ConfigError naming its measures otherwise.

    Shared by :meth:`WorldInfo.measure` and the worlds that are not grid worlds (the lab's
    HDDL world), so that every world answers an unknown measure in the same words.
    """
    measures = tuple(measures)
    for measure in measures:
        if measure.key == key:
            return measure
    raise ConfigError(
        f"world {world} has no measure {key!r}; its measures: "
        f"{', '.join(m.key for m in measures)}"
    )


DEFAULT_X_LABEL = "respawn probability p of the {hazards} (per tick)"
"""The figures' x-axis label of a world that sets none (:attr:`WorldInfo.x_label`)."""


@dataclass(frozen=True, slots=True)
class WorldInfo:
    """Everything the rest of rhtn needs to know about one world.

    The world's name, its hazards' name (``hazard_kind``) and its configuration class
    are the simulator's own class variables, read through the properties of the same
    names, so they are written once.

    Attributes:
        simulator: the :class:`~rhtn.worlds.simulator.GridWorld` subclass.
        title: how figures, tables and captions name it (``"O-RESCHU"``).
        domain: builds a fresh copy of its HTN domain (default configuration).
        measures: its measures in the order of the figures and the report.
        goal_kind: what its goal cells are, plural (``"destinations"``).
        hazard_char: the character of a hazard's cell in the text grid.
        hazard_drawing: how pictures draw a hazard: ``"zone"`` (a square of coloured
            cells, the grid showing through) or ``"monster"`` (one solid square).
        layers: the layers of an agent's observation, in order.
        paper: True for the paper's two worlds.
        x_label: the figures' x-axis label; ``{hazards}`` in it is replaced by the hazards'
            name, plural (``"red zones"``).
    """

    simulator: type[GridWorld]
    title: str
    domain: Callable[[], Domain]
    measures: tuple[Measure, ...]
    goal_kind: str
    hazard_char: str = "#"
    hazard_drawing: str = "zone"
    layers: tuple[Layer, ...] = (OWN, OTHERS, HAZARDS, GOAL)
    paper: bool = field(default=False)
    x_label: str = DEFAULT_X_LABEL

    def __post_init__(self) -> None:
        self.config.rules()  # every setting declares its check: fail here, not mid-sweep
        if self.hazard_drawing not in HAZARD_DRAWINGS:
            raise ConfigError(
                f"world {self.name}: hazard_drawing must be one of {', '.join(HAZARD_DRAWINGS)}, "
                f"not {self.hazard_drawing!r}"
            )
        if len(self.hazard_char) != 1 or self.hazard_char in ".S*" or self.hazard_char.isdigit():
            raise ConfigError(
                f"world {self.name}: hazard_char must be one character other than a digit, "
                f"'.', 'S' or '*', not {self.hazard_char!r}"
            )

    @property
    def name(self) -> str:
        """The world's name (``"oreschu"``): its simulator's ``name``."""
        return self.simulator.name

    @property
    def hazard_kind(self) -> str:
        """What its hazards are, singular (``"red zone"``): its simulator's ``hazard_kind``."""
        return self.simulator.hazard_kind

    @property
    def config(self) -> type[WorldConfig]:
        """Its configuration class: its simulator's ``config_type``."""
        return self.simulator.config_type

    @property
    def measure_keys(self) -> tuple[str, ...]:
        """The keys of :attr:`measures`, in order."""
        return tuple(m.key for m in self.measures)

    @property
    def layer_names(self) -> tuple[str, ...]:
        """The names of :attr:`layers`, in order."""
        return tuple(layer.name for layer in self.layers)

    @property
    def x_axis(self) -> str:
        """The figures' x-axis label, :attr:`x_label` with the hazards' name in it."""
        return self.x_label.format(hazards=f"{self.hazard_kind}s")

    def measure(self, key: str) -> Measure:
        """The measure called ``key``; ConfigError naming the world's measures otherwise."""
        return measure_named(self.name, self.measures, key)

    def label(self, key: str) -> str:
        """The axis label of measure ``key``, with its bound under the default configuration."""
        measure = self.measure(key)
        return measure.label.format(bound=measure.bound_of(self.config()))


HAZARD_DRAWINGS: tuple[str, ...] = ("zone", "monster")
"""How pictures may draw a world's hazards (:attr:`WorldInfo.hazard_drawing`)."""

_DISCREPANCIES = Measure("discrepancies", "D-discrepancies per episode", short="D-disc")

ORESCHU = WorldInfo(
    simulator=Oreschu,
    title="O-RESCHU",
    domain=oreschu_domain,
    measures=(
        Measure("goals", "goals achieved per episode (of {bound})", lambda c: c.agents,
                score=+1),
        Measure("penalty", "penalty points per episode", score=-1),
        _DISCREPANCIES,
    ),
    goal_kind="destinations",
    hazard_char="#",
    hazard_drawing="zone",
    layers=(OWN, OTHERS, Layer("red_zones", _cells_of_hazards), Layer("destination", _goal_cell)),
    paper=True,
)
"""O-RESCHU (paper Sections 2 and 6)."""

MONSTER = WorldInfo(
    simulator=Monster,
    title="MONSTER",
    domain=monster_domain,
    measures=(
        Measure("goals", "goals achieved per episode (of {bound})", lambda c: c.goals,
                score=+1),
        Measure("gold", "gold collected per episode (of {bound})",
                lambda c: c.gold_cells * c.coins, score=+1),
        Measure("deaths", "NPC deaths per episode", lambda c: 1),
        _DISCREPANCIES,
    ),
    goal_kind="gold cells",
    hazard_char="M",
    hazard_drawing="monster",
    layers=(Layer("npc", _own_cell), Layer("monsters", _cells_of_hazards), GOAL,
            Layer("gold", _gold_left)),
    paper=True,
)
"""MONSTER (paper Section 6)."""

BUILTIN_WORLDS: tuple[WorldInfo, ...] = (ORESCHU, MONSTER)
"""rhtn's own worlds, in the order the report shows them."""

DEFAULT_WORLD: str = ORESCHU.name
"""The world an environment plays when none is named: O-RESCHU, the paper's first."""

PAPER_WORLDS: tuple[str, ...] = tuple(info.name for info in BUILTIN_WORLDS if info.paper)
"""The names of the paper's worlds (:attr:`WorldInfo.paper`), in the order the report
shows them; read from rhtn's own entries, so a broken plugin cannot fail the import."""

WORLDS: Registry[WorldInfo] = Registry("world", "rhtn.worlds", WorldInfo, BUILTIN_WORLDS)
"""Read-only: world name -> :class:`WorldInfo`, the paper's two first, then the plugins'."""


def world_named(name: object) -> WorldInfo:
    """The world called ``name``, or :class:`ConfigError` listing the worlds."""
    return WORLDS.named(name)


def make_config(world: str, **overrides: Any) -> Any:
    """The configuration of ``world`` with some settings changed.

    Raises :class:`ConfigError` for an unknown world, an unknown setting (naming the
    valid ones), or a value out of range.

    >>> make_config("monster", p=0.25).p
    0.25
    """
    config_type = world_named(world).config
    check_names(world, config_type, overrides)
    return config_type(**overrides)


def settings_from_text(world: str, items: list[str] | tuple[str, ...]) -> dict[str, Any]:
    """Settings from ``key=value`` strings (the CLI's ``--set``), each read as its field's type.

    >>> settings_from_text("oreschu", ["energy=50", "p=0.25"])
    {'energy': 50, 'p': 0.25}
    """
    config_type = world_named(world).config
    settings: dict[str, Any] = {}
    for item in items:
        key, sep, text = item.partition("=")
        key = key.strip()
        if not sep or not key:
            raise ConfigError(f"--set {item!r}: write a setting as key=value, e.g. energy=50")
        check_names(world, config_type, {key: None})
        kind = config_type.field_type(key)
        try:
            settings[key] = _flag(text) if kind is bool else kind(text.strip())
        except ValueError:
            what = {int: "an integer", float: "a number", bool: "true or false",
                    str: "a word"}[kind]
            raise ConfigError(f"--set {item!r}: {key} takes {what}, not {text!r}") from None
    return settings


def _flag(text: str) -> bool:
    """``true``/``false`` (also ``yes``/``no``, ``1``/``0``) as a bool; ValueError otherwise."""
    word = text.strip().lower()
    if word in ("true", "yes", "1", "on"):
        return True
    if word in ("false", "no", "0", "off"):
        return False
    raise ValueError(text)


def gap_setting(world: str, gap: object) -> dict[str, int]:
    """``{"zone_gap": gap}`` or ``{"monster_gap": gap}``: the world-neutral ``gap`` option.

    ``gap`` is the least number of free cells between two hazards (docs/worlds.md: 1). 0 lets
    hazards touch, edge to edge or corner to corner, so that an agent can be boxed in;
    hazards never overlap, whatever the gap: each cell belongs to at most one hazard
    (the occupancy grid holds one, and a directive's witness names one). Placement
    draws uniformly among the corners that keep the gap, as it does for gap 1.

    >>> gap_setting("monster", 0)
    {'monster_gap': 0}
    """
    if type(gap) is not int or gap < 0:
        raise ConfigError(
            f"gap must be a whole number >= 0 (0 lets hazards touch; they never overlap), "
            f"not {gap!r}"
        )
    *_, gap_name = world_named(world).config.layout_names()
    return {gap_name: gap}
