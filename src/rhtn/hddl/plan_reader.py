"""Read a plan in the IPC 2020 HTN plan format, keeping every line number for messages.

The format (the IPC 2020 hierarchical track's, checked by pandaPIparser's verifier)::

    any planner output before the plan is ignored
    ==>
    0 drive truck-0 loc-2 loc-1
    1 pick-up truck-0 loc-1 package-0
    root 3
    2 get-to truck-0 loc-1 -> m-drive-to 0
    3 deliver package-0 loc-1 -> m-deliver 2 1
    <==

After ``==>`` come the primitive actions in the order they run, one a line: an id (a
non-negative integer), the action's name and its arguments. The line ``root`` lists the
ids of the initial task network's tasks. Each following line is one decomposition: the
id of a compound task, its name and arguments, ``->``, the method's name and the ids of
the method's subtasks in the method's order. ``<==`` ends the plan; what follows it is
ignored. Blank lines and lines starting with ``;`` are skipped. Names are read in lower
case, as HDDL's are case-insensitive.

This module only reads the text: whether the plan is a solution is
:mod:`rhtn.hddl.verify`'s question. A text that does not follow the format raises one
:class:`PlanFormatError` naming the file, the line and what was expected.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from rhtn.errors import RhtnError

PLAN_START = "==>"
PLAN_END = "<=="
ROOT = "root"
ARROW = "->"
COMMENT = ";"


class PlanFormatError(RhtnError):
    """A plan text that does not follow the IPC 2020 plan format.

    Attributes:
        source: the file name (or ``"<plan>"`` for a string).
        line: the 1-based line number, or ``None`` when the whole text is at fault.
        reason: what is wrong, without the location.
    """

    def __init__(self, source: str, line: int | None, reason: str) -> None:
        self.source = source
        self.line = line
        self.reason = reason
        where = source if line is None else f"{source} line {line}"
        super().__init__(f"{where}: {reason}")


@dataclass(frozen=True)
class PlanAction:
    """One primitive action line: ``id name args...``."""

    id: int
    name: str
    args: tuple[str, ...]
    line: int

    def describe(self) -> str:
        """The action as HDDL writes a ground task, e.g. ``(drive truck-0 loc-2 loc-1)``."""
        return _ground(self.name, self.args)


@dataclass(frozen=True)
class PlanDecomposition:
    """One decomposition line: ``id task args... -> method child-ids...``."""

    id: int
    task: str
    args: tuple[str, ...]
    method: str
    children: tuple[int, ...]
    line: int

    def describe(self) -> str:
        """The decomposed task as HDDL writes a ground task, e.g. ``(get-to truck-0 loc-1)``."""
        return _ground(self.task, self.args)


@dataclass(frozen=True)
class IPCPlan:
    """A plan read from the IPC 2020 format: the actions in order, the root, the tree.

    Attributes:
        actions: the primitive actions in the order they run.
        root: the ids on the ``root`` line.
        root_line: the line number of the ``root`` line.
        decompositions: the decomposition lines in the order they were written.
        source: the file name the plan was read from (for messages).
    """

    actions: tuple[PlanAction, ...]
    root: tuple[int, ...]
    root_line: int
    decompositions: tuple[PlanDecomposition, ...]
    source: str = "<plan>"

    def where(self, line: int | None) -> str:
        """``"FILE line N"`` (or just the file), the prefix of every message about this plan."""
        return self.source if line is None else f"{self.source} line {line}"


def read_plan(path: str | Path) -> IPCPlan:
    """Read the plan file at ``path``; raises :class:`PlanFormatError` when it is malformed.

    A file that cannot be read is reported the same way (``PlanFormatError`` with no line),
    so the command line has one kind of bad-input error for the plan.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as err:
        reason = err.strerror if isinstance(err, OSError) and err.strerror else str(err)
        raise PlanFormatError(str(path), None, f"cannot read the plan: {reason}") from err
    return parse_plan(text, source=str(path))


