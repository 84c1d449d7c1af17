"""The replay page: one self-contained HTML file that plays an episode and explains it.

The page (``replay.html``, ``replay.css``, ``replay.js`` beside this module) is filled in
with the trace inlined as JSON data. Nothing is fetched: no network, no CDN; the file
opens from disk. The trace is data, never code:

- it sits in a ``<script type="application/json">`` block, which browsers never run,
  with ``<``, ``>``, ``&``, U+2028 and U+2029 written as JSON ``\\u`` escapes, so no
  string in it can close the block (``</script>``) or open a tag;
- the page reads it with ``JSON.parse`` and shows its strings with ``textContent`` only;
- a Content-Security-Policy lets only the page's own script and style (by their SHA-256)
  run, and forbids every fetch, as a second wall should the first ever crack.
"""

from __future__ import annotations

import base64
import hashlib
import json
import re
from collections.abc import Sequence
from importlib import resources
from pathlib import Path
from typing import Any

from rhtn.errors import ConfigError
from rhtn.rebel.trace import TraceError
from rhtn.viz.painter import world_look
from rhtn.viz.palette import PALETTE, goal_rgb
from rhtn.viz.records import EpisodeTrace, check_records

# JSON escapes for the characters that could end the data block or confuse an HTML
# parser, and the two line separators that old JavaScript engines reject in strings.
_ESCAPES = {
    "<": "\\u003c",
    ">": "\\u003e",
    "&": "\\u0026",
    "\u2028": "\\u2028",
    "\u2029": "\\u2029",
}
_ESCAPE_RE = re.compile("[<>&\u2028\u2029]")
_SLOT_RE = re.compile(r"\{\{([A-Z]+)\}\}")


def write_replay(records: list[dict[str, Any]], path: str | Path) -> None:
    """Write the replay page of an episode's trace ``records`` to ``path``.

    ``records`` are the trace records as dicts, as ``run_episode(..., record=True)``
    returns them under ``result["records"]`` or :func:`~rhtn.rebel.trace.read_trace`
    reads them; they are checked against docs/trace-format.md first.

    Raises :class:`~rhtn.rebel.trace.TraceError` for malformed records (naming the
    record and field) and :class:`~rhtn.errors.ConfigError` when ``path`` cannot be written.
    """
    trace = check_records(_plain(records))
    write_page(trace, path)


def write_page(trace: EpisodeTrace, path: str | Path) -> Path:
    """Write the replay page of an already checked ``trace`` to ``path``; returns the path."""
    path = Path(path)
    try:
        path.write_text(replay_html(trace), encoding="utf-8")
    except OSError as err:
        raise ConfigError(f"cannot write {path}: {err.strerror or err}") from None
    return path


def replay_html(trace: EpisodeTrace) -> str:
    """The replay page of ``trace`` as one HTML document (a string)."""
    from rhtn.version import __version__

    script = _asset("replay.js")
    style = _asset("replay.css")
    goal_colors = [
        "#{:02x}{:02x}{:02x}".format(*goal_rgb(goal.get("color"), index))
        for index, goal in enumerate(trace.episode["goals"])
    ]
    title, drawing = world_look(trace.episode)
    view = {"palette": PALETTE, "goal_colors": goal_colors, "title": title,
            "hazard_drawing": drawing}
    slots = {
        "CSP": _policy(script, style),
        "VERSION": __version__,
        "CSS": style,
        "TRACE": script_json(trace.records),
        "VIEW": script_json(view),
        "SCRIPT": script,
    }
    # One pass over the template: text put into a slot is never searched for slots again,
    # so a trace string that reads "{{SCRIPT}}" stays a string.
    return _SLOT_RE.sub(lambda m: slots[m.group(1)], _asset("replay.html"))


def script_json(value: Any) -> str:
    """``value`` as JSON that is safe inside an HTML ``<script type="application/json">``.

    >>> script_json({"name": "</script><b>"})
    '{"name": "\\\\u003c/script\\\\u003e\\\\u003cb\\\\u003e"}'
    """
    try:
        text = json.dumps(value, ensure_ascii=False, allow_nan=False)
    except ValueError as err:  # NaN or infinity: JSON.parse would refuse the whole page
        raise TraceError(f"the trace cannot be written as JSON: {err}") from None
    return _ESCAPE_RE.sub(lambda m: _ESCAPES[m.group(0)], text)


def _plain(records: Sequence[Any]) -> list[Any]:
    """The records as a trace file would hold them: tuples become lists, other objects text.

    So records handed over in memory are checked and shown exactly as if they had been
    written to a JSON Lines file and read back.
    """
    try:
        return json.loads(json.dumps(list(records), default=_jsonable))
    except ValueError as err:
        raise TraceError(f"the trace cannot be written as JSON: {err}") from None


def _jsonable(value: Any) -> Any:
    if isinstance(value, set | frozenset):
        return sorted(value, key=repr)
    return str(value)


def _policy(script: str, style: str) -> str:
    """A Content-Security-Policy that runs only this page's own script and style."""
    return (
        "default-src 'none'; "
        f"script-src '{_sha256(script)}'; "
        f"style-src '{_sha256(style)}'; "
        "img-src 'none'; connect-src 'none'; base-uri 'none'; form-action 'none'"
    )


def _sha256(text: str) -> str:
    digest = hashlib.sha256(text.encode("utf-8")).digest()
    return "sha256-" + base64.b64encode(digest).decode("ascii")


def _asset(name: str) -> str:
    return resources.files("rhtn.viz").joinpath(name).read_text(encoding="utf-8")
