"""The IPC total-order HTN benchmark folder: where it is, its domains, its problems by size.

The folder (every total-order domain of the IPC 2020 track plus the 2023 additions) is
never copied into the project: it lives in ``../shared/hddl/ipc-total-order`` relative
to the repository root, or wherever the environment variable ``RHTN_HDDL_BENCHMARKS``
points. Its layout: one folder a domain; a domain folder holds ``domain.hddl`` and its
problems, or (Entertainment, Monroe) a ``NAME-domain.hddl`` beside each problem
``NAME.hddl``. Problem files end in ``.hddl`` or ``.pddl`` (Lamps).

The tests (``tests/hddl/test_ipc*.py``) and the benchmark (``benchmarks/bench_hddl.py``)
both read the folder through this module, and compare with :data:`HYPERTENSION_SOLVED`.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

ENV_VAR = "RHTN_HDDL_BENCHMARKS"
"""The environment variable that overrides where the benchmark folder is."""

DOMAIN_FILE = "domain.hddl"
DOMAIN_SUFFIX = "-domain"
PROBLEM_SUFFIXES = (".hddl", ".pddl")

# HyperTensioN's solved counts, out of every problem of each domain, measured on this
# machine with its IPC 2020 settings at 10 s a problem (issue 11): the bar rhtn is held to.
HYPERTENSION_SOLVED: dict[str, int] = {
    "AssemblyHierarchical": 2,
    "Barman-BDI": 20,
    "Blocksworld-GTOHP": 11,
    "Blocksworld-HPDDL": 24,
    "Childsnack": 30,
    "Depots": 22,
    "Elevator-Learned-ECAI-16": 147,
    "Entertainment": 5,
    "Factories-simple": 3,
    "Freecell-Learned-ECAI-16": 0,
    "Hiking": 25,
    "Lamps": 3,
    "Logistics-Learned-ECAI-16": 20,
    "Minecraft-Player": 4,
    "Minecraft-Regular": 35,
    "Monroe-Fully-Observable": 18,
    "Monroe-Partially-Observable": 0,
    "Multiarm-Blocksworld": 8,
    "Robot": 18,
    "Rover-GTOHP": 25,
    "Satellite-GTOHP": 20,
    "SharpSAT": 15,
    "Snake": 20,
    "Snake-IPC2023": 2,
    "Towers": 15,
    "Transport": 40,
    "Woodworking": 6,
}


@dataclass(frozen=True)
class BenchmarkProblem:
    """One problem of the suite with the domain file it is read with.

    Attributes:
        domain: the domain folder's name, e.g. ``"Rover-GTOHP"``.
        name: the problem file's name, e.g. ``"p01.hddl"``.
        domain_path: the domain file.
        problem_path: the problem file.
        size: the problem file's size in bytes (the suite's order: smallest first).
    """

    domain: str
    name: str
    domain_path: Path
    problem_path: Path
    size: int


def default_root(repo_root: Path) -> Path:
    """The benchmark folder for the repository at ``repo_root``: ``$RHTN_HDDL_BENCHMARKS``
    when set, else ``repo_root/../shared/hddl/ipc-total-order``."""
    override = os.environ.get(ENV_VAR)
    if override:
        return Path(override)
    return repo_root.parent / "shared" / "hddl" / "ipc-total-order"


def domains(root: Path) -> list[str]:
    """The domain folders' names under ``root``, sorted (case-insensitively)."""
    return sorted((entry.name for entry in root.iterdir() if entry.is_dir()), key=str.lower)


def problems(root: Path, domain: str) -> list[BenchmarkProblem]:
    """Every problem of ``domain`` with its domain file, smallest file first (ties by name).

    Raises :class:`FileNotFoundError` naming a problem whose domain file is missing.
    """
    folder = root / domain
    shared = folder / DOMAIN_FILE
    found = []
    for path in folder.iterdir():
        if path.suffix not in PROBLEM_SUFFIXES or path.name == DOMAIN_FILE:
            continue
        if path.stem.endswith(DOMAIN_SUFFIX):
            continue
        domain_path = (
            shared if shared.exists() else path.with_name(path.stem + DOMAIN_SUFFIX + path.suffix)
        )
        if not domain_path.exists():
            raise FileNotFoundError(f"{path}: no {DOMAIN_FILE} nor {domain_path.name} beside it")
        found.append(BenchmarkProblem(domain, path.name, domain_path, path, path.stat().st_size))
    return sorted(found, key=lambda problem: (problem.size, problem.name))


def domain_files(root: Path, domain: str) -> list[Path]:
    """The domain files of ``domain``: its ``domain.hddl``, or one per problem."""
    folder = root / domain
    shared = folder / DOMAIN_FILE
    if shared.exists():
        return [shared]
    return sorted(path for path in folder.iterdir() if path.stem.endswith(DOMAIN_SUFFIX))