def parse_plan(text: str, source: str = "<plan>") -> IPCPlan:
    """Read a plan from ``text``; ``source`` names it in messages.

    Raises :class:`PlanFormatError` on the first line that breaks the format: no ``==>``,
    an action or decomposition line that is not ``id name args...``, a missing ``root``
    line or ``<==``, a negative or repeated id.
    """
    lines = text.splitlines()
    start = _find_start(lines, source)
    actions: list[PlanAction] = []
    decompositions: list[PlanDecomposition] = []
    root: tuple[int, ...] | None = None
    root_line = 0
    seen: dict[int, int] = {}  # id -> the line that declared it
    for number in range(start + 1, len(lines) + 1):
        words = lines[number - 1].split()
        if not words or words[0].startswith(COMMENT):
            continue
        head = words[0].lower()
        if head == PLAN_END:
            if root is None:
                raise PlanFormatError(source, number, f"'{PLAN_END}' before the '{ROOT}' line")
            if len(words) > 1:
                raise PlanFormatError(source, number, f"nothing may follow '{PLAN_END}'")
            return IPCPlan(tuple(actions), root, root_line, tuple(decompositions), source)
        if head == ROOT:
            if root is not None:
                raise PlanFormatError(
                    source, number, f"a second '{ROOT}' line (the first is line {root_line})"
                )
            root = tuple(_id(word, source, number, "a root id") for word in words[1:])
            root_line = number
            continue
        if root is None:
            action = _action(words, source, number)
            _declare(seen, action.id, source, number)
            actions.append(action)
        else:
            decomposition = _decomposition(words, source, number)
            _declare(seen, decomposition.id, source, number)
            decompositions.append(decomposition)
    if root is None:
        raise PlanFormatError(source, len(lines), f"the plan has no '{ROOT}' line")
    raise PlanFormatError(
        source, len(lines), f"the plan ends without '{PLAN_END}' (was the output cut short?)"
    )


def _find_start(lines: list[str], source: str) -> int:
    """The 1-based number of the ``==>`` line; what precedes it is the planner's chatter."""
    for number, line in enumerate(lines, start=1):
        stripped = line.strip()
        if stripped.startswith(PLAN_START):
            if stripped != PLAN_START:
                raise PlanFormatError(source, number, f"nothing may follow '{PLAN_START}'")
            return number
    raise PlanFormatError(source, None, f"no '{PLAN_START}' line starts a plan")


def _action(words: list[str], source: str, number: int) -> PlanAction:
    """An action line ``id name args...`` (before the root line)."""
    if ARROW in words:
        raise PlanFormatError(
            source, number, f"a decomposition ('{ARROW}') before the '{ROOT}' line"
        )
    if len(words) < 2:
        raise PlanFormatError(source, number, "expected 'id action-name arguments...'")
    ident = _id(words[0], source, number, "an action id")
    return PlanAction(ident, words[1].lower(), _names(words[2:]), number)


def _decomposition(words: list[str], source: str, number: int) -> PlanDecomposition:
    """A decomposition line ``id task args... -> method child-ids...`` (after the root)."""
    if words.count(ARROW) != 1:
        raise PlanFormatError(
            source, number, f"expected 'id task arguments... {ARROW} method child-ids...'"
        )
    arrow = words.index(ARROW)
    if arrow < 2:
        raise PlanFormatError(
            source, number, f"expected 'id task-name arguments...' before '{ARROW}'"
        )
    if arrow == len(words) - 1:
        raise PlanFormatError(source, number, f"expected a method name after '{ARROW}'")
    ident = _id(words[0], source, number, "a task id")
    children = tuple(_id(word, source, number, "a child id") for word in words[arrow + 2 :])
    return PlanDecomposition(
        ident, words[1].lower(), _names(words[2:arrow]), words[arrow + 1].lower(), children, number
    )


def _id(word: str, source: str, number: int, what: str) -> int:
    """A non-negative integer id, or a :class:`PlanFormatError` saying what was expected."""
    if not (word.isascii() and word.isdigit()):
        raise PlanFormatError(
            source, number, f"expected {what} (a non-negative integer), got {word!r}"
        )
    return int(word)


def _declare(seen: dict[int, int], ident: int, source: str, number: int) -> None:
    """Record that line ``number`` declares ``ident``; an id may be declared once."""
    if ident in seen:
        raise PlanFormatError(source, number, f"id {ident} is already used on line {seen[ident]}")
    seen[ident] = number


def _names(words: list[str]) -> tuple[str, ...]:
    """Object names in lower case (HDDL names are case-insensitive)."""
    return tuple(word.lower() for word in words)


def _ground(name: str, args: tuple[str, ...]) -> str:
    """``(name arg ...)``."""
    return "(" + " ".join((name, *args)) + ")"
