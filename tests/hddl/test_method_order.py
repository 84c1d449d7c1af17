"""Goal-directed method order: with a state goal a loop's unconditional stop is tried
last (the same decompositions, another order); a stop that tests something, or a problem
without a goal, keeps the declared order."""

from __future__ import annotations

from pathlib import Path

import pytest

from hddl_plans import plan_names, verified
from rhtn.hddl import load, parse_domain, parse_problem
from rhtn.hddl.method_order import stops_last, unconditional_stops
from rhtn.hddl.search import solve
from rhtn.hddl.suite import default_root

FILES = Path(__file__).parent / "files"
DOMAIN = FILES / "jar-domain.hddl"
PROBLEM = FILES / "jar-problem.hddl"
HIKING = default_root(Path(__file__).resolve().parents[2]) / "Hiking"

BRIM = ["add l0 l1", "add l1 l2", "add l2 l3", "nop"]


def _problem(goal: str, **options: bool):
    text = PROBLEM.read_text().replace("(:goal (at l3))", goal)
    return parse_problem(text, parse_domain(DOMAIN.read_text()), **options)


def test_with_a_goal_the_unconditional_stop_comes_last(tmp_path: Path):
    problem = load(DOMAIN, PROBLEM)
    assert [m.name for m in problem.domain.methods["fill"]] == ["m-fill-more", "m-fill-stop"]
    # Stopping first, each level is checked against the goal at the end and backtracked.
    assert plan_names(load(DOMAIN, PROBLEM, goal_order=False)) == (BRIM, 19)
    assert plan_names(problem) == (BRIM, 11)
    assert verified(problem, DOMAIN, PROBLEM, tmp_path / "brim.plan")


def test_the_order_loses_no_plan_where_stopping_early_was_right():
    # The goal is met after one bean: recursing first overshoots to l3 and backtracks,
    # dearer than the declared order here, but it finds the same plan.
    assert plan_names(_problem("(:goal (at l1))", goal_order=False)) == (["add l0 l1", "nop"], 9)
    assert plan_names(_problem("(:goal (at l1))")) == (["add l0 l1", "nop"], 19)


def test_without_a_goal_the_declared_order_stays():
    problem = _problem("")
    assert [m.name for m in problem.domain.methods["fill"]] == ["m-fill-stop", "m-fill-more"]
    assert plan_names(problem) == (["nop"], 3)


def test_stops_last_names_the_tasks_it_reordered():
    domain_model = parse_domain(DOMAIN.read_text())
    problem = parse_problem(PROBLEM.read_text(), domain_model, goal_order=False)
    assert stops_last(problem.domain, domain_model) == ("fill",)
    assert stops_last(problem.domain, domain_model) == ()  # already in that order


TESTED_STOPS = {
    "a precondition": ":precondition (exists (?l - level) (at ?l))\n    :ordered-subtasks (nop))",
    "an action with a precondition": ":ordered-subtasks (add-nothing))",
}


@pytest.mark.parametrize("why", TESTED_STOPS)
def test_a_stop_that_can_fail_is_not_moved(why: str):
    text = DOMAIN.read_text().replace(":ordered-subtasks (nop))", TESTED_STOPS[why], 1)
    text = text.replace("(:action nop :parameters ()))", "(:action nop :parameters ())\n"
                        "  (:action add-nothing :parameters () :precondition (at l0)))")
    text = text.replace("(:types level)", "(:types level) (:constants l0 - level)")
    domain_model = parse_domain(text)
    assert unconditional_stops(domain_model) == frozenset(), why
    problem_text = PROBLEM.read_text().replace("(:objects l0 l1", "(:objects l1")
    problem = parse_problem(problem_text, domain_model)
    assert [m.name for m in problem.domain.methods["fill"]] == ["m-fill-stop", "m-fill-more"]


def test_hiking_p22_walks_every_couple_on_the_first_descent(tmp_path: Path):
    if not HIKING.is_dir():
        pytest.skip(f"no IPC Hiking benchmark at {HIKING} (set RHTN_HDDL_BENCHMARKS)")
    domain, problem_file = HIKING / "domain.hddl", HIKING / "p22.hddl"
    problem = load(domain, problem_file)
    # With nop first this is millions of expansions (a timeout at 10 s).
    assert solve(load(domain, problem_file, goal_order=False), max_expansions=20_000).status \
        == "out-of-expansions"
    assert verified(problem, domain, problem_file, tmp_path / "p22.plan", max_expansions=20_000)
