"""Repair strategies: which repair an Adaptive variant uses, as objects a world builds from.

A repair strategy builds the repair procedure a world's domain registers for
``repair_state`` and ``repair_effect``:

- :class:`GreedyRepair`: the paper's (docs/worlds.md), :func:`~rhtn.worlds.navigation.steer_around`;
- :class:`PlanRepair`: the first step of a shortest safe path (:mod:`rhtn.worlds.planning`);
- :class:`WaitRepair`: ``PlanRepair`` that waits beside a covered goal for at most
  ``patience`` ticks (:mod:`rhtn.worlds.patience`).

A :class:`Strategy` is a repair strategy and how far the agent looks ahead (the greedy
repair projects its alternatives that far). Each world builds one HTN domain per
strategy (:meth:`rhtn.worlds.GridWorld.domain_for`); the paper's agents all use the
default one. A repair of one's own is any object with the :class:`RepairStrategy`
methods, registered with a variant (:mod:`rhtn.worlds.variants`).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

from rhtn.errors import ConfigError
from rhtn.htn.domain import Domain
from rhtn.htn.tasks import Task
from rhtn.rebel.directives import Discrepancy
from rhtn.rebel.repairs import Abandon
from rhtn.worlds.grid import GridState
from rhtn.worlds.navigation import steer_around
from rhtn.worlds.patience import DEFAULT_PATIENCE, wait_beside
from rhtn.worlds.planning import plan_around
from rhtn.worlds.readings import NavigationReadings, ReadingMemory

Before = Callable[[Discrepancy, GridState], Abandon | None]
"""A world's own check that may abandon before the repair runs (MONSTER's Coward)."""

RepairProcedure = Callable[[Discrepancy, GridState, Sequence[Task]], Any]
"""What a domain registers with ``repair_state`` and ``repair_effect``."""


class RepairStrategy(Protocol):
    """A repair an Adaptive variant uses: hashable (one domain is built per strategy).

    A repair with settings of its own (:class:`WaitRepair`'s ``patience``) is a
    dataclass: a variant changes them with :func:`dataclasses.replace`. ``waits`` True
    gives the agent's domain the ``stay`` action.
    """

    @property
    def name(self) -> str:
        """The repair's name (``"greedy"``)."""
        ...

    @property
    def waits(self) -> bool:
        """True when the agent may ``stay``."""
        ...

    def procedure(self, context: RepairContext) -> RepairProcedure:
        """The repair procedure for ``context.domain`` (see :class:`RepairContext`)."""
        ...

    def options(self) -> dict[str, Any]:
        """The repair's own settings a trace records (``{"patience": 20}``), if any."""
        ...


@dataclass(frozen=True, slots=True)
class RepairContext:
    """What a repair strategy builds its procedure for.

    Attributes:
        domain: the world's domain the procedure is registered with.
        lookahead: how many actions ahead the agent looks.
        p: the world's respawn probability (a patient agent waits only when hazards move).
        hazard: the name of the world's hazards, for notes (``"red zone"``).
        before: the world's own check that may abandon first (MONSTER's Coward), or None.
        readings: the readings of the repair.
        memory: what the readings remember per agent (the world's), or None.
    """

    domain: Domain
    lookahead: int = 1
    p: float = 0.0
    hazard: str = "hazard"
    before: Before | None = None
    readings: NavigationReadings = field(default_factory=NavigationReadings)
    memory: ReadingMemory | None = None

    def checked(self, repair: RepairProcedure) -> RepairProcedure:
        """``repair``, after the world's own check :attr:`before` (if any) had its say."""
        before = self.before
        if before is None:
            return repair

        def checked(discrepancy: Discrepancy, state: GridState, tasks: Sequence[Task]) -> Any:
            verdict = before(discrepancy, state)
            return verdict if verdict is not None else repair(discrepancy, state, tasks)

        return checked


@dataclass(frozen=True, slots=True)
class GreedyRepair:
    """The paper's repair (docs/worlds.md): the safe move closest to the goal."""

    name: str = field(default="greedy", init=False)
    waits: bool = field(default=False, init=False)

    def procedure(self, context: RepairContext) -> RepairProcedure:
        """:func:`~rhtn.worlds.navigation.steer_around`, projecting ``lookahead`` ahead."""
        domain, lookahead = context.domain, context.lookahead
        readings, memory = context.readings, context.memory

        def greedy(discrepancy: Discrepancy, state: GridState, tasks: Sequence[Task]) -> Any:
            return steer_around(domain, discrepancy, state, tasks, lookahead=lookahead,
                                readings=readings, memory=memory)

        return context.checked(greedy)

    def options(self) -> dict[str, Any]:
        """None: the greedy repair has no settings of its own."""
        return {}


@dataclass(frozen=True, slots=True)
class PlanRepair:
    """The plan-based repair: the first step of a shortest safe path; stops when boxed in."""

    name: str = field(default="plan", init=False)
    waits: bool = field(default=False, init=False)

    def procedure(self, context: RepairContext) -> RepairProcedure:
        """:func:`~rhtn.worlds.planning.plan_around` (it looks along the whole path)."""
        domain, hazard, order = context.domain, context.hazard, context.readings.step_order

        def plan(discrepancy: Discrepancy, state: GridState, tasks: Sequence[Task]) -> Any:
            return plan_around(domain, discrepancy, state, tasks, hazard=hazard, order=order)

        return context.checked(plan)

    def options(self) -> dict[str, Any]:
        """None: the plan-based repair has no settings of its own."""
        return {}


@dataclass(frozen=True, slots=True)
class WaitRepair:
    """``PlanRepair`` that waits beside a covered goal for at most ``patience`` ticks."""

    patience: int = DEFAULT_PATIENCE
    name: str = field(default="wait", init=False)
    waits: bool = field(default=True, init=False)

    def __post_init__(self) -> None:
        if type(self.patience) is not int or self.patience < 0:
            raise ConfigError(f"patience must be a whole number >= 0, not {self.patience!r}")

    def procedure(self, context: RepairContext) -> RepairProcedure:
        """:func:`~rhtn.worlds.patience.wait_beside`, which runs ``before`` itself when it
        does not wait."""
        patience, c = self.patience, context
        order = c.readings.step_order

        def patient(discrepancy: Discrepancy, state: GridState, tasks: Sequence[Task]) -> Any:
            return wait_beside(c.domain, discrepancy, state, tasks, patience=patience, p=c.p,
                               hazard=c.hazard, before=c.before, order=order)

        return patient

    def options(self) -> dict[str, Any]:
        """``{"patience": ticks}``."""
        return {"patience": self.patience}


@dataclass(frozen=True, slots=True)
class Strategy:
    """A repair strategy and the agent's lookahead.

    ``Strategy()`` is the paper's Adaptive: the greedy repair, one action ahead.
    """

    repair: RepairStrategy = GreedyRepair()
    lookahead: int = 1

    def __post_init__(self) -> None:
        if type(self.lookahead) is not int or self.lookahead < 1:
            raise ConfigError(f"lookahead must be a whole number >= 1, not {self.lookahead!r}")

    def agent_options(self) -> dict[str, Any]:
        """What a trace records of the agent beyond its variant's name: the lookahead when
        it is not the paper's, or when the repair has settings of its own, and those."""
        own = self.repair.options()
        if self.lookahead == 1 and not own:
            return {}
        return {"lookahead": self.lookahead, **own}


def repair_procedure(
    domain: Domain,
    strategy: Strategy,
    *,
    p: float,
    hazard: str,
    before: Before | None = None,
    readings: NavigationReadings | None = None,
    memory: ReadingMemory | None = None,
) -> RepairProcedure:
    """The repair procedure of ``strategy`` for ``domain``, for repair_state and repair_effect.

    ``p`` is the world's respawn probability (a patient agent waits only when hazards
    move), ``hazard`` the name of its hazards, ``before`` the world's own check that may
    abandon first (the reading ``abandon_covered_goal``: MONSTER's Coward). ``readings``
    and ``memory`` are the readings of the greedy repair and the world's memory.
    """
    return strategy.repair.procedure(RepairContext(
        domain, strategy.lookahead, p, hazard, before, readings or NavigationReadings(), memory,
    ))
