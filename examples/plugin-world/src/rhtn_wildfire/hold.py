"""``adaptive-hold``'s repair: hold position while the next step is blocked.

A repair strategy is what :mod:`rhtn.worlds.strategies` builds a world's repair
procedure from; this one answers a projected D-discrepancy by staying where the UAV is
(``stay`` replaces the blocked step, the rest of the task list is kept), and an immediate
one, which it cannot answer by staying, by abandoning.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

from rhtn.htn.tasks import Task
from rhtn.rebel.directives import IMMEDIATE, Discrepancy
from rhtn.rebel.repairs import Abandon, Repair, replace_first
from rhtn.worlds.grid import GridState
from rhtn.worlds.strategies import RepairContext, RepairProcedure


@dataclass(frozen=True, slots=True)
class HoldRepair:
    """Stay put instead of taking a step the directives refuse."""

    name: str = field(default="hold", init=False)
    waits: bool = field(default=True, init=False)  # the domain gets the ``stay`` action

    def procedure(self, context: RepairContext) -> RepairProcedure:
        """The repair procedure: ``stay`` in place of the blocked step."""
        hazard = context.hazard

        def hold(discrepancy: Discrepancy, state: GridState, tasks: Sequence[Task]) -> Any:
            if discrepancy.kind == IMMEDIATE:
                return Abandon(f"it is inside a {hazard} already")
            stay = ("stay", discrepancy.agent)
            if tasks and tasks[0] == stay:
                return Abandon(f"staying would not keep it out of the {hazard}")
            return Repair(replace_first(tasks, stay), replacement=stay,
                          note=f"holding while the {hazard} blocks its way")

        return hold

    def options(self) -> dict[str, Any]:
        """None: holding has no settings of its own."""
        return {}
