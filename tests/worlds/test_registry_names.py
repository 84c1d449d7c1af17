"""One place for each fact: the code above the worlds restates no world's or variant's
name, title or bound; it reads them from the registries.

Scanned: every string literal of ``rhtn.cli``, ``rhtn.lab``, ``rhtn.viz`` and
``rhtn.envs`` that is not a docstring (prose that names a world to explain it is fine).
Allowed, each for its reason: module paths (``"rhtn.envs.monster"``), the hazard drawings'
names (:data:`rhtn.worlds.registry.HAZARD_DRAWINGS`, ``"monster"``, which MONSTER shares),
and the paper's claims table (:data:`rhtn.lab.claims.CLAIMS`), a registry of its own whose
every row is keyed by the paper's world and agent.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

from rhtn.worlds.registry import BUILTIN_WORLDS, HAZARD_DRAWINGS
from rhtn.worlds.variants import BUILTIN_VARIANTS

SRC = Path(__file__).resolve().parents[2] / "src" / "rhtn"
PACKAGES = ("cli", "lab", "viz", "envs")  # the layers above the worlds
NAMES = ({w.name for w in BUILTIN_WORLDS} | {w.title for w in BUILTIN_WORLDS}
         | {v.name for v in BUILTIN_VARIANTS})
BOUND = re.compile(r"\(of \d+\)")  # "goals (of 5)", "gold (of 35)": a bound restated


def _claims_table(tree: ast.Module) -> set[int]:
    """The string nodes of the assignment to CLAIMS."""
    return {
        id(leaf)
        for node in tree.body
        if isinstance(node, ast.AnnAssign | ast.Assign)
        and "CLAIMS" in ast.unparse(node.target if isinstance(node, ast.AnnAssign)
                                    else node.targets[0])
        for leaf in ast.walk(node)
    }


def restated(path: Path, root: Path = SRC) -> list[str]:
    """Every string literal of ``path`` that restates a name or a bound, with its line."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    skip = {id(n.value) for n in ast.walk(tree)
            if isinstance(n, ast.Expr) and isinstance(n.value, ast.Constant)}  # docstrings
    if path.name == "claims.py":
        skip |= _claims_table(tree)
        skip |= {id(n) for n in ast.walk(tree) if isinstance(n, ast.Dict)
                 for n in ast.walk(n)}  # _CAUSES: keyed by a claim's ident
    found = []
    for node in ast.walk(tree):
        if not (isinstance(node, ast.Constant) and isinstance(node.value, str)) or id(node) in skip:
            continue
        text = node.value
        if text.startswith("rhtn.") or text in HAZARD_DRAWINGS:
            continue
        words = set(re.findall(r"[A-Za-z][\w-]*", text)) & NAMES
        if words or BOUND.search(text):
            found.append(f"{path.relative_to(root)}:{node.lineno}: {text!r}")
    return found


def test_cli_lab_viz_and_envs_restate_no_world_or_variant_name():
    found = [hit for package in PACKAGES
             for path in sorted((SRC / package).rglob("*.py")) for hit in restated(path)]
    assert found == []


def test_the_scan_finds_a_restated_name(tmp_path):
    module = tmp_path / "x.py"
    module.write_text('"""Doc naming oreschu."""\nLABEL = "goals (of 5)"\nAGENT = "adaptive"\n')
    assert restated(module, tmp_path) == ["x.py:2: 'goals (of 5)'", "x.py:3: 'adaptive'"]
