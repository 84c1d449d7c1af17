"""Directive conflicts: choosing among alternatives when every one breaks some directive.

The paper's UAV that must cross a red zone to avoid a crash (Section 8): directives are
*hard* (never broken) or *soft* (broken only when there is no better way), each with a
priority. A repair procedure lists its candidate actions with the directives each would
break and a score (lower is better, e.g. the distance to the goal), and
:func:`least_violating` picks:

1. the best-scored candidate that breaks nothing, if any;
2. otherwise, among the candidates that break only soft directives, the one whose most
   important broken directive has the lowest priority (then fewer broken, then score);
3. otherwise nothing: only hard violations remain, and the agent must stop.

Ties keep the candidates' order, so a repair's own tie-break order stands.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from rhtn.htn.tasks import Task, TaskFormatter, format_task
from rhtn.rebel.directives import Directive


@dataclass(frozen=True, slots=True)
class Candidate:
    """An alternative action, the directives it would break, and its score (lower wins)."""

    action: Task
    breaks: tuple[Directive, ...]
    score: float


@dataclass(frozen=True, slots=True)
class Choice:
    """The candidate chosen, and the sentence that justifies it."""

    candidate: Candidate
    justification: str


def least_violating(
    candidates: Sequence[Candidate], fmt: TaskFormatter = format_task
) -> Choice | None:
    """Pick the candidate to take, or None when every candidate breaks a hard directive."""
    clean = [c for c in candidates if not c.breaks]
    if clean:
        best = min(clean, key=lambda c: c.score)
        return Choice(best, "")
    soft = [c for c in candidates if not any(d.hard for d in c.breaks)]
    if not soft:
        return None
    best = min(soft, key=lambda c: (max(d.priority for d in c.breaks), len(c.breaks), c.score))
    broken = ", ".join(d.label for d in best.breaks)
    spared = sorted({d.name for c in candidates for d in c.breaks} - {d.name for d in best.breaks})
    why = f"every alternative breaks a directive; {fmt(best.action)} breaks only {broken}"
    if spared:
        why += f" and spares {', '.join(spared)}"
    return Choice(best, why)


def hard_blockers(candidates: Sequence[Candidate]) -> list[str]:
    """The names of the hard directives that rule out each candidate, for a stop's reason."""
    return sorted({d.name for c in candidates for d in c.breaks if d.hard})


def breaks_of(directives: Sequence[Directive], state: Any, agent: Any) -> tuple[Directive, ...]:
    """Every directive that ``state`` violates for ``agent``, in check order."""
    return tuple(d for d in directives if d.predicate(state, agent))
