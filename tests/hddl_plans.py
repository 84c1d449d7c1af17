"""What the HDDL search tests ask of a solved problem: its plan by name, and its plan
written in the IPC format and accepted by ``rhtn verify``."""

from __future__ import annotations

from pathlib import Path

from rhtn.hddl.plan_writer import plan_text
from rhtn.hddl.problem import Problem
from rhtn.hddl.search import SOLVED, solve
from rhtn.hddl.verify import verify_files


def plan_names(problem: Problem) -> tuple[list[str], int | None]:
    """Solve ``problem``: its plan's actions by name, and the expansions it took."""
    outcome = solve(problem)
    assert outcome.status == SOLVED and outcome.decomposition is not None
    return [problem.name_task(a) for a in outcome.decomposition.plan], outcome.expansions


def verified(problem: Problem, domain: Path, problem_file: Path, out: Path,
             max_expansions: int | None = None) -> bool:
    """Solve ``problem`` (read from ``domain`` and ``problem_file``), write its plan to
    ``out`` and say whether ``rhtn verify`` accepts it."""
    outcome = solve(problem, max_expansions=max_expansions)
    assert outcome.status == SOLVED and outcome.decomposition is not None
    out.write_text(plan_text(problem, outcome.decomposition))
    return verify_files(str(domain), str(problem_file), str(out)).valid
