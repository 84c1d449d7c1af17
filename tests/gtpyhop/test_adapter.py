"""A GTPyhop domain planned by rhtn's search: GTPyhop 1.0's contracts, item by item."""

from __future__ import annotations

import sys

import pytest

import rhtn
import rhtn.gtpyhop as gtpyhop
from rhtn.errors import DomainError
from rhtn.gtpyhop import Multigoal, State
from rhtn.gtpyhop.adapter import MULTIGOAL, compile_domain, format_item, from_tasks, to_tasks


def move(s, who, to):
    s.loc[who] = to
    return s


def stay(s, who):
    return s  # applicable, changes nothing


def test_an_action_mutates_a_copy_never_the_callers_state(domain):
    domain.declare_actions(move)
    s = State("s", loc={"alice": "home"})
    assert domain.find_plan(s, [("move", "alice", "park")]) == [("move", "alice", "park")]
    assert s.loc == {"alice": "home"}


def test_backtracking_gives_the_next_method_the_state_saved_at_the_choice_point(domain):
    seen = []

    def dead_end(s, who):
        return None

    def via_park(s, who):
        seen.append(dict(s.loc))
        return [("move", who, "park"), ("dead_end", who)]

    def via_station(s, who):
        seen.append(dict(s.loc))
        return [("move", who, "station")]

    domain.declare_actions(move, dead_end)
    domain.declare_task_methods("leave", via_park, via_station)
    plan = domain.find_plan(State("s", loc={"alice": "home"}), [("leave", "alice")])
    assert plan == [("move", "alice", "station")]
    assert seen == [{"alice": "home"}, {"alice": "home"}]


def test_an_action_that_leaves_the_state_unchanged_stays_in_the_plan(domain):
    # GTPyhop 1.0's semantics; GTPyhop 2.0.2 would drop ('stay', 'alice').
    domain.declare_actions(move, stay)
    plan = domain.find_plan(State("s", loc={"alice": "home"}),
                            [("stay", "alice"), ("move", "alice", "park"), ("stay", "alice")])
    assert plan == [("stay", "alice"), ("move", "alice", "park"), ("stay", "alice")]


def test_nothing_to_do_is_the_empty_plan_and_no_plan_is_false(domain):
    domain.declare_actions(move)
    domain.declare_task_methods("noop", lambda s: [])
    s = State("s", loc={"alice": "home"})
    assert domain.find_plan(s, []) == []
    assert domain.find_plan(s, [("noop",)]) == []
    domain.declare_task_methods("never", lambda s: False, lambda s: None)
    assert domain.find_plan(s, [("never",)]) is False


def test_a_unigoal_that_already_holds_tries_no_method(domain):
    calls = []

    def m_walk(s, who, to):
        calls.append((who, to))
        return [("move", who, to)]

    domain.declare_actions(move)
    domain.declare_unigoal_methods("loc", m_walk)
    s = State("s", loc={"alice": "park"})
    assert domain.find_plan(s, [("loc", "alice", "park")]) == []
    assert calls == []


def test_a_unigoal_that_holds_offers_no_alternatives_when_the_search_backtracks(domain):
    calls = []

    def m_walk(s, who, to):
        calls.append((who, to))
        return [("move", who, to)]

    domain.declare_actions(move)
    domain.declare_unigoal_methods("loc", m_walk)
    domain.declare_task_methods("impossible", lambda s: None)
    s = State("s", loc={"alice": "park"})
    assert domain.find_plan(s, [("loc", "alice", "park"), ("impossible",)]) is False
    assert calls == []


def test_unigoal_methods_get_the_argument_and_the_desired_value(domain):
    domain.declare_actions(move)
    domain.declare_unigoal_methods("loc", lambda s, who, to: [("move", who, to)])
    s = State("s", loc={"alice": "home"})
    assert domain.find_plan(s, [("loc", "alice", "park")]) == [("move", "alice", "park")]


def test_a_goal_method_that_misses_its_goal_raises_unless_verification_is_off(domain):
    def m_wrong(s, who, to):
        return [("move", who, "station")]

    domain.declare_actions(move)
    domain.declare_unigoal_methods("loc", m_wrong)
    s = State("s", loc={"alice": "home"})
    with pytest.raises(gtpyhop.GoalNotAchieved, match="m_wrong did not achieve goal loc"):
        domain.find_plan(s, [("loc", "alice", "park")])
    assert gtpyhop.set_verify_goals(False) is True
    assert domain.find_plan(s, [("loc", "alice", "park")]) == [("move", "alice", "station")]


def test_a_multigoal_is_refined_by_the_multigoal_methods_then_verified(domain):
    domain.declare_actions(move)
    domain.declare_unigoal_methods("loc", lambda s, who, to: [("move", who, to)])
    domain.declare_multigoal_methods(gtpyhop.m_split_multigoal)
    s = State("s", loc={"alice": "home", "bob": "home"})
    goal = Multigoal("both", loc={"alice": "park", "bob": "station"})
    assert domain.find_plan(s, [goal]) == [("move", "alice", "park"), ("move", "bob", "station")]


def test_a_multigoal_without_multigoal_methods_cannot_be_achieved(domain):
    domain.declare_actions(move)
    s = State("s", loc={"alice": "home"})
    assert domain.find_plan(s, [Multigoal("g", loc={"alice": "park"})]) is False


