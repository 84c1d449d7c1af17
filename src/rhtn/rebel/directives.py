"""Directives (the paper's set D) and the discrepancies they detect (Table 1, rows 1 and 2)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from rhtn.htn.tasks import Task

IMMEDIATE = "immediate"
"""A D-discrepancy in the current state: delta(s) is true."""

PROJECTED = "projected"
"""A D-discrepancy in the projected state: delta(a0(s)) is true."""


@dataclass(frozen=True, slots=True)
class Directive:
    """A named predicate on states that must never become true.

    ``predicate(state, agent)`` returns something falsy when ``state`` is fine for
    ``agent``, and ``True`` or a *witness* (the red zone entered, the monster met) when it
    is a D-discrepancy. ``explain(witness, projected)`` turns a violation into the phrase
    a decision's sentence uses ("it would enter red zone 7"); without it the directive's
    name and description are used.

    ``hard`` directives may never be broken; a *soft* one (``hard=False``) may be, when
    every alternative breaks some directive (see :mod:`rhtn.rebel.conflicts`).
    ``priority`` orders checks (higher first) and weighs conflicts: breaking a soft
    directive of lower priority is preferred.
    """

    name: str
    predicate: Callable[[Any, Any], Any]
    description: str = ""
    priority: int = 0
    explain: Callable[[Any, bool], str] | None = None
    hard: bool = True

    @property
    def label(self) -> str:
        """``"hard avoid-red (priority 2)"``: how conflict explanations name it."""
        return f"{'hard' if self.hard else 'soft'} {self.name} (priority {self.priority})"

    def violation(self, witness: Any, projected: bool) -> str:
        """The phrase that says how this directive is violated, for explanations."""
        if self.explain is not None:
            return self.explain(witness, projected)
        what = f"{self.name} ({self.description})" if self.description else self.name
        detail = "" if witness is True else f" at {witness}"
        return f"it would violate {what}{detail}" if projected else f"it violates {what}{detail}"


@dataclass(frozen=True, slots=True)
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

    @property
    def projected(self) -> bool:
        """True for a projected D-discrepancy, False for an immediate one."""
        return self.kind == PROJECTED

    def violation(self) -> str:
        """The phrase for this violation: ``"it would enter red zone 7"``."""
        return self.directive.violation(self.witness, self.projected)


def first_violation(
    directives: list[Directive], state: Any, agent: Any, skip: frozenset[str] = frozenset()
) -> tuple[Directive, Any] | None:
    """The first directive violated in ``state`` for ``agent`` and its witness, or None.

    Directives named in ``skip`` (overridden ones) are not checked.
    """
    for directive in directives:
        if directive.name in skip:
            continue
        witness = directive.predicate(state, agent)
        if witness:
            return directive, witness
    return None
