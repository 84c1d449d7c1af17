"""Unigoal and multigoal semantics: what is achieved, what m_split_multigoal asks for."""

from __future__ import annotations

import pytest

from rhtn.errors import RhtnError
from rhtn.gtpyhop.goals import (
    GoalNotAchieved,
    check_multigoal,
    check_unigoal,
    goals_not_achieved,
    m_split_multigoal,
    unigoal_satisfied,
)
from rhtn.gtpyhop.states import Multigoal, State


def state() -> State:
    return State("s", loc={"alice": "home", "bob": "park"})


def test_a_unigoal_holds_when_the_state_variable_has_the_value():
    assert unigoal_satisfied(state(), "loc", "bob", "park")
    assert not unigoal_satisfied(state(), "loc", "alice", "park")
    assert not unigoal_satisfied(state(), "loc", "carol", "park")  # unknown argument


def test_a_goal_on_a_missing_state_variable_says_how_to_fix_it():
    with pytest.raises(RhtnError, match="state variable 'cash'.*does not exist"):
        unigoal_satisfied(state(), "cash", "alice", 10)


def test_goals_not_achieved_lists_only_the_false_bindings():
    goal = Multigoal("g", loc={"alice": "park", "bob": "park"})
    assert goals_not_achieved(state(), goal) == {"loc": {"alice": "park"}}


def test_m_split_multigoal_asks_for_the_false_goals_then_the_multigoal_again():
    goal = Multigoal("g", loc={"alice": "park", "bob": "park", "carol": "home"})
    assert m_split_multigoal(state(), goal) == [
        ("loc", "alice", "park"), ("loc", "carol", "home"), goal]


def test_m_split_multigoal_has_nothing_to_do_for_an_achieved_multigoal():
    assert m_split_multigoal(state(), Multigoal("g", loc={"bob": "park"})) == []


def test_verification_passes_silently_and_raises_on_an_unachieved_goal():
    assert check_unigoal(state(), "m", "loc", "bob", "park") == []
    with pytest.raises(GoalNotAchieved, match="method m_walk did not achieve goal loc"):
        check_unigoal(state(), "m_walk", "loc", "alice", "park")
    assert check_multigoal(state(), "m", Multigoal("g", loc={"bob": "park"})) == []
    with pytest.raises(GoalNotAchieved, match="still false"):
        check_multigoal(state(), "m", Multigoal("g", loc={"alice": "park"}))
