"""What a repair procedure or a policy answers to a D-discrepancy: a repair or an abandonment."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from rhtn.errors import DomainError
from rhtn.htn.tasks import Task, check_task


@dataclass(frozen=True, slots=True)
class Repair:
    """A repaired task list, with what the repair considered, for explanations.

    Args:
        tasks: the new task list ``t'`` (Algorithm 1, line 11).
        replacement: the action put in place of the blocked one, if any.
        alternatives: the alternatives considered, as ``(action, score)`` pairs, or actions.
        note: a short phrase on why this choice, e.g. ``"9 steps from pink instead of 11"``.
    """

    tasks: tuple[Task, ...]
    replacement: Task | None = None
    alternatives: tuple[Any, ...] = ()
    note: str = ""

    def __post_init__(self) -> None:
        # Accept any sequence from user code, store a tuple so the value stays immutable.
        object.__setattr__(self, "tasks", tuple(self.tasks))
        object.__setattr__(self, "alternatives", tuple(self.alternatives))


@dataclass(frozen=True, slots=True)
class Abandon:
    """The agent gives up its task: no alternative exists, or its policy says so.

    ``note`` says why ("no safe move: boxed in", "its gold cell holds a monster").
    ``stop`` marks an agent that cannot go on at all (boxed in, only hard directives
    left), as opposed to one that gives up this task and awaits a new one.
    """

    note: str = ""
    alternatives: tuple[Any, ...] = ()
    stop: bool = False


Response = Repair | Abandon


def as_response(value: object, where: str) -> Response:
    """Normalise what a repair procedure returned: a task list, a Repair, an Abandon or None."""
    if value is None or value is False:
        return Abandon()
    if isinstance(value, Repair | Abandon):
        if isinstance(value, Repair):
            for task in value.tasks:
                check_task(task, f"the task list returned by {where}")
        return value
    if isinstance(value, list | tuple):
        tasks = tuple(check_task(t, f"the task list returned by {where}") for t in value)
        return Repair(tasks)
    raise DomainError(
        f"{where} returned {value!r}; a repair returns a list of tasks, a Repair, an Abandon, "
        f"or None when there is no alternative"
    )


def replace_first(tasks: Sequence[Task], action: Task) -> tuple[Task, ...]:
    """The task list with its first task replaced by ``action`` (the paper's O-RESCHU repair)."""
    return (action, *tasks[1:])
