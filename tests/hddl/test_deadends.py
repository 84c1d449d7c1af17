"""Dead ends: a goal literal that no action still to come can make true cuts the branch."""

from __future__ import annotations

from pathlib import Path

import pytest

import rhtn
from rhtn.cli import main
from rhtn.hddl import load, parse_domain, parse_problem
from rhtn.hddl.deadends import compile_dead_end, tail_tasks, task_needs
from rhtn.hddl.suite import default_root

IPC = default_root(Path(__file__).resolve().parents[2])

# A miniature of Multiarm-Blocksworld: `arrange` loops; `shuffle` (tried first) may take
# a placed item out again, and `put` forgets the item's (todo ?i ?s) token, which no
# action adds back, before inserting it: an item taken out can never go back in.
SLOTS = """
(define (domain slots)
  (:requirements :typing :hierarchy :negative-preconditions :universal-preconditions)
  (:types item slot)
  (:predicates (todo ?i - item ?s - slot) (in ?i - item ?s - slot) (out ?i - item)
               (done ?i - item))
  (:task arrange :parameters ())
  (:task put :parameters (?i - item ?s - slot))
  (:method shuffle
    :parameters (?i - item ?s - slot)
    :task (arrange)
    :precondition (in ?i ?s)
    :ordered-subtasks (and (take ?i ?s) (arrange)))
  (:method place
    :parameters (?i - item ?s - slot)
    :task (arrange)
    :precondition (and (out ?i) (todo ?i ?s))
    :ordered-subtasks (and (put ?i ?s) (arrange)))
  (:method finish
    :parameters ()
    :task (arrange)
    :precondition (forall (?i - item) (done ?i))
    :ordered-subtasks ())
  (:method m-put
    :parameters (?i - item ?s - slot)
    :task (put ?i ?s)
    :ordered-subtasks (and (forget ?i ?s) (insert ?i ?s)))
  (:action forget
    :parameters (?i - item ?s - slot)
    :precondition (todo ?i ?s)
    :effect (not (todo ?i ?s)))
  (:action insert
    :parameters (?i - item ?s - slot)
    :precondition (out ?i)
    :effect (and (in ?i ?s) (not (out ?i)) (done ?i)))
  (:action take
    :parameters (?i - item ?s - slot)
    :precondition (in ?i ?s)
    :effect (and (out ?i) (not (in ?i ?s)))))
"""

PROBLEM = """
(define (problem three) (:domain slots)
  (:objects i1 i2 i3 - item s1 s2 s3 - slot)
  (:htn :ordered-subtasks (arrange))
  (:init (out i1) (out i2) (out i3) (todo i1 s1) (todo i2 s2) (todo i3 s3))
  (:goal (and (in i1 s1) (in i2 s2) (in i3 s3))))
"""

PLAN = ["forget i1 s1", "insert i1 s1", "forget i2 s2", "insert i2 s2", "forget i3 s3",
        "insert i3 s3"]


def run(problem: rhtn.hddl.Problem) -> tuple[list[str], int]:
    found = rhtn.decompose(problem.domain, problem.state, problem.tasks)
    assert found is not None
    return [problem.name_task(a) for a in found.plan], found.expansions


def test_needs_follow_an_action_up_to_the_method_that_introduces_it():
    domain = parse_domain(SLOTS)
    problem = parse_problem(PROBLEM, domain)
    needs = task_needs(domain, problem.model)
    # insert (in m-put, no precondition) comes from put, which only `place` introduces,
    # where (todo ?i ?s) must hold: positions 0 and 1 of insert's own arguments.
    assert needs["insert"] == ((("todo", True, (0, 1)),),)
    assert needs["put"] == ((("todo", True, (0, 1)),),)
    # forget needs (todo ?i ?s) twice over (its own precondition and put's): once here.
    assert needs["forget"] == ((("todo", True, (0, 1)),),)
    assert needs["take"] is None  # nothing monotone: shuffle needs only (in ?i ?s)
    assert needs["arrange"] is None  # a top-level task


