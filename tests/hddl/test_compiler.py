"""The compiled HDDL problem: exact plans of a hand-written domain, static facts, dejavu."""

from __future__ import annotations

from pathlib import Path

import pytest

import rhtn
from rhtn.hddl import load, parse_domain, parse_problem

FILES = Path(__file__).parent / "files"
COURIER = (FILES / "courier-domain.hddl", FILES / "courier-problem.hddl")


def plan_of(problem: rhtn.hddl.Problem) -> list[str] | None:
    plan = rhtn.find_plan(problem.domain, problem.state, problem.tasks)
    return None if plan is None else [problem.name_task(a) for a in plan]


def test_courier_plan_is_exact():
    # The map:  hq - a - b - c   (p1 at b goes to c; p2 at a goes to a free ?where,
    # and the goal wants it at hq, so ?where = hq is the binding that survives).
    assert plan_of(load(*COURIER)) == [
        "walk hq a", "walk a b", "pick p1 b", "walk b c", "drop p1 c",
        "walk c b", "walk b a", "pick p2 a", "walk a hq", "drop p2 hq",
    ]


def test_static_predicates_stay_out_of_the_state():
    problem = load(*COURIER)
    assert "road" not in problem.layout.table
    assert set(problem.layout.table) == {"at", "here", "holding", "free"}
    assert len(problem.state.tables()) == 4


def test_facts_names_every_fact_of_a_state():
    problem = load(*COURIER)
    facts = {(a.predicate, a.args) for a in problem.facts()}
    assert ("road", ("hq", "a")) in facts and ("here", ("hq",)) in facts
    assert len(facts) == 11


def test_recursive_tasks_are_marked_for_revisit_pruning():
    assert load(*COURIER).domain.revisit_tasks == {"goto"}
    assert load(*COURIER).domain.remember_visits
    assert load(*COURIER, dejavu=False).domain.revisit_tasks == frozenset()
    assert not load(*COURIER, memo=False).domain.remember_visits


def test_without_dejavu_the_walk_back_and_forth_never_ends():
    problem = load(*COURIER, dejavu=False)
    with pytest.raises(rhtn.BudgetExceeded):
        rhtn.find_plan(problem.domain, problem.state, problem.tasks, max_expansions=20_000)


def test_an_unreachable_goal_exhausts_the_search():
    text = (FILES / "courier-problem.hddl").read_text().replace("(at p2 hq)", "(at cart c)")
    domain = parse_domain((FILES / "courier-domain.hddl").read_text())
    assert plan_of(parse_problem(text, domain)) is None


def test_the_online_agent_decides_on_a_compiled_problem():
    # Online, each decision commits to the first applicable action; only the first one is
    # pinned here, since without lookahead the courier may walk back and forth.
    problem = load(*COURIER)
    agent = rhtn.Agent(problem.domain, rhtn.Compliant(), name="courier", tasks=problem.tasks)
    decision = agent.decide(problem.state)
    assert decision.action is not None
    assert problem.name_task(decision.action) == "walk hq a"


def test_a_file_that_cannot_be_read_is_an_hddl_error(tmp_path):
    with pytest.raises(rhtn.hddl.HDDLError, match="cannot read the file"):
        load(tmp_path / "missing.hddl", COURIER[1])


@pytest.mark.parametrize("switch", ["first_action", "static_subtasks", "memo"])
def test_pruning_switches_change_the_work_not_the_plan(switch: str):
    # Checking a precondition earlier only drops bindings under which the action would
    # fail anyway: depth-first search finds the same first plan.
    assert plan_of(load(*COURIER, **{switch: False})) == plan_of(load(*COURIER))


@pytest.mark.parametrize("switch", ["static_predicates", "index_static"])
def test_storage_switches_change_the_work_not_the_plan(switch: str):
    problem = load(*COURIER, **{switch: False})
    assert plan_of(problem) == plan_of(load(*COURIER))
    if switch == "static_predicates":
        assert "road" in problem.layout.table


def test_a_states_hash_follows_its_facts_whatever_the_path():
    # Two walks that end where they began give a state equal to the first, hash included.
    problem = load(*COURIER)
    apply = problem.domain.apply
    hq, a = problem.objects.index("hq"), problem.objects.index("a")
    back = apply(apply(problem.state, ("walk", hq, a)), ("walk", a, hq))
    assert back == problem.state and hash(back) == hash(problem.state)
    assert hash(apply(problem.state, ("walk", hq, a))) != hash(problem.state)