def test_a_name_is_an_action_first_then_a_task_then_a_unigoal_as_in_gtpyhop(domain):
    domain.declare_actions(move)
    domain.declare_task_methods("move", lambda s, who, to: [])  # shadowed by the action
    domain.declare_task_methods("loc", lambda s, who, to: [("move", who, "task")])
    domain.declare_unigoal_methods("loc", lambda s, who, to: [("move", who, to)])
    s = State("s", loc={"alice": "home"})
    assert domain.find_plan(s, [("move", "alice", "park")]) == [("move", "alice", "park")]
    assert domain.find_plan(s, [("loc", "alice", "park")]) == [("move", "alice", "task")]


def test_method_results_may_hold_lists_and_tuple_subclasses(domain):
    from collections import namedtuple

    Move = namedtuple("Move", "name who to")
    domain.declare_actions(move)
    domain.declare_task_methods("go", lambda s: [["move", "alice", "park"],
                                                 Move("move", "alice", "home")])
    plan = domain.find_plan(State("s", loc={"alice": "home"}), [("go",)])
    assert plan == [("move", "alice", "park"), ("move", "alice", "home")]


def test_a_method_returning_zero_does_not_apply_and_a_string_is_an_error(domain):
    domain.declare_task_methods("zero", lambda s: 0)
    assert domain.find_plan(State("s"), [("zero",)]) is False
    domain.declare_task_methods("odd", lambda s: "walk")
    with pytest.raises(DomainError, match="returns a list of tasks"):
        domain.find_plan(State("s"), [("odd",)])


def test_an_item_that_is_neither_task_nor_goal_is_refused(domain):
    with pytest.raises(DomainError, match="not an action, task, unigoal or multigoal"):
        domain.find_plan(State("s"), ["walk"])
    with pytest.raises(DomainError, match="neither an action nor a compound task"):
        domain.find_plan(State("s"), [("fly", "alice")])


def test_reserved_task_names_are_refused(domain):
    domain.declare_task_methods(MULTIGOAL, lambda s: [])
    with pytest.raises(DomainError, match="reserves"):
        domain.find_plan(State("s"), [])


def test_a_plan_longer_than_the_recursion_limit_needs_no_recursion(domain):
    def inc(s):
        s.count["n"] += 1
        return s

    domain.declare_actions(inc)
    domain.declare_unigoal_methods("count", lambda s, key, n: [("inc",), ("count", key, n)])
    steps = sys.getrecursionlimit() * 3
    plan = domain.find_plan(State("s", count={"n": 0}), [("count", "n", steps)])
    assert len(plan) == steps


def test_the_compiled_domain_is_an_rhtn_domain_planned_by_rhtns_search(domain):
    domain.declare_actions(move)
    domain.declare_unigoal_methods("loc", lambda s, who, to: [("move", who, to)])
    compiled = compile_domain(domain)
    assert isinstance(compiled, rhtn.Domain)
    s = State("s", loc={"alice": "home"})
    tree = rhtn.decompose(compiled, s, [("loc", "alice", "park")])
    assert tree.plan == [("move", "alice", "park")]
    assert [format_item(r.task) for r in tree.roots] == ["loc(alice, park)"]
    assert tree.roots[0].method == "<lambda>"


def test_the_compiled_domain_is_reused_until_a_declaration_changes(domain):
    domain.declare_actions(move)
    first = domain.compiled()
    assert domain.compiled() is first
    domain.declare_actions(stay)
    assert domain.compiled() is not first
    assert "stay" in domain.compiled().actions


def test_todo_items_convert_to_rhtn_tasks_and_back():
    goal = Multigoal("g", loc={"a": 1})
    tasks = to_tasks([("t", 1), goal, ["u"]], "here")
    assert tasks == [("t", 1), (MULTIGOAL, goal), ("u",)]
    assert from_tasks(tasks) == [("t", 1), goal, ("u",)]
    assert format_item((MULTIGOAL, goal)) == "<Multigoal g>"


def test_a_method_recursing_forever_is_stopped_by_a_budget_not_the_stack(domain):
    from rhtn.errors import BudgetExceeded

    domain.declare_actions(stay)
    domain.declare_task_methods("forever", lambda s: [("stay", "alice"), ("forever",)])
    with pytest.raises(BudgetExceeded):
        gtpyhop.find_plan(State("s", loc={}), [("forever",)], domain=domain,
                          max_expansions=10_000)


def test_a_goal_method_recursing_on_its_goal_adds_no_verification_per_step(domain):
    # GTPyhop would pile up one ('_verify_g', ...) per step; each is redundant with the
    # check the goal's next refinement ends with, so rhtn leaves them out.
    def inc(s):
        s.count["n"] += 1
        return s

    domain.declare_actions(inc)
    domain.declare_unigoal_methods("count", lambda s, key, n: [("inc",), ("count", key, n)])
    tree = rhtn.decompose(domain.compiled(), State("s", count={"n": 0}), [("count", "n", 5)])
    tasks = []
    stack = list(tree.roots)
    while stack:
        node = stack.pop()
        tasks.append(node.task[0])
        stack.extend(node.children)
    assert tasks.count("inc") == 5 and "_verify_g" not in tasks


def test_a_goal_method_that_does_not_recurse_is_still_verified(domain):
    domain.declare_actions(move)
    domain.declare_unigoal_methods("loc", lambda s, who, to: [("move", who, to)])
    tree = rhtn.decompose(domain.compiled(), State("s", loc={"a": "x"}), [("loc", "a", "y")])
    assert [c.task[0] for c in tree.roots[0].children] == ["move", "_verify_g"]
