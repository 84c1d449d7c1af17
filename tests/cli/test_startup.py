"""Startup: ``rhtn --help`` and ``rhtn run`` load nothing heavy (issue 17).

Drawing figures needs matplotlib (and numpy), the Gymnasium environments need
gymnasium, the Ray backend ray; none of that may load before a command asks for it,
so that ``rhtn --help`` and a single ``rhtn run`` start in a fraction of a second.
"""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

HEAVY = ("numpy", "matplotlib", "PIL", "ray", "gymnasium", "pettingzoo", "selenium")

# Runs the CLI in a fresh interpreter, then prints which heavy modules it loaded (to
# stderr, so the command's own output does not get in the way).
PROBE = """
import contextlib, io, json, sys
from rhtn.cli import main
with contextlib.redirect_stdout(io.StringIO()):
    try:
        main({argv!r})
    except SystemExit:
        pass
print(json.dumps([m for m in {heavy!r} if m in sys.modules]), file=sys.stderr)
"""


@pytest.mark.parametrize(
    "argv",
    [["--help"], ["run", "--help"], ["run", "--world", "oreschu", "--p", "0.2", "--json"],
     ["run", "--world", "monster", "--ascii"]],
    ids=["help", "run-help", "run-oreschu", "run-monster-ascii"],
)
def test_the_cli_loads_nothing_heavy(argv: list[str]) -> None:
    code = PROBE.format(argv=argv, heavy=HEAVY)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert json.loads(out.stderr.strip().splitlines()[-1]) == []
