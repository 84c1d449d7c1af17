"""Hostile command lines and trace files for every subcommand: exit 0 or 2, never a
traceback, and nothing written when the exit status is 2.

The subcommands are read from the parser (``rhtn.cli.build_parser``), so one added to
``rhtn.cli.SUBCOMMANDS`` is covered as soon as it is registered. Each example runs
in-process in a fresh sandbox folder holding a results directory, a folder and a trace
file drawn by hypothesis: valid, truncated, mutated, nested deep or holding huge
numbers. Argument values come from a pool of names and numbers that the commands know
and of nonsense (negative, huge, NaN, empty). Sweeps use a deterministic stand-in
episode function (as tests/lab/test_executors.py does), and the bound on a sweep's size
is lowered to :data:`FUZZ_SWEEP_EPISODES` here, so no example runs for long: a larger
grid (``reproduce``'s 6,600 episodes among them) takes the refusal path of that bound,
which must exit 2 and write nothing like any other.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import os
import random
import tempfile
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import rhtn
from episode_traces import oreschu_records
from rhtn.cli import build_parser, main

# Examples per subcommand: a few dozen where an example is cheap, fewer where it draws
# figures or sweeps the paper's grid.
EXAMPLES = {"reproduce": 2, "report": 4, "plot": 4, "render": 12, "sweep": 10}
DEFAULT_EXAMPLES = 25
# The most episodes a sweep may hold in these examples (rhtn.limits.MAX_SWEEP_EPISODES).
FUZZ_SWEEP_EPISODES = 500
# Exit statuses beyond 0 and 2 that a subcommand documents: rhtn plan exits 1 when the
# problem has no plan and 3 when its time runs out, rhtn verify 1 for a plan that does
# not solve its problem: answers, not failures.
EXIT_STATUSES = {"plan": (0, 1, 2, 3), "verify": (0, 1, 2)}
# Options given first (the drawn ones may repeat and override them): without one,
# the command would refuse nearly every example for the same reason.
GIVEN = {
    "render": ("--out", "map.png"),
    "sweep": ("--episodes", "2", "--p", "0:0.5:0.25"),
    "reproduce": ("--replicates", "1", "--backend", "serial"),
}
# Options left out, with why: each would run real episodes for minutes.
LEFT_OUT = {("reproduce", "--extended"): "times real decisions of every variant"}

_NAMES = ("oreschu", "monster", "all", "adaptive", "compliant", "nonadaptive",
          "adaptive-plan", "adaptive-wait", "serial", "process", "chess")  # fmt: skip
_NUMBERS = ("0", "1", "2", "-1", "-5", "0.5", "1.5", "nan", "inf", "-inf", "1e309",
            "100000", "1000000000", str(2**63), "abc", "", " ", "0:0.5:0.25", "0:1:0",
            "width=100000", "width=5", "energy=-1", "zones=abc", "=", "a=b=c")  # fmt: skip
_PATHS = ("trace.jsonl", "results", "folder", "out.png", "out.gif", "page.html",
          "nowhere/deeper/x.html", "results/REPORT.md", "folder/x.jsonl", ".")  # fmt: skip
VALUES = st.one_of(
    st.sampled_from(_NAMES + _NUMBERS + _PATHS),
    st.integers(min_value=-(2**70), max_value=2**70).map(str),
    st.text(max_size=8),
)


def _subparsers() -> dict[str, argparse.ArgumentParser]:
    parser = build_parser()
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            return dict(action.choices)
    raise AssertionError("rhtn has no subcommands")


SUBCOMMANDS = _subparsers()


# Values that name what an option expects, by its destination, so that examples reach
# the command's own work rather than stopping at the first unknown name.
_BY_DEST = {
    "dir": ("results",),
    "out": ("results", "out.png", "page.html", "folder/new"),
    "trace": ("trace.jsonl",),
    "from_trace": ("trace.jsonl",),
    "world": ("oreschu", "monster"),
    "gif": ("out.gif",),
    "agent": ("adaptive", "compliant"),
    "agents": ("adaptive", "compliant,adaptive"),
    "p": ("0", "0.2", "0:0.5:0.25"),
    "episodes": ("1", "2"),
    "set": ("width=5", "zones=1", "energy=10"),
}


def _values(action: argparse.Action) -> st.SearchStrategy[str]:
    """Values for ``action``: mostly ones it accepts, so examples get past the parser."""
    if action.dest in _BY_DEST:
        return _mostly(_BY_DEST[action.dest])
    if action.choices:
        return _mostly(sorted(map(str, action.choices)))
    if action.type is int:
        return _mostly(("0", "1", "2", "3", "-1", "1000000000"))
    if action.type is float:
        return _mostly(("0", "0.2", "0.5", "1", "-0.1", "nan", "2"))
    return _mostly(_PATHS + _NAMES[:2])


def _mostly(known: tuple[str, ...] | list[str]) -> st.SearchStrategy[str]:
    """One of ``known`` three times in four, else anything from :data:`VALUES`."""
    return st.tuples(st.integers(0, 3), st.sampled_from(known), VALUES).map(
        lambda t: t[1] if t[0] < 3 else t[2]
    )


@st.composite
def argv_for(draw: st.DrawFn, name: str) -> list[str]:
    """A command line of subcommand ``name``: its positionals, then a few of its options."""
    sub = SUBCOMMANDS[name]
    argv = [name, *GIVEN.get(name, ())]
    for action in sub._actions:
        if not action.option_strings and (action.nargs != "?" or draw(st.booleans())):
            argv.append(draw(_values(action)))
    options = [
        a for a in sub._actions
        if a.option_strings and a.dest != "help"
        and not any((name, o) in LEFT_OUT for o in a.option_strings)
    ]
    if options:
        for action in draw(st.lists(st.sampled_from(options), max_size=4)):
            argv.append(draw(st.sampled_from(action.option_strings)))
            if action.nargs != 0:
                argv.append(draw(_values(action)))
    return argv


def _mutate(records: list[dict], rng: random.Random, value: object) -> None:
    record = rng.choice(records)
    key = rng.choice(sorted(record))
    if key == "type" and rng.random() < 0.5:
        return
    record[key] = value


@st.composite
def trace_text(draw: st.DrawFn) -> str:
    """A trace file: valid, truncated, mutated, nested deep or holding huge numbers."""
    records = oreschu_records()
    kinds = ("valid", "valid", "truncated", "mutated", "mutated", "nested", "huge")
    kind = draw(st.sampled_from(kinds))
    rng = random.Random(draw(st.integers(0, 2**32)))
    if kind in ("mutated", "huge"):
        huge = st.sampled_from([10**400, -(10**30), 1e308, float("nan"), 2**64])
        json_values = st.recursive(
            st.none() | st.booleans() | st.integers() | st.floats() | st.text(max_size=5),
            lambda inner: st.lists(inner, max_size=3)
            | st.dictionaries(st.text(max_size=3), inner, max_size=3),
            max_leaves=6,
        )
        for _ in range(draw(st.integers(1, 3))):
            _mutate(records, rng, draw(huge if kind == "huge" else json_values))
    text = "".join(json.dumps(r) + "\n" for r in records)
    if kind == "truncated":
        text = text[: draw(st.integers(0, len(text) - 1))]
    elif kind == "nested":
        depth = draw(st.sampled_from([33, 1000, 100_000]))
        line = '{"type": "note", "x": ' + "[" * depth + "]" * depth + "}\n"
        at = draw(st.integers(0, len(records)))
        lines = text.splitlines(keepends=True)
        text = "".join([*lines[:at], line, *lines[at:]])
    return text


def _stand_in_episode(world, agent, p, seed, **config):
    """A deterministic, instant episode with every measure of its world."""
    rng = random.Random(f"{world}:{seed}:{agent}:{p}")
    measures = {"goals": rng.randrange(6), "discrepancies": rng.randrange(8)}
    measures.update({"penalty": rng.randrange(300)} if world == "oreschu" else
                    {"gold": rng.randrange(30), "deaths": rng.randrange(2)})  # fmt: skip
    return {"ticks": rng.randrange(1, 200), **measures}


_RESULTS: dict[str, bytes] = {}


def _results_file() -> bytes:
    """The bytes of a small results file (one cell of each world), made once."""
    if not _RESULTS:
        from rhtn.lab.grid import Grid
        from rhtn.lab.sweep import run_sweep

        with tempfile.TemporaryDirectory() as folder:
            grid = Grid(("oreschu",), ("adaptive",), (0.0,), 2)
            result = run_sweep(grid, folder, backend="serial", episode_fn=_stand_in_episode)
            _RESULTS["bytes"] = result.path.read_bytes()
    return _RESULTS["bytes"]


def _snapshot(root: Path) -> dict[str, tuple[int, int] | None]:
    return {
        str(p.relative_to(root)): (None if p.is_dir() else (p.stat().st_size, p.stat().st_mtime_ns))
        for p in root.rglob("*")
    }


def _run(argv: list[str], trace: str) -> None:
    allowed = EXIT_STATUSES.get(argv[0], (0, 2))
    with tempfile.TemporaryDirectory() as folder:
        root = Path(folder)
        (root / "trace.jsonl").write_text(trace, encoding="utf-8")
        (root / "folder").mkdir()
        (root / "results").mkdir()
        (root / "results" / "results.sqlite").write_bytes(_results_file())
        before = _snapshot(root)
        out, err = io.StringIO(), io.StringIO()
        cwd = os.getcwd()
        os.chdir(root)
        try:
            with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
                try:
                    status = main(argv)
                except SystemExit as exit_:  # argparse: a usage error, or --help
                    status = exit_.code if isinstance(exit_.code, int) else 2
        finally:
            os.chdir(cwd)
        message = err.getvalue()
        assert status in allowed, (argv, status, message)
        assert "Traceback" not in message, (argv, message)
        if status == 2:
            assert message.strip(), (argv, "exit 2 without a message")
            assert _snapshot(root) == before, (argv, message, "wrote something")


def _fuzz(name: str):
    @settings(
        max_examples=EXAMPLES.get(name, DEFAULT_EXAMPLES),
        deadline=None,
        derandomize=True,
        suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
    )
    @given(argv=argv_for(name), trace=trace_text())
    def check(argv: list[str], trace: str) -> None:
        _run(argv, trace)

    return check


@pytest.mark.parametrize("name", sorted(SUBCOMMANDS))
def test_every_subcommand_exits_0_or_2_without_a_traceback_or_a_partial_write(
    name, monkeypatch
):
    monkeypatch.setattr(rhtn, "run_episode", _stand_in_episode)
    monkeypatch.setattr("rhtn.lab.grid.MAX_SWEEP_EPISODES", FUZZ_SWEEP_EPISODES)
    monkeypatch.setenv("RAY_ADDRESS", "")
    _fuzz(name)()
