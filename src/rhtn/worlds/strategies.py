"""Which repair an Adaptive variant uses, and the repair procedure a world builds from it.

A :class:`Strategy` names the repair (``greedy``: the paper's, SPEC 2; ``plan``:
:mod:`rhtn.worlds.planning`; ``wait``: :mod:`rhtn.worlds.patience`), how far the agent
looks ahead (the greedy repair projects its alternatives that far) and a patient
agent's bound. Each world builds one HTN domain per strategy
(:meth:`rhtn.worlds.GridWorld.domain_for`); the paper's agents all use the default one.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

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

#: The repairs a strategy may name.
REPAIRS: tuple[str, ...] = ("greedy", "plan", "wait")

Before = Callable[[Discrepancy, GridState], Abandon | None]


@dataclass(frozen=True, slots=True)
class Strategy:
    """A repair, the agent's lookahead, and a patient agent's bound of ticks.

    ``Strategy()`` is the paper's Adaptive: the greedy repair, one action ahead.
    """

    repair: str = "greedy"
    lookahead: int = 1
    patience: int = DEFAULT_PATIENCE

    def __post_init__(self) -> None:
        if self.repair not in REPAIRS:
            raise ConfigError(
                f"unknown repair {self.repair!r}; choose one of {', '.join(REPAIRS)}"
            )
        if type(self.lookahead) is not int or self.lookahead < 1:
            raise ConfigError(f"lookahead must be a whole number >= 1, not {self.lookahead!r}")
        if type(self.patience) is not int or self.patience < 0:
            raise ConfigError(f"patience must be a whole number >= 0, not {self.patience!r}")


def repair_procedure(
    domain: Domain,
    strategy: Strategy,
    *,
    p: float,
    hazard: str,
    before: Before | None = None,
    readings: NavigationReadings | None = None,
    memory: ReadingMemory | None = None,
) -> Callable[[Discrepancy, GridState, Sequence[Task]], Any]:
    """The repair procedure of ``strategy`` for ``domain``, for repair_state and repair_effect.

    ``p`` is the world's respawn probability (a patient agent waits only when hazards
    move), ``hazard`` the name of its hazards, ``before`` the world's own check that may
    abandon first (the reading ``abandon_covered_goal``: MONSTER's Coward). ``readings``
    and ``memory`` are SPEC 5's readings of the greedy repair and the world's memory.
    """
    kind = strategy.repair
    order = (readings or NavigationReadings()).step_order
    if kind == "wait":
        patience = strategy.patience

        def patient(discrepancy: Discrepancy, state: GridState, tasks: Sequence[Task]) -> Any:
            return wait_beside(domain, discrepancy, state, tasks, patience=patience, p=p,
                               hazard=hazard, before=before, order=order)

        return patient

    def repair(discrepancy: Discrepancy, state: GridState, tasks: Sequence[Task]) -> Any:
        if before is not None:
            verdict = before(discrepancy, state)
            if verdict is not None:
                return verdict
        if kind == "plan":
            return plan_around(domain, discrepancy, state, tasks, hazard=hazard, order=order)
        return steer_around(domain, discrepancy, state, tasks, lookahead=strategy.lookahead,
                            readings=readings, memory=memory)

    return repair
