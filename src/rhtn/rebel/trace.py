"""JSON Lines traces: one record a line, decisions and whatever else a world adds.

A trace line is a JSON object with a ``"type"`` key; decisions are written with
``"type": "decision"`` (see :meth:`rhtn.rebel.decision.Decision.to_dict`). Worlds add
their own records (``"episode"``, ``"tick"``) to the same file. Every trace starts with
an ``"episode"`` header record: a world writes its own, and :class:`TraceWriter` writes a
plain one (:func:`header_record`) when the first record it is given is anything else, so
``rhtn explain`` reads a trace of any domain.
"""

from __future__ import annotations

import json
from collections.abc import Iterator
from pathlib import Path
from typing import IO, Any

from rhtn.errors import RhtnError
from rhtn.htn.tasks import TaskFormatter, format_task
from rhtn.rebel.decision import Decision


class TraceError(RhtnError, ValueError):
    """A trace file that cannot be read: names the file, the line and what is wrong."""


TRACE_VERSION = 1
"""The version of the trace format (``docs/trace-format.md``) the header records carry."""


def header_record(domain: str | None = None, agent: str | None = None) -> dict[str, Any]:
    """The plain ``episode`` header a trace of a domain of one's own starts with.

    >>> header_record("corridor", "adaptive")
    {'type': 'episode', 'version': 1, 'domain': 'corridor', 'agent': 'adaptive'}
    """
    record: dict[str, Any] = {"type": "episode", "version": TRACE_VERSION}
    if domain is not None:
        record["domain"] = domain
    if agent is not None:
        record["agent"] = agent
    return record


class TraceWriter:
    """Write decisions (and other records) to a JSON Lines file, one object a line.

    Use as a context manager; lines are flushed on close, so a reader sees whole lines.
    The first line is always an ``episode`` header: when the first record written is not
    one, the writer writes :func:`header_record` of ``domain`` and ``agent`` before it.

    >>> import io
    >>> out = io.StringIO()
    >>> w = TraceWriter(out, domain="corridor")
    >>> w.write_record({"type": "note", "text": "hello"})
    >>> print(out.getvalue(), end="")
    {"type": "episode", "version": 1, "domain": "corridor"}
    {"type": "note", "text": "hello"}
    """

    def __init__(
        self,
        target: str | Path | IO[str],
        fmt: TaskFormatter = format_task,
        *,
        domain: str | None = None,
        agent: str | None = None,
    ) -> None:
        if isinstance(target, str | Path):
            self._file: IO[str] = open(target, "w", encoding="utf-8")  # noqa: SIM115
            self._owned = True
        else:
            self._file = target
            self._owned = False
        self.fmt = fmt
        self.domain = domain
        self.agent = agent
        self._headed = False

    def write(self, decision: Decision) -> None:
        """Append one decision."""
        self.write_record(decision.to_dict(self.fmt))

    def write_record(self, record: dict[str, Any]) -> None:
        """Append one JSON object (it must have a ``"type"``), after the header if it is due."""
        if not self._headed:
            self._headed = True
            if record.get("type") != "episode":
                self._write(header_record(self.domain, self.agent))
        self._write(record)

    def _write(self, record: dict[str, Any]) -> None:
        self._file.write(json.dumps(record, default=_jsonable) + "\n")

    def close(self) -> None:
        """Flush, and close the file if this writer opened it."""
        self._file.flush()
        if self._owned:
            self._file.close()

    def __enter__(self) -> TraceWriter:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def read_trace(path: str | Path) -> list[dict[str, Any]]:
    """Read a JSON Lines trace; raise :class:`TraceError` naming the line that is wrong."""
    return list(iter_trace(path))


def iter_trace(path: str | Path) -> Iterator[dict[str, Any]]:
    """Yield the records of a JSON Lines trace one by one (blank lines are skipped)."""
    for _, record in iter_numbered(path):
        yield record


def iter_numbered(path: str | Path) -> Iterator[tuple[int, dict[str, Any]]]:
    """Yield ``(line number, record)`` for every record of a JSON Lines trace.

    Raises :class:`TraceError` naming the file and the line for anything that is not a
    JSON object with a string ``"type"``, and for a file that is not UTF-8 text.
    """
    path = Path(path)
    try:
        handle = path.open("rb")  # bytes, so a bad encoding is pinned to its line
    except OSError as err:
        raise TraceError(f"cannot read trace {path}: {err.strerror}") from None
    with handle:
        for number, raw in enumerate(handle, 1):
            try:
                line = raw.decode("utf-8")
            except UnicodeDecodeError as err:
                raise TraceError(
                    f"{path}, line {number}: not UTF-8 text ({err.reason})"
                ) from None
            if line.strip():
                yield number, _parse_line(path, number, line)


def _parse_line(path: Path, number: int, line: str) -> dict[str, Any]:
    try:
        record = json.loads(line)
    except json.JSONDecodeError as err:
        raise TraceError(
            # Some of json's messages end in "at" ("Unterminated string starting at").
            f"{path}, line {number}: not valid JSON ({err.msg.removesuffix(' at')} at column "
            f"{err.colno})"
        ) from None
    except RecursionError:
        raise TraceError(f"{path}, line {number}: nested too deeply to read") from None
    if not isinstance(record, dict) or not isinstance(record.get("type"), str):
        raise TraceError(
            f"{path}, line {number}: a trace record is a JSON object with a string "
            f"'type' field"
        )
    return record


def _jsonable(value: Any) -> Any:
    if isinstance(value, set | frozenset):
        return sorted(value)
    return str(value)
