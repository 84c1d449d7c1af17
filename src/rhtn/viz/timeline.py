"""The timeline page of an online HDDL episode: decisions in tick order, each with its why.

An HDDL world has no map to draw, so its page is a timeline: one row a tick with the
facts the events changed, the action executed, and every decision that met a
D-discrepancy as a ``<details>`` element whose body is the "why" panel (the directive
and its witness, the action refused, the alternative taken and every alternative
tried, the methods that led to the action). It is plain HTML rendered here, every
string escaped; there is no script at all, and a Content-Security-Policy allows only the
page's own style (by its SHA-256) and no fetch.
"""

from __future__ import annotations

import base64
import hashlib
from collections.abc import Sequence
from html import escape
from pathlib import Path
from typing import Any

from rhtn.errors import ConfigError
from rhtn.rebel.trace import TraceError, iter_numbered

_CSS = """
body { font: 15px/1.45 system-ui, sans-serif; margin: 1.5rem auto; max-width: 62rem;
       color: #222; padding: 0 1rem; }
h1 { font-size: 1.4rem; margin-bottom: .2rem; }
.sub { color: #555; margin-top: 0; }
table.measures td { padding: .1rem .8rem .1rem 0; }
ol.ticks { list-style: none; padding: 0; }
li.tick { border-left: 3px solid #ccc; padding: .3rem .8rem; margin: .2rem 0; }
li.tick.refused { border-left-color: #c0392b; }
li.tick.violating { background: #fdecea; }
.n { font-weight: 600; min-width: 4.5rem; display: inline-block; }
.fact { display: inline-block; background: #e8f0fe; border-radius: 3px; padding: 0 .4rem;
        margin: 0 .2rem; font-family: ui-monospace, monospace; font-size: .85rem; }
.fact.off { background: #f1f1f1; text-decoration: line-through; }
.act { font-family: ui-monospace, monospace; }
.resolved { color: #555; font-style: italic; }
details { margin: .3rem 0 .3rem 1rem; }
summary { cursor: pointer; }
dl.why { display: grid; grid-template-columns: max-content 1fr; gap: .1rem .8rem;
         margin: .4rem 0 .4rem 1rem; }
dl.why dt { color: #555; }
dl.why dd { margin: 0; }
"""


def timeline_html(records: Sequence[dict[str, Any]]) -> str:
    """The page for the records of an online HDDL trace (``rhtn act --trace``).

    Raises :class:`~rhtn.rebel.trace.TraceError` when the records are not such a trace.
    """
    if not records or records[0].get("type") != "episode" or records[0].get("world") != "hddl":
        raise TraceError("a timeline page needs an online HDDL trace: its first record is "
                         "an episode record with \"world\": \"hddl\" (rhtn act --trace)")
    episode = records[0]
    ticks: list[tuple[dict[str, Any], list[dict[str, Any]]]] = []
    measures: dict[str, Any] = {}
    for number, record in enumerate(records[1:], 2):
        kind = record.get("type")
        if kind == "tick":
            ticks.append((record, []))
        elif kind == "decision":
            if not ticks:
                raise TraceError(f"record {number}: a decision before any tick record")
            ticks[-1][1].append(record)
        elif kind == "measures":
            measures = {k: v for k, v in record.items() if k != "type"}
    css_hash = base64.b64encode(hashlib.sha256(_CSS.encode()).digest()).decode()
    csp = f"default-src 'none'; style-src 'sha256-{css_hash}'"
    title = f"{episode.get('problem', '?')}: {episode.get('agent', '?')} agent"
    sub = (f"domain {episode.get('domain', '?')}, seed {episode.get('seed', '?')}, lookahead "
           f"{episode.get('lookahead', 1)}; directives: "
           f"{', '.join(map(str, episode.get('directives', []))) or 'none'}; tasks: "
           f"{', '.join(map(str, episode.get('tasks', [])))}")
    parts = [
        "<!DOCTYPE html>", '<html lang="en"><head><meta charset="utf-8">',
        f'<meta http-equiv="Content-Security-Policy" content="{csp}">',
        f"<title>{escape(title)}</title><style>{_CSS}</style></head><body>",
        f"<h1>{escape(title)}</h1>", f'<p class="sub">{escape(sub)}</p>',
        '<table class="measures">',
        *(f"<tr><td>{escape(str(k))}</td><td>{escape(str(v))}</td></tr>"
          for k, v in measures.items()),
        '</table><ol class="ticks">',
        *(_tick(tick, decisions) for tick, decisions in ticks),
        "</ol></body></html>",
    ]
    return "\n".join(parts)


