"""The measure of "bring your own world and variant": how many files each one touches.

Counted on ``examples/plugin-world/``, the third world and fourth-plus variant that
``tests/test_plugin_world.py`` puts through every command: a new world is one package
of three files (its ``pyproject.toml``, the module of its configuration, domain and
simulator, the module of its ``WorldInfo`` entry) and a new variant is one registry
entry (beside the world's, with its entry point) and the module of its strategy. No
file of rhtn names either: nothing in ``src/`` changes for them. ``docs/extending.md``
states the same counts, and these tests keep it true.
"""

from __future__ import annotations

import ast
import re
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PLUGIN = ROOT / "examples" / "plugin-world"
DOC = (ROOT / "docs" / "extending.md").read_text(encoding="utf-8")

WORLD_FILES = {"pyproject.toml", "src/rhtn_wildfire/world.py", "src/rhtn_wildfire/__init__.py"}
VARIANT_FILES = {"pyproject.toml", "src/rhtn_wildfire/__init__.py", "src/rhtn_wildfire/hold.py"}


def plugin_files() -> set[str]:
    """The plugin's files that are code or packaging (not its README, not caches)."""
    return {
        str(path.relative_to(PLUGIN)) for path in PLUGIN.rglob("*")
        if path.is_file() and path.suffix in (".py", ".toml") and "__pycache__" not in path.parts
        and ".egg-info" not in str(path)
    }


def test_the_plugin_is_a_world_of_three_files_and_a_variant_of_one_more():
    assert plugin_files() == WORLD_FILES | VARIANT_FILES
    assert len(WORLD_FILES) == 3 and len(VARIANT_FILES - WORLD_FILES) == 1
    project = tomllib.loads((PLUGIN / "pyproject.toml").read_text(encoding="utf-8"))
    points = project["project"]["entry-points"]
    assert points == {"rhtn.worlds": {"wildfire": "rhtn_wildfire:WILDFIRE"},
                      "rhtn.variants": {"adaptive-hold": "rhtn_wildfire:HOLD"}}


def code_of(path: Path) -> str:
    """A source file's code: a Python module without its docstrings (examples in prose
    may name the plugin), any other file whole."""
    text = path.read_text(encoding="utf-8")
    if path.suffix != ".py":
        return text
    tree = ast.parse(text)
    for node in ast.walk(tree):
        body = getattr(node, "body", None)
        if isinstance(body, list):
            kept = [s for s in body
                    if not (isinstance(s, ast.Expr) and isinstance(s.value, ast.Constant))]
            node.body = kept or [ast.Pass()]  # type: ignore[attr-defined]
    return ast.unparse(tree)


def test_no_file_of_rhtn_names_the_plugin():
    names = re.compile(r"rhtn_wildfire|WILDFIRE|Wildfire|HoldRepair|adaptive-hold")
    named = [str(path.relative_to(ROOT)) for path in sorted((ROOT / "src").rglob("*"))
             if path.is_file() and path.suffix in (".py", ".js", ".html", ".css", ".toml")
             and names.search(code_of(path))]
    assert named == []


def test_docs_extending_states_the_counts_and_lists_the_worlds_files():
    assert "one new package (three files) and\nits tests; no file of rhtn changes" in DOC
    section = DOC.split("## A new world", 1)[1].split("###", 1)[0]
    listed = set(re.findall(r"^\| `([^`]+)` \|", section, flags=re.MULTILINE))
    assert listed == WORLD_FILES
    variant = DOC.split("## A new variant", 1)[1]
    assert "**one registry entry and its strategy.**" in variant
    assert all(f"`{Path(name).name}`" in variant for name in VARIANT_FILES)
