"""``rhtn plan`` imports only its own subcommand: no world registry, no lab.

Every IPC problem is one ``rhtn plan`` process, so whatever the command line imports
before it reads the domain is paid once a problem. ``rhtn --help`` still lists every
subcommand with the one-line ``HELP`` its module defines.
"""

from __future__ import annotations

import contextlib
import importlib
import io
import json
import subprocess
import sys
from pathlib import Path

import pytest

from rhtn.cli import SUBCOMMANDS, build_parser, main

FILES = Path(__file__).parent / "files"

# Runs the CLI in a fresh interpreter, then prints the rhtn modules it loaded.
PROBE = """
import contextlib, io, json, sys
from rhtn.cli import main
with contextlib.redirect_stdout(io.StringIO()):
    status = main({argv!r})
print(json.dumps([status, sorted(m for m in sys.modules if m.startswith("rhtn."))]),
      file=sys.stderr)
"""


def _loaded(argv: list[str]) -> tuple[int, list[str]]:
    out = subprocess.run([sys.executable, "-c", PROBE.format(argv=argv)],
                         capture_output=True, text=True, check=True)
    status, modules = json.loads(out.stderr.strip().splitlines()[-1])
    return status, modules


def test_rhtn_plan_loads_no_other_subcommand_nor_the_worlds_or_the_lab():
    status, modules = _loaded(["plan", str(FILES / "courier-domain.hddl"),
                               str(FILES / "courier-problem.hddl")])
    assert status == 0
    assert [m for m in modules if m.startswith("rhtn.cli.")] == ["rhtn.cli.plan"]
    assert not [m for m in modules if m.startswith(("rhtn.worlds", "rhtn.lab", "rhtn.rebel"))]


def test_help_lists_every_subcommand_with_its_modules_one_line_help():
    out = io.StringIO()
    with contextlib.redirect_stdout(out), pytest.raises(SystemExit):
        main(["--help"])
    text = " ".join(out.getvalue().split())
    for name, module_name in SUBCOMMANDS:
        help_line = " ".join(importlib.import_module(module_name).HELP.split())
        assert f"{name} {help_line}" in text


def test_a_parser_for_one_subcommand_holds_only_that_one():
    full = build_parser()
    one = build_parser("verify")
    for parser, names in ((full, [name for name, _ in SUBCOMMANDS]), (one, ["verify"])):
        sub = next(a for a in parser._actions if a.dest == "command")
        assert list(sub.choices) == names