def is_timeline_trace(path: str | Path) -> bool:
    """True when the trace at ``path`` starts with an online HDDL episode's header."""
    for _, record in iter_numbered(path):
        return record.get("type") == "episode" and record.get("world") == "hddl"
    return False


def read_timeline(path: str | Path) -> list[dict[str, Any]]:
    """The records of an online HDDL trace, checked by the one trace validator.

    Raises :class:`~rhtn.rebel.trace.TraceError` naming the file, line and field that
    break the format, or the file's size when it is larger than a page may show.
    """
    from rhtn.limits import MAX_TRACE_BYTES
    from rhtn.viz.records import TraceChecker

    try:
        size = Path(path).stat().st_size
    except OSError as err:
        raise TraceError(f"cannot read trace {path}: {err.strerror}") from None
    if size > MAX_TRACE_BYTES:
        raise TraceError(f"{path} is {size / 2**20:.1f} MiB, more than the "
                         f"{MAX_TRACE_BYTES // 2**20} MiB a page may show")
    checker = TraceChecker(str(path), drawable=False)
    records = []
    for number, record in iter_numbered(path):
        checker.check(record, f"{path}, line {number}")
        records.append(record)
    checker.finish()
    return records


def write_timeline(records: Sequence[dict[str, Any]], path: str | Path) -> Path:
    """Write :func:`timeline_html` of ``records`` to ``path``; returns the path."""
    path = Path(path)
    page = timeline_html(records)
    try:
        path.write_text(page, encoding="utf-8")
    except OSError as err:
        raise ConfigError(f"cannot write the timeline page {path}: {err.strerror}") from None
    return path


def _tick(tick: dict[str, Any], decisions: list[dict[str, Any]]) -> str:
    refused = any(d.get("events") for d in decisions)
    classes = "tick" + (" refused" if refused else "") + (
        " violating" if tick.get("violating") else "")
    out = [f'<li class="{classes}"><span class="n">tick {escape(str(tick.get("tick")))}</span>']
    for fact in tick.get("changed", []):
        text = str(fact)
        off = text.startswith("(not ")
        out.append(f'<span class="fact{" off" if off else ""}">{escape(text)}</span>')
    action = tick.get("action")
    if action:
        out.append(f'<span class="act">{escape(_task(action))}</span>')
    for decision in decisions:
        if decision.get("events"):
            out.append(_why(decision))
    for task, how in tick.get("resolved", []):
        out.append(f'<div class="resolved">{escape(_task(task) if task else "?")}: '
                   f'{escape(str(how))}</div>')
    out.append("</li>")
    return "".join(out)


def _why(decision: dict[str, Any]) -> str:
    rows: list[tuple[str, str]] = []
    for event in decision["events"]:
        rows.append(("D-discrepancy", f"{event.get('kind')} on {event.get('directive')}"))
        rows.append(("witness", str(event.get("witness"))))
        rows.append(("refused", _task(event.get("action"))))
        rows.append(("response", str(event.get("response"))))
        if event.get("replacement"):
            rows.append(("alternative taken", _task(event["replacement"])))
        tried = event.get("alternatives") or []
        if tried:
            rows.append(("alternatives tried", "; ".join(_alternative(a) for a in tried)))
        if event.get("note"):
            rows.append(("why", str(event["note"])))
    chain = decision.get("chain") or []
    if chain:
        rows.append(("by way of", " > ".join(
            _task(task) + (f" [{method}]" if method else "") for task, method in chain)))
    body = "".join(f"<dt>{escape(k)}</dt><dd>{escape(v)}</dd>" for k, v in rows)
    return (f"<details><summary>{escape(str(decision.get('sentence', '')))}</summary>"
            f'<dl class="why">{body}</dl></details>')


def _task(task: Any) -> str:
    if isinstance(task, list) and task:
        return f"{task[0]}({', '.join(map(str, task[1:]))})"
    return str(task)


def _alternative(alt: Any) -> str:
    if isinstance(alt, list) and len(alt) == 2 and isinstance(alt[0], list):
        return f"{_task(alt[0])}: {alt[1]}"
    return _task(alt)
