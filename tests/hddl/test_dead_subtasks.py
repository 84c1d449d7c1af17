"""Dead subtasks: a decomposition with a subtask that no method can ever decompose (by the
static facts alone) is rejected at once; one whose conditions the analysis cannot read,
or that depend on the state, is kept."""

from __future__ import annotations

from pathlib import Path

import pytest

from hddl_plans import plan_names, verified
from rhtn.hddl import load, parse_domain, parse_problem
from rhtn.hddl.dead_subtasks import kept_instances
from rhtn.hddl.search import UNSOLVABLE, solve
from rhtn.hddl.suite import default_root

FILES = Path(__file__).parent / "files"
DOMAIN = FILES / "trails-domain.hddl"
PROBLEM = FILES / "trails-problem.hddl"
HIKING = default_root(Path(__file__).resolve().parents[2]) / "Hiking"

UP = ["step ann start c1", "step ann c1 top", "nop"]


def test_the_walks_kept_are_those_the_trails_allow():
    problem = load(DOMAIN, PROBLEM)
    kept = kept_instances(problem.domain_model, problem.layout)
    assert kept is not None
    # The hiker is projected out: no static condition depends on who walks.
    assert kept.positions == {"go": (1,), "walk": (1, 2)}
    assert sorted(problem.name_task(t) for t in kept.instances["walk"]) == [
        "walk c1 c1", "walk c1 top", "walk d1 d1", "walk d1 d2", "walk d2 d2",
        "walk start c1", "walk start d1", "walk start d2", "walk start start",
        "walk start top", "walk top top"]
    assert len(kept.instances["go"]) == 5  # every spot: a walk may start where it ends


def test_the_dead_end_branch_is_never_entered(tmp_path: Path):
    # walk d1 top can never be decomposed, so stepping to d1 first is rejected at once.
    assert plan_names(load(DOMAIN, PROBLEM, dead_subtasks=False)) == (UP, 18)
    problem = load(DOMAIN, PROBLEM)
    assert plan_names(problem) == (UP, 10)
    assert verified(problem, DOMAIN, PROBLEM, tmp_path / "fork.plan")


def test_a_condition_the_analysis_cannot_read_is_assumed_to_hold():
    # Trails walked both ways: (or ...) is not read, so walk d2 top stays possible.
    text = DOMAIN.read_text().replace(
        ":precondition (next ?from ?mid)", ":precondition (or (next ?from ?mid) (next ?mid ?from))")
    problem = parse_problem(PROBLEM.read_text().replace("(at ann start)", "(at ann d2)"),
                            parse_domain(text))
    assert plan_names(problem)[0] == [
        "step ann d2 d1", "step ann d1 start", "step ann start c1", "step ann c1 top", "nop"]


def test_a_problem_without_a_way_stays_unsolvable():
    problem = parse_problem(PROBLEM.read_text().replace("(at ann start)", "(at ann d2)"),
                            parse_domain(DOMAIN.read_text()))
    assert solve(problem).status == UNSOLVABLE


def test_past_its_budget_the_analysis_gives_up():
    problem = load(DOMAIN, PROBLEM, dead_subtasks=False)
    assert kept_instances(problem.domain_model, problem.layout, max_bindings=3) is None


@pytest.mark.parametrize("name", ["p26", "p30"])
def test_hiking_s_forked_maps_are_planned_at_once(name: str, tmp_path: Path):
    if not HIKING.is_dir():
        pytest.skip(f"no IPC Hiking benchmark at {HIKING} (set RHTN_HDDL_BENCHMARKS)")
    domain, problem_file = HIKING / "domain.hddl", HIKING / f"{name}.hddl"
    problem = load(domain, problem_file)
    assert verified(problem, domain, problem_file, tmp_path / f"{name}.plan",
                    max_expansions=50_000)
