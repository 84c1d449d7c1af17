"""Goal checkpoints between the top-level tasks: a branch ends as soon as a goal literal
is false that no later top-level task can make true, never where a later task can."""

from __future__ import annotations

from pathlib import Path

from rhtn.hddl import load, parse_domain, parse_problem
from rhtn.hddl.checkpoints import effect_patterns
from rhtn.hddl.plan_writer import plan_text
from rhtn.hddl.search import SOLVED, solve
from rhtn.hddl.verify import verify_files

FILES = Path(__file__).parent / "files"
DOMAIN = FILES / "lamps-domain.hddl"
PROBLEM = FILES / "lamps-problem.hddl"

LAMPS_PLAN = """\
==>
0 switch-on a
1 nop
2 switch-off b
3 switch-off c
4 switch-off d
root 5 6 7 8 9
5 light a -> m-light 0
6 tidy a -> m-tidy-keep 1
7 tidy b -> m-tidy-off 2
8 tidy c -> m-tidy-off 3
9 tidy d -> m-tidy-off 4
<==
"""


def test_effect_patterns_name_the_tasks_own_parameters():
    patterns = effect_patterns(parse_domain(DOMAIN.read_text()))
    assert patterns["light"] == {("on", True, (0,))}
    assert patterns["tidy"] == {("on", False, (0,))}
    assert patterns["nop"] == frozenset()


def test_a_goal_fact_nothing_later_restores_ends_the_branch_at_once(tmp_path: Path):
    # Switching a off while tidying it leaves (on a) false with only tidy b, c, d to
    # come: without checkpoints every way of tidying them is tried first.
    plain = solve(load(DOMAIN, PROBLEM, checkpoints=False))
    problem = load(DOMAIN, PROBLEM)
    checked = solve(problem)
    assert plain.status == checked.status == SOLVED
    assert (plain.expansions, checked.expansions) == (50, 19)
    assert checked.decomposition is not None
    text = plan_text(problem, checked.decomposition)
    assert text == LAMPS_PLAN  # no checkpoint in the plan, the same plan as without
    out = tmp_path / "lamps.plan"
    out.write_text(text)
    assert verify_files(str(DOMAIN), str(PROBLEM), str(out)).valid


def test_a_goal_fact_a_later_task_can_restore_is_not_required():
    text = PROBLEM.read_text().replace("(tidy b) (tidy c) (tidy d)", "(light a)")
    problem = parse_problem(text, parse_domain(DOMAIN.read_text()))
    outcome = solve(problem)
    assert outcome.decomposition is not None
    assert [problem.name_task(a) for a in outcome.decomposition.plan] == [
        "switch-on a", "switch-off a", "switch-on a"]
