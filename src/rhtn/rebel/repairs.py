"""What a repair procedure or a policy answers to a D-discrepancy: a repair or an abandonment."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, fields
from typing import Any

from rhtn.errors import DomainError
from rhtn.htn.tasks import Task, check_task, is_task


@dataclass(frozen=True, slots=True, init=False)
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

    def __init__(
        self,
        tasks: Sequence[Task],
        replacement: Task | None = None,
        alternatives: Sequence[Any] = (),
        note: str = "",
    ) -> None:
        # Any sequence from user code is stored as a tuple, so the value stays immutable.
        # Stored through the slots' descriptors (a repair answers many D-discrepancies):
        # twice as fast as the object.__setattr__ of a frozen dataclass's own __init__.
        _TASKS(self, tasks if type(tasks) is tuple else tuple(tasks))
        _REPLACEMENT(self, replacement)
        _ALTERNATIVES(self, alternatives if type(alternatives) is tuple else tuple(alternatives))
        _NOTE(self, note)


_TASKS, _REPLACEMENT, _ALTERNATIVES, _NOTE = (getattr(Repair, f.name).__set__
                                              for f in fields(Repair))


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


def as_response(value: object, where: str | Callable[[], str]) -> Response:
    """Normalise what a repair procedure returned: a task list, a Repair, an Abandon or None.

    ``where`` names the procedure in the error message for a value that is none of these
    (``"oreschu.repair_effect"``), or is a function giving that name: it is then called
    only when there is an error to write, since a repair answers many D-discrepancies and
    its name is read only when one goes wrong.
    """
    if value is None or value is False:
        return Abandon()
    if isinstance(value, Repair):
        for task in value.tasks:
            if not is_task(task):
                check_task(task, f"the task list returned by {_named(where)}")
        return value
    if isinstance(value, Abandon):
        return value
    if isinstance(value, list | tuple):
        for task in value:
            if not is_task(task):
                check_task(task, f"the task list returned by {_named(where)}")
        return Repair(tuple(value))
    raise DomainError(
        f"{_named(where)} returned {value!r}; a repair returns a list of tasks, a Repair, an "
        f"Abandon, or None when there is no alternative"
    )


def _named(where: str | Callable[[], str]) -> str:
    """The name ``where`` stands for (see :func:`as_response`)."""
    return where if isinstance(where, str) else where()


def replace_first(tasks: Sequence[Task], action: Task) -> tuple[Task, ...]:
    """The task list with its first task replaced by ``action`` (the paper's O-RESCHU repair)."""
    return (action, *tasks[1:])
