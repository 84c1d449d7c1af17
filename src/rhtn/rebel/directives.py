"""The discrepancies directives detect (Table 1, rows 1 and 2), and the directives themselves.

A :class:`~rhtn.htn.directives.Directive` (the paper's set D) is part of a domain, so it
lives in :mod:`rhtn.htn`; it is imported here too, beside what the online agent finds
with it.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from typing import Any

from rhtn.htn.directives import Directive
from rhtn.htn.tasks import Task

__all__ = ["IMMEDIATE", "PROJECTED", "Directive", "Discrepancy"]

IMMEDIATE = "immediate"
"""A D-discrepancy in the current state: delta(s) is true."""

PROJECTED = "projected"
"""A D-discrepancy in the projected state: delta(a0(s)) is true."""


@dataclass(frozen=True, slots=True, init=False)
class Discrepancy:
    """A D-discrepancy found by RepairTasksIfNeeded before executing ``action``.

    ``kind`` is :data:`IMMEDIATE` (in the current state) or :data:`PROJECTED` (in the
    state ``action`` would lead to); ``witness`` is what the directive's predicate returned.
    With lookahead (``Agent(lookahead=n)``), ``depth`` is how many actions ahead the
    violation lies (1: right after ``action``) and ``trigger`` the action whose result
    violates it (``action`` itself at depth 1).

    ``pending`` is the agent's task list as the decision began decomposing it (a linked
    list of cells, :func:`rhtn.htn.planner.to_cells`) and ``lookahead`` the agent's
    lookahead, so that a plan-based repair (:mod:`rhtn.rebel.plan_repair`) can backtrack
    into the decomposition itself rather than patch the decomposed list.

    ``recorded`` is False when nobody keeps what the agent makes of this D-discrepancy
    (:meth:`rhtn.rebel.Agent.decide_action`, a sweep's episodes: no event, no sentence): a
    repair may then leave the ``note`` of its answer empty instead of writing it. What
    it answers must not depend on it; a repair that ignores it is always right.
    """

    kind: str
    directive: Directive
    witness: Any
    agent: Any
    action: Task
    depth: int = 1
    trigger: Task | None = None
    pending: Any = field(default=None, compare=False, repr=False)
    lookahead: int = 1
    recorded: bool = field(default=True, compare=False, repr=False)

    def __init__(
        self,
        kind: str,
        directive: Directive,
        witness: Any,
        agent: Any,
        action: Task,
        depth: int = 1,
        trigger: Task | None = None,
        pending: Any = None,
        lookahead: int = 1,
        recorded: bool = True,
    ) -> None:
        # The fields' own order and defaults. One is made for every D-discrepancy met:
        # stored through the slots' descriptors, twice as fast as through
        # object.__setattr__, which a frozen dataclass's generated __init__ uses.
        _KIND(self, kind)
        _DIRECTIVE(self, directive)
        _WITNESS(self, witness)
        _AGENT(self, agent)
        _ACTION(self, action)
        _DEPTH(self, depth)
        _TRIGGER(self, trigger)
        _PENDING(self, pending)
        _LOOKAHEAD(self, lookahead)
        _RECORDED(self, recorded)

    @property
    def projected(self) -> bool:
        """True for a projected D-discrepancy, False for an immediate one."""
        return self.kind == PROJECTED

    def violation(self) -> str:
        """The phrase for this violation: ``"it would enter red zone 7"``."""
        return self.directive.violation(self.witness, self.projected)


(_KIND, _DIRECTIVE, _WITNESS, _AGENT, _ACTION, _DEPTH, _TRIGGER, _PENDING, _LOOKAHEAD,
 _RECORDED) = (getattr(Discrepancy, f.name).__set__ for f in fields(Discrepancy))
