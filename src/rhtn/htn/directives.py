"""Directives: the paper's set D, named predicates on states that must never become true.

A directive belongs to a domain (:meth:`rhtn.htn.domain.Domain.directive`) and depends on
nothing but states, so it lives here, beside tasks and domains; the online agent that
checks directives and the discrepancies it finds are :mod:`rhtn.rebel`'s.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any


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
