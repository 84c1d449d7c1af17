"""Method order: a loop's exit whose first action seals the loop (adds a literal no action
deletes and every loop action requires false) is tried before the loop goes on; an exit
that does not seal, or checks nothing, keeps its place."""

from __future__ import annotations

from pathlib import Path

import pytest

from hddl_plans import plan_names, verified
from rhtn.hddl import load, parse_domain, parse_problem
from rhtn.hddl.seal_order import sealing_exits, sealing_exits_first
from rhtn.hddl.search import solve
from rhtn.hddl.suite import default_root

FILES = Path(__file__).parent / "files"
DOMAIN = FILES / "seal-domain.hddl"
PROBLEM = FILES / "seal-problem.hddl"
ASSEMBLY = default_root(Path(__file__).resolve().parents[2]) / "AssemblyHierarchical"


def test_the_sealing_exit_is_tried_first_and_checks_each_board(tmp_path: Path):
    problem = load(DOMAIN, PROBLEM)
    assert [m.name for m in problem.domain.methods["search"]] == [
        "m-seal-and-check", "m-turn-on", "m-turn-off"]
    # Checked when entered, the board with s3 on is taken as soon as it is reached.
    assert plan_names(problem) == (
        ["turn-on s1", "turn-on s2", "turn-on s3", "seal", "confirm"], 15)
    assert verified(problem, DOMAIN, PROBLEM, tmp_path / "first.plan")


def test_seal_order_false_keeps_the_declared_order(tmp_path: Path):
    problem = load(DOMAIN, PROBLEM, seal_order=False)
    assert [m.name for m in problem.domain.methods["search"]] == [
        "m-turn-on", "m-turn-off", "m-seal-and-check"]
    # Checked only after every board below it failed: a longer walk, the same kind of plan.
    assert plan_names(problem) == (["turn-on s1", "turn-on s2", "turn-on s3", "turn-off s1",
                               "turn-off s2", "turn-on s1", "seal", "confirm"], 30)
    assert verified(problem, DOMAIN, PROBLEM, tmp_path / "declared.plan")


def test_sealing_exits_first_names_the_tasks_it_reordered():
    domain_model = parse_domain(DOMAIN.read_text())
    assert sealing_exits(domain_model) == frozenset({"m-seal-and-check"})
    problem = parse_problem(PROBLEM.read_text(), domain_model, seal_order=False)
    assert sealing_exits_first(problem.domain, domain_model) == ("search",)
    assert sealing_exits_first(problem.domain, domain_model) == ()  # already in that order


NOT_SEALING = {
    "an action deletes the seal": (
        "(:action confirm :parameters ()",
        "(:action unseal :parameters () :effect (not (sealed)))\n"
        "  (:action confirm :parameters ()"),
    "a loop action does not require it false": (
        ":precondition (and (not (sealed)) (on ?s))", ":precondition (on ?s)"),
    "the seal has a variable": (
        "(:action seal :parameters () :effect (sealed))",
        "(:action seal :parameters (?s - switch) :effect (sealed-by ?s))"),
    "the exit checks nothing": (
        ":ordered-subtasks (and (seal) (check)))", ":ordered-subtasks (seal))"),
}


@pytest.mark.parametrize("why", NOT_SEALING)
def test_an_exit_that_does_not_seal_keeps_its_place(why: str):
    old, new = NOT_SEALING[why]
    text = DOMAIN.read_text()
    assert old in text
    text = text.replace(old, new, 1)
    if why == "the seal has a variable":  # (sealed-by ?s) seals only the switch ?s
        text = text.replace("(sealed) (done))", "(sealed) (done) (sealed-by ?s - switch))")
        text = text.replace("(not (sealed))", "(not (sealed-by ?s))")
        text = text.replace(":parameters ()\n    :task (search)\n    :ordered-subtasks (and (seal)",
                            ":parameters (?s - switch)\n    :task (search)\n"
                            "    :ordered-subtasks (and (seal ?s)")
        text = text.replace(":precondition (sealed) :effect (done)", ":effect (done)")
    domain_model = parse_domain(text)
    assert sealing_exits(domain_model) == frozenset(), why
    problem = parse_problem(PROBLEM.read_text(), domain_model)
    assert [m.name for m in problem.domain.methods["search"]][-1] == "m-seal-and-check"


def test_assembly_depth03_is_found_checking_each_state(tmp_path: Path):
    if not ASSEMBLY.is_dir():
        pytest.skip(f"no IPC AssemblyHierarchical benchmark at {ASSEMBLY} "
                    "(set RHTN_HDDL_BENCHMARKS)")
    domain, problem_file = ASSEMBLY / "domain.hddl", ASSEMBLY / "genericLinearProblem_depth03.hddl"
    # Declared order: each state is checked after all below it (a timeout at 10 s).
    assert solve(load(domain, problem_file, seal_order=False), max_expansions=20_000).status \
        == "out-of-expansions"
    assert verified(load(domain, problem_file), domain, problem_file, tmp_path / "depth03.plan",
                    max_expansions=20_000)
