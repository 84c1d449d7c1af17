"""GTPyhop's actor: plan, execute commands in the world, plan again when one fails."""

from __future__ import annotations

import pytest

import rhtn.gtpyhop as gtpyhop
from rhtn.gtpyhop import State
from rhtn.gtpyhop.commands import execute_command


def step(s, who, to):
    s.loc[who] = to
    return s


def go(s, who, to):
    return [] if s.loc[who] == to else [("step", who, to)]


@pytest.fixture
def travel(domain):
    domain.declare_actions(step)
    domain.declare_task_methods("go", go)
    return domain


def test_the_actor_executes_the_plan_and_returns_the_state_it_reaches(travel):
    s = State("s", loc={"alice": "home"})
    final = gtpyhop.run_lazy_lookahead(s, [("go", "alice", "park")])
    assert final.loc == {"alice": "park"} and s.loc == {"alice": "home"}


def test_an_action_without_a_command_is_executed_by_its_action_model(travel):
    s = State("s", loc={"alice": "home"})
    assert execute_command(travel, s, ("step", "alice", "park")).loc == {"alice": "park"}


def test_a_failed_command_makes_the_actor_plan_again_from_where_it_is(travel):
    attempts = []

    def c_step(s, who, to):
        attempts.append(to)
        if len(attempts) == 1:
            return False  # the world refuses the first time
        s.loc[who] = to
        return s

    travel.declare_commands(c_step)
    final = gtpyhop.run_lazy_lookahead(State("s", loc={"alice": "home"}), [("go", "alice", "park")])
    assert final.loc == {"alice": "park"} and attempts == ["park", "park"]


def test_the_world_may_answer_differently_from_the_model(travel):
    def c_step(s, who, to):
        s.loc[who] = "station" if s.loc[who] == "home" else to  # a detour the model ignores
        return s

    travel.declare_commands(c_step)
    final = gtpyhop.run_lazy_lookahead(State("s", loc={"alice": "home"}), [("go", "alice", "park")])
    assert final.loc == {"alice": "park"}


def test_the_actor_gives_up_after_max_tries_and_returns_where_it_is(travel):
    calls = []

    def c_step(s, who, to):
        calls.append(to)  # and returns None: the command fails every time

    travel.declare_commands(c_step)
    s = State("s", loc={"alice": "home"})
    final = gtpyhop.run_lazy_lookahead(s, [("go", "alice", "park")], max_tries=3)
    assert final.loc == {"alice": "home"} and len(calls) == 3


def test_no_plan_raises_planning_failed(travel):
    travel.declare_task_methods("fly", lambda s, who: False)
    with pytest.raises(gtpyhop.PlanningFailed):
        gtpyhop.run_lazy_lookahead(State("s", loc={"alice": "home"}), [("fly", "alice")])


def test_rebel_options_without_a_policy_are_an_error(travel):
    with pytest.raises(TypeError, match="need a policy"):
        gtpyhop.run_lazy_lookahead(State("s", loc={"alice": "home"}), [], name="robot")
