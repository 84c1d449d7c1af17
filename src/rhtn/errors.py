"""Every exception rhtn raises on purpose, in one place so callers can catch them by kind."""

from __future__ import annotations


class RhtnError(Exception):
    """Base class of every error rhtn raises on purpose."""


class DomainError(RhtnError):
    """A malformed domain: a bad or undeclared task, a method or action breaking its contract."""


class BudgetExceeded(RhtnError):
    """A planning budget (``max_expansions`` or ``time_limit``) ran out inside the search loop.

    Attributes:
        budget: ``"max_expansions"`` or ``"time_limit"``.
        limit: the budget's value.
        expansions: how many task expansions the search had made when it stopped.
        elapsed: seconds spent searching.
    """

    def __init__(self, budget: str, limit: float, expansions: int, elapsed: float) -> None:
        self.budget = budget
        self.limit = limit
        self.expansions = expansions
        self.elapsed = elapsed
        super().__init__(
            f"planning budget {budget}={limit} ran out after {expansions} expansions "
            f"({elapsed:.3f} s)"
        )


class RepairLoopError(RhtnError):
    """A repair procedure kept changing the task list without ever letting an action through."""


class KeptViolationError(RhtnError):
    """A strict agent's repair kept the step that breaks a directive (projected D-discrepancy)."""


class ConfigError(RhtnError, ValueError):
    """A configuration or argument that cannot be satisfied or makes no sense."""


class HDDLError(RhtnError, ValueError):
    """An HDDL domain or problem that cannot be read: a syntax error or an undeclared name.

    The message names the file, the line (and, for a syntax error, the column) and what
    was expected or what is wrong, as ``file:line:column: message``.

    Attributes:
        filename: the file's name (``<domain>`` or ``<problem>`` for text).
        line: the 1-based line, or 0 when no place applies.
        column: the 1-based column, or 0 when only the line is known.
        reason: the message without the place.
    """

    def __init__(self, reason: str, filename: str = "", line: int = 0, column: int = 0) -> None:
        self.filename = filename
        self.line = line
        self.column = column
        self.reason = reason
        place = filename
        if line:
            place += f":{line}"
            if column:
                place += f":{column}"
        super().__init__(f"{place}: {reason}" if place else reason)


class PluginError(RhtnError):
    """A world or variant plugin (an entry point of ``rhtn.worlds`` or ``rhtn.variants``)
    that cannot be loaded, or gives something that is not a world or a variant."""
