"""The layers, bottom to top: errors, htn, rebel, worlds, lab and viz, envs and cli.

No import runs back up, lazy ones in functions included (only ``TYPE_CHECKING`` blocks,
which never run, may name a layer above), no two packages of one layer import each
other, and no two modules import each other. Read from the source, so a new module is
checked the day it is written.
"""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parent.parent / "src"

#: Each package or leaf module of rhtn and its layer; the leaves (0) may use one another.
LAYERS = {
    "errors": 0, "version": 0, "limits": 0, "extras": 0,
    "htn": 1,
    "rebel": 2,
    "worlds": 3, "hddl": 3, "gtpyhop": 3,
    "lab": 4, "viz": 4,
    "envs": 5, "cli": 5,
}
TOP = 9  # rhtn itself and rhtn.__main__ may import anything


def module_name(path: Path) -> str:
    parts = list(path.relative_to(SRC).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {module_name(p): p for p in (SRC / "rhtn").rglob("*.py")}


def runtime_imports(path: Path) -> set[str]:
    """The rhtn modules ``path`` imports when it runs: top level and inside functions."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    type_only = {
        id(node)
        for block in ast.walk(tree)
        if isinstance(block, ast.If) and "TYPE_CHECKING" in ast.unparse(block.test)
        for node in ast.walk(block)
    }
    found: set[str] = set()
    for node in ast.walk(tree):
        if id(node) in type_only:
            continue
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names if a.name.split(".")[0] == "rhtn"}
        elif (isinstance(node, ast.ImportFrom) and node.level == 0 and node.module
              and node.module.split(".")[0] == "rhtn"):
            for alias in node.names:
                full = f"{node.module}.{alias.name}"
                found.add(full if full in MODULES else node.module)
    return found


GRAPH = {name: runtime_imports(path) for name, path in MODULES.items()}


def layer_of(module: str) -> tuple[str, int]:
    parts = module.split(".")
    if len(parts) == 1 or parts[1] == "__main__":
        return "rhtn", TOP
    assert parts[1] in LAYERS, f"{module}: give its package a layer in tests/test_layering.py"
    return parts[1], LAYERS[parts[1]]


def test_no_import_runs_up_the_layers_or_across_one():
    wrong = []
    for module, targets in GRAPH.items():
        package, layer = layer_of(module)
        for target in sorted(targets):
            other, other_layer = layer_of(target)
            if other_layer > layer or (other_layer == layer > 0 and other != package):
                wrong.append(f"{module} imports {target}")
    assert wrong == []


def test_no_two_modules_import_each_other():
    mutual = sorted(
        f"{a} <-> {b}" for a, targets in GRAPH.items() for b in targets
        if a < b and a in GRAPH.get(b, ())
    )
    assert mutual == []


@pytest.mark.parametrize(
    ("package", "absent"),
    [
        ("rhtn.htn", ("rhtn.rebel", "rhtn.worlds", "rhtn.lab", "rhtn.viz", "rhtn.envs")),
        ("rhtn.rebel", ("rhtn.worlds", "rhtn.lab", "rhtn.viz", "rhtn.envs", "rhtn.cli")),
        ("rhtn.worlds", ("rhtn.lab", "rhtn.viz", "rhtn.envs", "rhtn.cli")),
        ("rhtn.lab.store", ("rhtn.worlds", "rhtn.viz", "rhtn.envs", "rhtn.cli")),
    ],
)
def test_importing_a_layer_loads_nothing_above_it(package, absent):
    code = (
        f"import sys, {package}\n"
        f"print(sorted({{m.split('.')[0] + '.' + m.split('.')[1] for m in sys.modules "
        f"if m.startswith('rhtn.') and m.count('.') >= 1}}))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, env={"PYTHONPATH": str(SRC), "PATH": ""}).stdout
    loaded = set(eval(out))  # a printed list of names
    assert loaded.isdisjoint(absent), sorted(loaded & set(absent))


def test_importing_the_lab_and_the_cli_loads_no_plugin():
    """Entry points load on a registry's first lookup, never on an import: a broken plugin
    cannot break ``import rhtn.lab``, and importing costs no scan of the installed
    distributions."""
    modules = sorted(m for m in MODULES if m.startswith(("rhtn.lab", "rhtn.cli"))
                     and m != "rhtn.cli.__main__")
    code = (
        f"import importlib\n"
        f"for name in {modules!r}:\n"
        f"    importlib.import_module(name)\n"
        f"from rhtn.worlds.registry import WORLDS\n"
        f"from rhtn.worlds.variants import VARIANTS\n"
        f"print(WORLDS._entries is None, VARIANTS._entries is None)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, env={"PYTHONPATH": str(SRC), "PATH": ""}).stdout
    assert out.split() == ["True", "True"]
