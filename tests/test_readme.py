"""The README as a user meets it: its commands and its snippets, run top to bottom.

Every ``sh`` line and every complete ``python`` block runs in document order in one
temporary directory, as a new user would paste them into one shell, so a later command
finds the files an earlier one wrote. A ``cd`` into a folder of the repository (an
example) goes into a copy of it in the temporary directory, for the rest of its block.
A few are skipped, each for the reason given in
:func:`skip_reason`: the two ``make`` commands (they build their own venv and run the
suite or the paper's whole experiment), ``rhtn reproduce`` (``make reproduce`` itself),
a fragment that is not a program, and whatever needs an optional extra that is missing.
"""

from __future__ import annotations

import contextlib
import io
import os
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

from rhtn.extras import missing_modules

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
BLOCK = re.compile(r"^```(sh|python)\n(.*?)^```", re.S | re.M)

#: Python blocks that are fragments of a larger program, by their first line.
FRAGMENTS = {
    '@domain.method("deliver")': "a fragment: `domain` and `state.trucks_near` are the reader's",
}

#: The optional extra a command or snippet needs, by what it mentions.
NEEDS = (
    ("rhtn plot", "plot"),
    ("rhtn report", "plot"),
    ("rhtn.envs", "envs"),
    ("gymnasium", "envs"),
)


def readme_steps() -> list[tuple[str, str]]:
    """Every command and snippet of the README in order: ``("sh" | "python", text)``.

    Each ``sh`` block starts with ``("cd", "")``: a block's ``cd`` lasts to its end.
    """
    steps: list[tuple[str, str]] = []
    for kind, body in BLOCK.findall(README.read_text()):
        if kind == "python":
            steps.append((kind, body))
            continue
        steps.append(("cd", ""))
        for line in body.replace("\\\n", " ").splitlines():
            command = line.split(" #")[0].strip()
            if command.startswith("cd "):
                steps.append(("cd", command[3:].strip()))
            elif command and not command.startswith("#"):  # a line of printed output
                steps.append((kind, command))
    return steps


def skip_reason(kind: str, text: str) -> str | None:
    """Why a step is not run here, or None to run it."""
    if kind == "sh" and text.startswith("make "):
        return f"{text!r} builds its own .venv (and runs the suite or the whole experiment)"
    if kind == "sh" and text.startswith("rhtn reproduce"):
        return f"{text!r} is make reproduce: thousands of episodes"
    if kind == "sh" and text.startswith("rhtn ablate") and "--list" not in text:
        return f"{text!r} reruns the paper's grid once per reading: hours"
    first = text.splitlines()[0]
    if kind == "python" and first in FRAGMENTS:
        return FRAGMENTS[first]
    for mention, extra in NEEDS:
        missing = missing_modules(extra) if mention in text else []
        if missing:
            return f"needs {' and '.join(missing)}: pip install 'rhtn[{extra}]'"
    return None


def test_readme_first_screen_gives_exactly_the_two_commands():
    head = README.read_text().split("## ")[0]
    commands = BLOCK.findall(head)
    assert [line.split("#")[0].strip() for _, body in commands for line in body.splitlines()] \
        == ["make reproduce", "make test"]


def test_readme_example_refuses_the_lava_then_arrives():
    code = next(body for kind, body in readme_steps() if kind == "python")
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, str(README), "exec"), {})
    lines = out.getvalue().splitlines()
    assert lines[2].startswith("agent robot refused right(): it would violate avoid-lava")
    assert lines[2].endswith("took wait() instead, waiting for the lava to cool")
    assert lines[-1] == "agent robot has nothing to do"


def test_readme_names_the_observation_layers_of_both_worlds():
    from rhtn.worlds.registry import WORLDS

    text = " ".join(README.read_text().split())
    for world in ("oreschu", "monster"):
        assert ", ".join(f"`{name}`" for name in WORLDS[world].layer_names) in text


def test_every_readme_command_and_snippet_runs_in_order_in_one_directory(tmp_path, capsys):
    """Done when the README, run top to bottom, all succeeds (skips say why)."""
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT / "src"), *sys.path])}
    skipped, ran = [], 0
    here = Path.cwd()
    os.chdir(tmp_path)
    try:
        for kind, text in readme_steps():
            if kind == "cd":
                folder = tmp_path / text
                if text and not folder.exists():
                    shutil.copytree(ROOT / text, folder)
                os.chdir(folder)
                continue
            reason = skip_reason(kind, text)
            if reason is not None:
                skipped.append(reason)
                continue
            ran += 1
            if kind == "sh":
                argv = shlex.split(text)
                assert argv[0] == "rhtn", f"a README command that is not rhtn's: {text}"
                proc = subprocess.run([sys.executable, "-m", "rhtn", *argv[1:]], env=env,
                                      capture_output=True, text=True, timeout=600)
                assert proc.returncode == 0, f"{text}\n{proc.stdout[-2000:]}{proc.stderr}"
            else:
                with contextlib.redirect_stdout(io.StringIO()):
                    exec(compile(text, str(README), "exec"), {"__name__": "__readme__"})
    finally:
        os.chdir(here)
    with capsys.disabled():
        print(f"\nREADME: {ran} steps ran; skipped: " + "; ".join(skipped))
    assert ran >= 20
