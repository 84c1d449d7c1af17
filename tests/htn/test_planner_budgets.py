"""The planner's budgets and call errors: checked up front, after every call, and named."""

from __future__ import annotations

import time

import pytest

import rhtn
from rhtn.errors import BudgetExceeded, ConfigError, DomainError


def _counter() -> rhtn.Domain:
    d = rhtn.Domain("counter")
    d.add_action(lambda s, by: s + by, name="inc")
    d.add_method("count_to", lambda s, g: [("inc", 1), ("count_to", g)] if s < g else None)
    d.add_method("count_to", lambda s, g: [] if s == g else None)
    return d


@pytest.mark.parametrize("bad", [float("nan"), -1, 0, 1.5, True, "10"])
def test_find_plan_refuses_a_nonsense_expansion_budget_before_searching(bad):
    with pytest.raises(ConfigError, match="max_expansions must be a whole number >= 1"):
        rhtn.find_plan(_counter(), 0, [("count_to", 3)], max_expansions=bad)


@pytest.mark.parametrize("bad", [float("nan"), 0, -2.0, "1"])
def test_find_plan_refuses_a_nonsense_time_limit_instead_of_ignoring_it(bad):
    with pytest.raises(ConfigError, match="time_limit must be a"):
        rhtn.find_plan(_counter(), 0, [("count_to", 3)], time_limit=bad)


def test_one_slow_method_overruns_the_time_limit_and_no_plan_is_returned():
    d = rhtn.Domain("slow")
    d.add_action(lambda s: s + 1, name="step")

    def ponder(s):
        time.sleep(0.2)
        return [("step",)]

    d.add_method("think", ponder)
    with pytest.raises(BudgetExceeded, match="time_limit=0.05"):
        rhtn.find_plan(d, 0, [("think",)], time_limit=0.05)


def test_one_slow_action_overruns_the_time_limit():
    d = rhtn.Domain("slow")
    d.add_action(lambda s: time.sleep(0.2) or s + 1, name="step")
    with pytest.raises(BudgetExceeded, match="time_limit"):
        rhtn.find_plan(d, 0, [("step",), ("step",)], time_limit=0.05)


def test_a_subtask_with_the_wrong_number_of_arguments_names_the_action_and_its_method():
    d = rhtn.Domain("d")
    d.add_action(lambda s, by: s + by, name="inc")
    d.add_method("go", lambda s: [("inc", 1, 2)], name="twice")
    with pytest.raises(
        DomainError, match=r"action 'inc' cannot take the 2 arguments of \('inc', 1, 2\) "
        r"\(from method 'twice' for \('go',\)\)",
    ):
        rhtn.find_plan(d, 0, [("go",)])


def test_a_task_with_the_wrong_number_of_arguments_names_the_method_it_reached():
    with pytest.raises(DomainError, match=r"method '<lambda>' of 'count_to' cannot take the 0"):
        rhtn.find_plan(_counter(), 0, [("count_to",)])


def test_a_type_error_inside_an_action_body_is_not_disguised():
    d = rhtn.Domain("d")
    d.add_action(lambda s: s + "x", name="bad")
    with pytest.raises(TypeError, match="unsupported operand"):
        rhtn.find_plan(d, 0, [("bad",)])
