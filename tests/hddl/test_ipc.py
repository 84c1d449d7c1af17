"""The IPC total-order benchmarks, when ``../shared/hddl/ipc-total-order`` is there.

Every domain and problem file must be read (parsed and checked; compiling all 923 would
take minutes, so only the planned ones are compiled). The smallest problem of each
domain (by file size) must be planned by ``rhtn plan`` and the plan accepted by ``rhtn
verify``, each within its 10 s time limit, and the plan less its last action refused.
The folder is never copied into the project: without it (or ``$RHTN_HDDL_BENCHMARKS``)
these tests skip, saying where they looked.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from rhtn.cli import main
from rhtn.hddl.model import TRUE
from rhtn.hddl.reader import read_domain, read_problem
from rhtn.hddl.suite import HYPERTENSION_SOLVED, default_root, domain_files, domains, problems

ROOT = default_root(Path(__file__).resolve().parents[2])
DOMAINS = sorted(HYPERTENSION_SOLVED, key=str.lower)
TIME_LIMIT = 10.0

# Domains whose smallest problem rhtn cannot solve yet, with the reason (xfail, strict).
NOT_YET_SOLVED: dict[str, str] = {
    "Freecell-Learned-ECAI-16": "depth-first search runs out of time (HyperTensioN solves 0/60)",
    "Monroe-Partially-Observable": "depth-first search runs out of time (HyperTensioN: 0/20)",
}


def require_folder() -> Path:
    """The benchmark folder, or a skip saying where it was looked for."""
    if not ROOT.is_dir():
        pytest.skip(f"no IPC total-order benchmarks at {ROOT} (set RHTN_HDDL_BENCHMARKS)")
    return ROOT


def test_the_folder_holds_the_issue_s_27_domains_and_923_problems() -> None:
    root = require_folder()
    assert domains(root) == DOMAINS
    assert sum(len(problems(root, domain)) for domain in DOMAINS) == 923


@pytest.mark.parametrize("domain", DOMAINS)
def test_every_file_of_the_domain_loads(domain: str) -> None:
    root = require_folder()
    models = {
        path: read_domain(path.read_text(encoding="utf-8"), filename=str(path))
        for path in domain_files(root, domain)
    }
    for problem in problems(root, domain):
        text = problem.problem_path.read_text(encoding="utf-8")
        model = read_problem(text, models[problem.domain_path], filename=str(problem.problem_path))
        assert model.htn is not None or model.goal != TRUE, problem.name


@pytest.mark.parametrize(
    "domain",
    [
        pytest.param(
            name,
            marks=pytest.mark.xfail(reason=NOT_YET_SOLVED[name], strict=True)
            if name in NOT_YET_SOLVED
            else (),
        )
        for name in DOMAINS
    ],
)
def test_the_smallest_problem_is_planned_and_verified(
    domain: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    root = require_folder()
    pytest.importorskip("rhtn.cli.plan", reason="rhtn plan is not built yet")
    smallest = problems(root, domain)[0]
    plan = tmp_path / f"{smallest.name}.plan"
    files = [str(smallest.domain_path), str(smallest.problem_path)]
    status = main(["plan", *files, "--time-limit", str(TIME_LIMIT), "--out", str(plan)])
    assert status == 0, f"rhtn plan {smallest.name}: exit {status}: {capsys.readouterr().err}"
    status = main(["verify", *files, str(plan)])
    assert status == 0, f"rhtn verify {smallest.name}: {capsys.readouterr().out}"
    # The verifier must also see the plan break: drop its last action from the plan.
    lines = plan.read_text(encoding="utf-8").splitlines()
    root = next(index for index, line in enumerate(lines) if line.startswith("root"))
    if lines[root - 1] != "==>":
        plan.write_text("\n".join(lines[: root - 1] + lines[root:]) + "\n", encoding="utf-8")
        assert main(["verify", *files, str(plan)]) == 1
