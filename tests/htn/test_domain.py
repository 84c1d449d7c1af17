"""Domains: registration, explicit names, and one clear error per malformed part."""

from __future__ import annotations

import pytest

import rhtn
from rhtn.errors import DomainError
from rhtn.htn.domain import Domain


def test_decorators_register_under_the_function_name_or_an_explicit_one():
    d = rhtn.Domain("names")

    @d.action
    def up(state):
        return state

    @d.action("move-down")
    def down(state):
        return state

    @d.method("go", name="navigate-distant")
    def far(state):
        return []

    assert set(d.actions) == {"up", "move-down"}
    assert [m.name for m in d.methods_for("go")] == ["navigate-distant"]


def test_methods_are_tried_in_registration_order():
    d = rhtn.Domain("order")
    d.add_action(lambda s, x: x, name="set")
    d.add_method("t", lambda s: [("set", 1)], name="first")
    d.add_method("t", lambda s: [("set", 2)], name="second")
    assert rhtn.find_plan(d, 0, [("t",)]) == [("set", 1)]


def test_two_domains_do_not_share_anything():
    a, b = rhtn.Domain("a"), rhtn.Domain("b")
    a.add_action(lambda s: s, name="x")
    assert "x" not in b.actions


def test_undeclared_task_error_names_the_task_and_the_method_that_made_it():
    d = rhtn.Domain("typo")
    d.add_method("top", lambda s: [("mvoe",)], name="go")
    with pytest.raises(rhtn.DomainError, match=r"'mvoe'.*method 'go' for \('top',\)"):
        rhtn.find_plan(d, 0, [("top",)])


def test_undeclared_initial_task_error_says_it_came_from_the_initial_list():
    with pytest.raises(rhtn.DomainError, match=r"'nothing'.*the initial task list"):
        rhtn.find_plan(rhtn.Domain("empty"), 0, [("nothing",)])


def test_method_returning_a_tuple_instead_of_a_list_is_named():
    d = rhtn.Domain("bad")
    d.add_action(lambda s: s, name="a")
    d.add_method("top", lambda s: (("a",),), name="tupled")
    with pytest.raises(rhtn.DomainError, match=r"method 'tupled' of 'top' returned"):
        rhtn.find_plan(d, 0, [("top",)])


def test_action_returning_something_other_than_a_state_is_named():
    d = rhtn.Domain("bad")
    d.add_action(lambda s: True, name="oops")
    with pytest.raises(rhtn.DomainError, match=r"action 'oops' returned True"):
        rhtn.find_plan(d, 0, [("oops",)])


@pytest.mark.parametrize("bad", [["up", 3], (3, "up"), (), "up"])
def test_a_task_that_is_not_a_tuple_with_a_string_name_is_refused(bad):
    d = rhtn.Domain("bad")
    d.add_action(lambda s, *a: s, name="up")
    with pytest.raises(rhtn.DomainError, match="not a task"):
        rhtn.find_plan(d, 0, [bad])


def test_a_task_list_that_is_not_a_list_is_refused():
    with pytest.raises(rhtn.DomainError, match="must be a list of tasks"):
        rhtn.find_plan(rhtn.Domain("bad"), 0, ("up", 3)[0])


def test_a_method_returning_a_malformed_subtask_is_named():
    d = rhtn.Domain("bad")
    d.add_method("top", lambda s: [["up"]], name="listy")
    with pytest.raises(rhtn.DomainError, match=r"method 'listy'.*\['up'\].*not a task"):
        rhtn.find_plan(d, 0, [("top",)])


def test_a_name_cannot_be_both_an_action_and_a_compound_task():
    d = rhtn.Domain("clash")
    d.add_action(lambda s: s, name="x")
    with pytest.raises(rhtn.DomainError, match="already an action"):
        d.add_method("x", lambda s: [])


def test_directives_are_checked_by_priority_then_declaration_order():
    d = rhtn.Domain("dirs")
    d.directive("first")(lambda s, a: False)
    d.directive("second")(lambda s, a: False)
    d.directive("urgent", priority=5)(lambda s, a: False)
    assert [x.name for x in d.directives] == ["urgent", "first", "second"]


def test_a_directive_name_is_declared_once():
    d = rhtn.Domain("dirs")
    d.directive("x")(lambda s, a: False)
    with pytest.raises(rhtn.DomainError, match="already has a directive 'x'"):
        d.directive("x")(lambda s, a: False)


def test_an_action_that_is_not_a_function_is_refused_when_added():
    with pytest.raises(DomainError, match="the action 'x' must be a function, not 5"):
        Domain("d").add_action(5, name="x")  # type: ignore[arg-type]


def test_a_method_that_is_not_a_function_is_refused_when_added():
    with pytest.raises(DomainError, match="method of 't' must be a function, not 'nope'"):
        Domain("d").add_method("t", "nope")  # type: ignore[arg-type]


def test_a_second_action_of_the_same_name_is_refused_instead_of_replacing_the_first():
    d = Domain("d")
    d.add_action(lambda s: s, name="go")
    with pytest.raises(DomainError, match="domain 'd' already has an action 'go'"):
        d.add_action(lambda s: s + 1, name="go")


def test_a_copy_shares_the_functions_and_directives_but_grows_apart():
    from rhtn.htn import Directive, Domain

    d = Domain("line", task_formatter=lambda t: "T")
    d.add_action(lambda x: x + 1, name="right")
    d.add_method("go", lambda x, g: [] if x == g else None)
    d.add_directive(Directive("never-3", lambda x, agent: x == 3))
    d.repair_state(lambda disc, s, tasks: None)
    twin = d.copy()
    twin.add_action(lambda x: x, name="stay")
    twin.add_method("go", lambda x, g: [("right",), ("go", g)] if x < g else None)
    assert set(d.actions) == {"right"} and set(twin.actions) == {"right", "stay"}
    assert len(d.methods["go"]) == 1 and len(twin.methods["go"]) == 2
    assert twin.actions["right"] is d.actions["right"] and twin.directives == d.directives
    assert twin.directives is not d.directives and twin.repair_state_fn is d.repair_state_fn
    assert twin.format_task(("go", 1)) == "T" and twin.name == "line"