def test_only_a_task_that_ends_its_methods_is_a_tail_task():
    # put comes first in `place` (its forget may have run while insert still waits), so
    # the check never runs inside it.
    domain = parse_domain(SLOTS)
    assert tail_tasks(domain, parse_problem(PROBLEM, domain).model) == {"arrange"}


def test_an_item_taken_out_is_a_dead_end():
    domain = parse_domain(SLOTS)
    problem = parse_problem(PROBLEM, domain, dead_ends=False)
    dead = compile_dead_end(domain, problem.model, problem.layout)
    assert dead is not None
    assert not dead(problem.state)  # every item still has its token
    state = problem.state
    for name in ("forget i1 s1", "insert i1 s1", "take i1 s1"):
        action, *args = name.split()
        state = problem.domain.actions[action](
            state, *(problem.layout.object_id[a] for a in args))
        assert state is not None
    assert dead(state)  # (in i1 s1) is false, and so is the (todo i1 s1) insert needs


def test_the_check_keeps_the_plan_and_cuts_the_search():
    domain = parse_domain(SLOTS)
    plan, expansions = run(parse_problem(PROBLEM, domain))
    plan_without, expansions_without = run(parse_problem(PROBLEM, domain, dead_ends=False))
    assert plan == plan_without == PLAN
    assert (expansions, expansions_without) == (50, 343)


def test_a_goal_an_unguarded_action_can_reach_is_never_checked():
    # With put also a top-level task, insert may run without `place`'s (todo ?i ?s).
    domain = parse_domain(SLOTS)
    text = PROBLEM.replace("(:htn :ordered-subtasks (arrange))",
                           "(:htn :ordered-subtasks (and (arrange) (put i1 s1)))")
    problem = parse_problem(text, domain, dead_ends=False)
    assert compile_dead_end(domain, problem.model, problem.layout) is None


def test_a_guard_with_an_open_argument_is_looked_for_in_the_state():
    # With put taking the item only, insert's slot is m-put's own: insert needs some
    # (todo ?i ?s) left for its item, whatever the slot.
    text = (SLOTS.replace("(:task put :parameters (?i - item ?s - slot))",
                          "(:task put :parameters (?i - item))")
            .replace(":task (put ?i ?s)", ":task (put ?i)")
            .replace("(and (put ?i ?s) (arrange))", "(and (put ?i) (arrange))"))
    domain = parse_domain(text)
    problem = parse_problem(PROBLEM, domain, dead_ends=False)
    assert task_needs(domain, problem.model)["insert"] == ((("todo", True, (0, None)),),)
    dead = compile_dead_end(domain, problem.model, problem.layout)
    assert dead is not None and not dead(problem.state)
    state = problem.state
    for name in ("forget i1 s1", "insert i1 s1", "take i1 s1"):
        action, *args = name.split()
        state = problem.domain.actions[action](
            state, *(problem.layout.object_id[a] for a in args))
    assert dead(state)
    plan, expansions = run(parse_problem(PROBLEM, domain))
    plan_without, expansions_without = run(problem)
    assert plan == plan_without == PLAN
    assert (expansions, expansions_without) == (50, 353)


def test_multiarm_pfile_02_010_is_planned_and_verified(tmp_path: Path) -> None:
    # Without the check its depth-first search ran 2.7 M expansions in 30 s without a plan
    # (a finished block unstacked again can never be stacked back: its goal_on is gone).
    folder = IPC / "Multiarm-Blocksworld"
    if not folder.is_dir():
        pytest.skip(f"no IPC total-order benchmarks at {IPC} (set RHTN_HDDL_BENCHMARKS)")
    files = [str(folder / "domain.hddl"), str(folder / "pfile_02_010.hddl")]
    problem = load(*files)
    found = rhtn.decompose(problem.domain, problem.state, problem.tasks,
                           max_expansions=20_000)
    assert found is not None
    plan = tmp_path / "pfile_02_010.plan"
    assert main(["plan", *files, "--out", str(plan)]) == 0
    assert main(["verify", *files, str(plan)]) == 0
