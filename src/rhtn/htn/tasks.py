"""Tasks: tuples ``("name", *args)``, and the one function that checks and prints them."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from rhtn.errors import DomainError

Task = tuple[Any, ...]
"""A task or a ground action: a tuple whose first item is the task's name."""

TaskFormatter = Callable[[Task], str]


def is_task(obj: object) -> bool:
    """True when ``obj`` is a tuple whose first item is a string name."""
    return type(obj) is tuple and len(obj) > 0 and type(obj[0]) is str


def check_task(obj: object, where: str) -> Task:
    """Return ``obj`` if it is a task, else raise :class:`DomainError` naming ``where``.

    >>> check_task(("up", 3), "the initial task list")
    ('up', 3)
    """
    if not is_task(obj):
        raise DomainError(
            f"{where} holds {obj!r}, which is not a task: a task is a tuple whose first item is "
            f"its name as a string, e.g. ('reach', 3, (5, 7))"
        )
    return obj  # type: ignore[return-value]


def format_task(task: Task) -> str:
    """Render a task as ``name(arg, arg)``, the way the paper writes them.

    >>> format_task(("down", 3))
    'down(3)'
    """
    return f"{task[0]}({', '.join(map(str, task[1:]))})"
