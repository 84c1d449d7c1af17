"""GTPyhop's module API: the current domain, declarations, settings, printing, threads."""

from __future__ import annotations

import threading
import time

import pytest

import rhtn.gtpyhop as gtpyhop
from rhtn.errors import DomainError
from rhtn.gtpyhop import State


def walk(s, who, to):
    s.loc[who] = to
    return s


def test_a_new_domain_becomes_current_and_receives_the_declarations():
    d = gtpyhop.Domain("travel")
    assert gtpyhop.current_domain is d and gtpyhop.get_current_domain() is d
    gtpyhop.declare_actions(walk)
    gtpyhop.declare_task_methods("go", lambda s, who, to: [("walk", who, to)])
    assert list(d._action_dict) == ["walk"] and list(d._task_method_dict) == ["go"]
    assert gtpyhop.find_plan(State("s", loc={"a": "x"}), [("go", "a", "y")]) == [
        ("walk", "a", "y")]


def test_assigning_the_module_attribute_changes_the_current_domain():
    first = gtpyhop.Domain("first")
    gtpyhop.Domain("second")
    gtpyhop.current_domain = first
    assert gtpyhop.get_current_domain() is first


def test_assigning_gtpyhop_verbose_sets_the_verbose_level():
    gtpyhop.verbose = 2
    assert gtpyhop.get_verbose_level() == 2 and gtpyhop.verbose == 2
    with pytest.raises(ValueError):
        gtpyhop.verbose = 7


def test_declaring_twice_adds_a_method_once(domain):
    def m(s):
        return []

    gtpyhop.declare_task_methods("t", m, m)
    gtpyhop.declare_task_methods("t", m)
    gtpyhop.declare_unigoal_methods("loc", m, m)
    gtpyhop.declare_multigoal_methods(m, m)
    assert domain._task_method_dict["t"] == [m]
    assert domain._unigoal_method_dict["loc"] == [m]
    assert domain._multigoal_method_list == [m]


def test_pyhop_names_are_the_same_declarations(domain):
    gtpyhop.declare_operators(walk)
    gtpyhop.declare_methods("go", lambda s, who, to: [("walk", who, to)])
    assert gtpyhop.pyhop(State("s", loc={"a": "x"}), [("go", "a", "y")]) == [("walk", "a", "y")]


def test_find_domain_by_name_finds_the_first_live_domain_of_that_name():
    original = gtpyhop.Domain("same name")
    gtpyhop.Domain("same name")  # GTPyhop's blocks examples do this in their main()
    assert gtpyhop.find_domain_by_name("same name") is original
    assert gtpyhop.is_domain_created("same name")
    assert gtpyhop.find_domain_by_name("no such domain") is None


def test_a_domain_copy_has_the_declarations_but_does_not_become_current(domain):
    gtpyhop.declare_actions(walk)
    other = domain.copy("twin")
    assert gtpyhop.current_domain is domain
    assert other._action_dict == domain._action_dict and other.__name__ == "twin"


def test_declaring_without_any_domain_says_to_create_one():
    gtpyhop.set_current_domain(None)
    with pytest.raises(DomainError, match="create one with Domain"):
        gtpyhop.declare_actions(walk)


def test_two_threads_planning_in_two_domains_get_their_own_plans():
    # Both domains declare a task 'go' and an action 'step'; each thread makes its own
    # domain current and plans many times while the other does the same.
    def make(name, size):
        d = gtpyhop.Domain(name)

        def step(s):
            s.n["x"] += size
            return s

        def go(s, goal):
            time.sleep(0)  # let the other thread run in the middle of a search
            return [("step",), ("go", goal)] if s.n["x"] < goal else []

        d.declare_actions(step)
        d.declare_task_methods("go", go)
        return d

    domains = {"ones": make("ones", 1), "tens": make("tens", 10)}
    expected = {"ones": [("step",)] * 50, "tens": [("step",)] * 5}
    barrier = threading.Barrier(2)
    results: dict[str, list] = {"ones": [], "tens": []}

    def worker(name):
        gtpyhop.set_current_domain(domains[name])
        barrier.wait()
        for _ in range(40):
            results[name].append(gtpyhop.find_plan(State("s", n={"x": 0}), [("go", 50)]))
            assert gtpyhop.current_domain is domains[name]

    threads = [threading.Thread(target=worker, args=(n,)) for n in domains]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for name, plans in results.items():
        assert len(plans) == 40 and all(p == expected[name] for p in plans), name


def test_find_plan_keeps_the_domain_it_started_with_if_the_current_one_changes(domain):
    other = gtpyhop.Domain("other")
    other.declare_actions(walk)

    def switching(s, who, to):
        gtpyhop.set_current_domain(other)  # a method misbehaving mid-search
        return [("walk", who, to)]

    domain.declare_actions(walk)
    domain.declare_task_methods("go", switching)
    gtpyhop.set_current_domain(domain)
    assert gtpyhop.find_plan(State("s", loc={"a": "x"}), [("go", "a", "y")]) == [
        ("walk", "a", "y")]


def test_a_thread_that_chose_no_domain_sees_the_last_one_chosen():
    d = gtpyhop.Domain("shared")
    seen = []
    t = threading.Thread(target=lambda: seen.append(gtpyhop.get_current_domain()))
    t.start()
    t.join()
    assert seen == [d]


def test_find_plan_can_name_its_domain_instead_of_using_the_current_one(domain):
    domain.declare_actions(walk)
    gtpyhop.Domain("elsewhere")
    assert gtpyhop.find_plan(State("s", loc={"a": "x"}), [("walk", "a", "y")],
                             domain=domain) == [("walk", "a", "y")]


def test_verbose_levels_print_problem_and_result_then_the_tree_then_each_step(domain, capsys):
    domain.declare_actions(walk)
    domain.declare_task_methods("go", lambda s, who, to: [("walk", who, to)])
    s = State("s0", loc={"a": "x"})
    for level in (0, 1, 2, 3):
        gtpyhop.set_verbose_level(level)
        capsys.readouterr()
        gtpyhop.find_plan(s, [("go", "a", "y")])
        out = capsys.readouterr().out
        assert ("FP> find_plan, verbose=" in out) == (level >= 1)
        assert ("todo_list = [go(a, y)]" in out) == (level >= 1)
        assert ("go(a, y)  [<lambda>]" in out) == (level >= 2)
        assert ("FP> action ('walk', 'a', 'y'): applied" in out) == (level == 3)


def test_planning_strategies_that_do_not_backtrack_are_refused_with_a_warning():
    assert gtpyhop.get_recursive_planning() is True
    gtpyhop.set_recursive_planning(True)
    gtpyhop.set_recursive_planning("iterative_dfs_backtracking")
    with pytest.warns(UserWarning, match="always plans with full backtracking"):
        gtpyhop.set_recursive_planning(False)
    with pytest.raises(ValueError):
        gtpyhop.set_recursive_planning("breadth_first")


def test_print_domain_lists_actions_commands_and_methods(domain, capsys):
    def c_walk(s, who, to):
        return walk(s, who, to)

    gtpyhop.declare_actions(walk)
    gtpyhop.declare_commands(c_walk)
    gtpyhop.declare_unigoal_methods("loc", lambda s, who, to: [("walk", who, to)])
    gtpyhop.print_domain()
    out = capsys.readouterr().out
    assert "-- Actions: walk" in out and "-- Commands: c_walk" in out
    assert "loc                <lambda>" in out
