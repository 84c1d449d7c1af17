"""The README's example runs as printed and does what the text says."""

import contextlib
import io
import re
from pathlib import Path

README = Path(__file__).resolve().parents[1] / "README.md"


def test_readme_first_screen_gives_the_two_commands():
    head = README.read_text().split("## ")[0]
    assert "make reproduce" in head and "make test" in head


def test_readme_example_refuses_the_lava_then_arrives():
    code = re.findall(r"```python\n(.*?)```", README.read_text(), re.S)[0]
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, str(README), "exec"), {})
    lines = out.getvalue().splitlines()
    assert lines[2].startswith("agent robot refused right(): it would violate avoid-lava")
    assert lines[2].endswith("took wait() instead, waiting for the lava to cool")
    assert lines[-1] == "agent robot has nothing to do"
