"""``rhtn.hddl.suite``: how the IPC benchmark folder's layout is read (on a folder made here)."""

from __future__ import annotations

from pathlib import Path

import pytest

from rhtn.hddl.suite import (
    ENV_VAR,
    HYPERTENSION_SOLVED,
    default_root,
    domain_files,
    domains,
    problems,
)


def make(root: Path, files: dict[str, str]) -> None:
    for name, text in files.items():
        path = root / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)


def test_problems_share_domain_hddl_smallest_first(tmp_path: Path) -> None:
    make(
        tmp_path,
        {
            "B/domain.hddl": "d",
            "B/p2.hddl": "xx",
            "B/p1.hddl": "xxx",
            "B/p0.pddl": "xx",
            "B/README.md": "r",
        },
    )
    found = problems(tmp_path, "B")
    assert [(p.name, p.size) for p in found] == [("p0.pddl", 2), ("p2.hddl", 2), ("p1.hddl", 3)]
    assert {p.domain_path.name for p in found} == {"domain.hddl"}
    assert domain_files(tmp_path, "B") == [tmp_path / "B" / "domain.hddl"]


def test_a_domain_file_per_problem(tmp_path: Path) -> None:
    make(
        tmp_path,
        {
            "E/pfile01.hddl": "p",
            "E/pfile01-domain.hddl": "d",
            "E/pfile02.hddl": "pp",
            "E/pfile02-domain.hddl": "d",
        },
    )
    found = problems(tmp_path, "E")
    assert [(p.name, p.domain_path.name) for p in found] == [
        ("pfile01.hddl", "pfile01-domain.hddl"),
        ("pfile02.hddl", "pfile02-domain.hddl"),
    ]
    assert [path.name for path in domain_files(tmp_path, "E")] == [
        "pfile01-domain.hddl",
        "pfile02-domain.hddl",
    ]


def test_a_problem_without_its_domain_is_named(tmp_path: Path) -> None:
    make(tmp_path, {"E/pfile01.hddl": "p"})
    with pytest.raises(FileNotFoundError, match=r"pfile01\.hddl: no domain\.hddl nor "):
        problems(tmp_path, "E")


def test_domains_are_the_folders(tmp_path: Path) -> None:
    make(tmp_path, {"b/domain.hddl": "", "A/domain.hddl": "", "FEATURES.txt": ""})
    assert domains(tmp_path) == ["A", "b"]


def test_the_folder_is_beside_the_repository_unless_overridden(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.delenv(ENV_VAR, raising=False)
    assert default_root(tmp_path / "repo") == tmp_path / "shared" / "hddl" / "ipc-total-order"
    monkeypatch.setenv(ENV_VAR, str(tmp_path / "elsewhere"))
    assert default_root(tmp_path / "repo") == tmp_path / "elsewhere"


def test_hypertension_counts_are_the_issue_s() -> None:
    assert len(HYPERTENSION_SOLVED) == 27
    assert sum(HYPERTENSION_SOLVED.values()) == 538
