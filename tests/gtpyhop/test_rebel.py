"""Directives and R-HTN agents on GTPyhop domains (Algorithm 1 on top of an unchanged domain).

The worked example: GTPyhop's own ``simple_htn`` travel domain, imported unchanged from
gtpyhop-examples, gets one directive, ``no_taxi`` (Alice must never sit in a taxi), and
one repair (walk instead). The Compliant agent takes the taxi as GTPyhop would; the
Nonadaptive one refuses before calling the taxi and stays home; the Adaptive one walks
to the park.
"""

from __future__ import annotations

import contextlib
import io
import json
import random

import pytest

import rhtn.gtpyhop as gtpyhop
from rhtn import Adaptive, Compliant, Nonadaptive, Repair, TraceWriter
from rhtn.errors import DomainError
from rhtn.gtpyhop import Multigoal, State
from rhtn.gtpyhop.rebel import ABANDONED, ACHIEVED, FAILED, GAVE_UP


@pytest.fixture(scope="module")
def simple_htn():
    """GTPyhop's simple_htn example module, its ``import gtpyhop`` bound to rhtn.gtpyhop."""
    pytest.importorskip("gtpyhop.examples")
    with contextlib.redirect_stdout(io.StringIO()):
        return gtpyhop.import_unchanged("gtpyhop.examples.simple_htn")


@pytest.fixture
def travel(simple_htn):
    """A copy of simple_htn's domain (unchanged) with the no_taxi directive and a repair."""
    d = simple_htn.the_domain.copy("simple_htn with a directive")
    gtpyhop.set_current_domain(d)

    def in_taxi(state):
        where = state.loc["alice"]
        return where if where.startswith("taxi") else None

    gtpyhop.declare_directive("no_taxi", in_taxi, description="Alice never sits in a taxi")

    def walk_instead(discrepancy, state, todo_list):
        here, there = state.loc["alice"], todo_list[-1][-1]
        if here.startswith("taxi"):
            return None  # already in a taxi: no walking alternative from here
        walk = ("walk", "alice", here, there)
        rest = [t for t in todo_list if t[0] not in ("call_taxi", "ride_taxi", "pay_driver")]
        return Repair([walk, *rest], replacement=walk, note=f"walking from {here} to {there}")

    gtpyhop.declare_repairs(repair_state=walk_instead, repair_effect=walk_instead)
    random.seed(3)  # c_call_taxi fails with probability 1/2
    return d


def test_compliant_agent_takes_the_taxi_as_gtpyhop_would(travel, simple_htn):
    with contextlib.redirect_stdout(io.StringIO()):
        run = gtpyhop.rebel_lookahead(simple_htn.state0, [("travel", "alice", "park")],
                                      policy=Compliant())
    assert run.status == ACHIEVED and run.state.loc["alice"] == "park"
    assert run.actions[-2:] == [("ride_taxi", "alice", "park"), ("pay_driver", "alice", "park")]
    assert run.state.cash["alice"] == 14.5


def test_nonadaptive_agent_refuses_to_call_the_taxi_and_stays_home(travel, simple_htn):
    run = gtpyhop.rebel_lookahead(simple_htn.state0, [("travel", "alice", "park")],
                                  policy=Nonadaptive(), name="alice")
    assert run.status == ABANDONED and run.actions == []
    assert run.state.loc["alice"] == "home_a"
    (decision,) = run.decisions
    (event,) = decision.events
    assert event.kind == "projected" and event.directive == "no_taxi"
    assert event.action == ("call_taxi", "alice", "home_a") and event.witness == "taxi1"
    assert "agent alice refused call_taxi(alice, home_a)" in run.explain()


def test_adaptive_agent_repairs_its_todo_list_and_walks_to_the_park(travel, simple_htn):
    run = gtpyhop.rebel_lookahead(simple_htn.state0, [("travel", "alice", "park")],
                                  policy=Adaptive(), name="alice")
    assert run.status == ACHIEVED
    assert run.actions == [("walk", "alice", "home_a", "park")]
    assert run.state.loc["alice"] == "park" and run.state.cash["alice"] == 20
    first = run.decisions[0]
    assert first.events[0].response == "repaired"
    assert "took walk(alice, home_a, park) instead, walking from home_a to park" in run.explain()


def test_run_lazy_lookahead_with_a_policy_acts_as_an_rhtn_agent(travel, simple_htn):
    final = gtpyhop.run_lazy_lookahead(simple_htn.state0, [("travel", "alice", "park")],
                                       policy=Adaptive())
    assert final.loc["alice"] == "park" and final.cash["alice"] == 20


def test_an_immediate_d_discrepancy_goes_to_repair_state(travel, simple_htn):
    calls = []

    def note_and_abandon(discrepancy, state, todo_list):
        calls.append((discrepancy.kind, todo_list[0]))
        return None

    gtpyhop.declare_repairs(repair_state=note_and_abandon)
    in_taxi = simple_htn.state0.copy()
    in_taxi.loc["alice"] = "taxi1"
    in_taxi.loc["taxi1"] = "home_a"
    todo = [("ride_taxi", "alice", "park"), ("pay_driver", "alice", "park")]
    run = gtpyhop.rebel_lookahead(in_taxi, todo, policy=Adaptive())
    assert run.status == ABANDONED
    assert calls == [("immediate", ("ride_taxi", "alice", "park"))]


def test_decisions_go_to_a_trace_one_json_line_each(travel, simple_htn):
    out = io.StringIO()
    run = gtpyhop.rebel_lookahead(simple_htn.state0, [("travel", "alice", "park")],
                                  policy=Adaptive(), trace=TraceWriter(out))
    header, *lines = [json.loads(line) for line in out.getvalue().splitlines()]
    assert header["type"] == "episode"  # the writer's header, so rhtn explain reads it
    assert len(lines) == len(run.decisions) == 2
    assert lines[0]["action"] == ["walk", "alice", "home_a", "park"]
    assert lines[1]["status"] == "idle"


def test_an_adaptive_agent_needs_both_repairs(domain):
    gtpyhop.declare_directive("never", lambda s: False)
    with pytest.raises(DomainError, match="repair_state"):
        gtpyhop.rebel_agent([], Adaptive())


def test_a_directive_name_is_declared_once(domain):
    gtpyhop.declare_directive("d", lambda s: False)
    with pytest.raises(DomainError, match="already has a directive"):
        gtpyhop.declare_directive("d", lambda s: False)


# -- a small grid with a puddle that drifts: the world moves on its own --------------


def move(s, dx, dy):
    x, y = s.at["robot"]
    s.at["robot"] = (x + dx, y + dy)
    return s


def toward(s, who, goal):
    """A step that reduces the vertical distance first, then the horizontal one."""
    (x, y), (gx, gy) = s.at[who], goal
    if (x, y) == goal:
        return []
    if y != gy:
        return [("move", 0, 1 if gy > y else -1), ("at", who, goal)]
    return [("move", 1 if gx > x else -1, 0), ("at", who, goal)]


@pytest.fixture
def grid(domain):
    domain.declare_actions(move)
    domain.declare_unigoal_methods("at", toward)

    def wet(s, agent):
        return s.at["robot"] if s.at["robot"] in s.puddles["cells"] else None

    gtpyhop.declare_directive("dry", wet, description="the robot stays out of puddles")

    def sidestep(discrepancy, s, todo_list):
        x, y = s.at["robot"]
        goal = next(t[2] for t in todo_list if t[0] == "at")
        options = []
        for dx, dy in ((-1, 0), (1, 0), (0, -1), (0, 1)):  # ties: sideways first
            cell = (x + dx, y + dy)
            if cell not in s.puddles["cells"]:
                options.append((abs(goal[0] - cell[0]) + abs(goal[1] - cell[1]), ("move", dx, dy)))
        if not options:
            return None
        best = min(options, key=lambda o: o[0])[1]
        return Repair([best, *todo_list[1:]], replacement=best, alternatives=options)

    gtpyhop.declare_repairs(repair_state=sidestep, repair_effect=sidestep)
    return domain


def test_adaptive_robot_steps_around_a_puddle_that_drifts_into_its_way(grid):
    # . R .       R starts at (1, 0) and wants (1, 3); after its first step a puddle
    # . . .       drifts onto (1, 2), right below it; it sidesteps and goes on.
    # . ~ .
    # . G .
    def drift(s):
        s.puddles["cells"] = frozenset({(1, 2)})
        return s

    start = State("s", at={"robot": (1, 0)}, puddles={"cells": frozenset()})
    run = gtpyhop.rebel_lookahead(start, [("at", "robot", (1, 3))], policy=Adaptive(),
                                  dynamics=drift, max_steps=20)
    assert run.status == ACHIEVED and run.state.at["robot"] == (1, 3)
    assert (1, 2) not in [_replay(start, run.actions[:i]) for i in range(len(run.actions) + 1)]
    assert run.actions[0] == ("move", 0, 1) and len(run.actions) == 5
    refused = [e for d in run.decisions for e in d.events]
    assert refused and refused[0].action == ("move", 0, 1) and refused[0].kind == "projected"


def _replay(state, actions):
    for a in actions:
        state = move(state.copy(), *a[1:])
    return state.at["robot"]


def test_a_goal_the_world_did_not_deliver_is_posted_again_online(grid):
    slips = []

    def c_move(s, dx, dy):
        if not slips:  # the first command slips sideways
            slips.append((dx, dy))
            dx, dy = 1, 0
        return move(s, dx, dy)

    grid.declare_commands(c_move)
    start = State("s", at={"robot": (0, 0)}, puddles={"cells": frozenset()})
    run = gtpyhop.rebel_lookahead(start, [("at", "robot", (0, 1))], policy=Compliant())
    assert run.status == ACHIEVED and run.state.at["robot"] == (0, 1)
    assert run.actions == [("move", 0, 1), ("move", 0, 1), ("move", -1, 0)]


def test_failed_commands_restart_the_todo_list_until_max_tries(grid):
    grid.declare_commands(lambda s, dx, dy: None)
    grid._command_dict["c_move"] = grid._command_dict.pop("<lambda>")
    start = State("s", at={"robot": (0, 0)}, puddles={"cells": frozenset()})
    run = gtpyhop.rebel_lookahead(start, [("at", "robot", (0, 2))], policy=Compliant(),
                                  max_tries=3)
    assert run.status == GAVE_UP and run.tries == 3 and len(run.failed_commands) == 3
    assert run.actions == [] and run.state.at["robot"] == (0, 0)


def test_an_unplannable_todo_list_fails_and_run_lazy_lookahead_raises(grid):
    grid.declare_task_methods("teleport", lambda s: None)
    start = State("s", at={"robot": (0, 0)}, puddles={"cells": frozenset()})
    assert gtpyhop.rebel_lookahead(start, [("teleport",)], policy=Compliant()).status == FAILED
    with pytest.raises(gtpyhop.PlanningFailed):
        gtpyhop.run_lazy_lookahead(start, [("teleport",)], policy=Compliant())


def test_repairs_see_and_return_multigoals_in_gtpyhop_form(grid):
    grid.declare_multigoal_methods(gtpyhop.m_split_multigoal)
    seen = []

    def inspect(discrepancy, s, todo_list):
        seen.append([type(t).__name__ for t in todo_list])
        return Repair([("move", 1, 0), *todo_list[1:]])

    gtpyhop.declare_repairs(repair_state=inspect, repair_effect=inspect)
    start = State("s", at={"robot": (0, 0)}, puddles={"cells": frozenset({(0, 1)})})
    goal = Multigoal("there", at={"robot": (1, 1)})
    agent = gtpyhop.rebel_agent([goal], Adaptive())
    assert agent.todo_list == [goal]
    decision = agent.decide(start)
    assert decision.action == ("move", 1, 0)
    assert seen and "Multigoal" in seen[0] and "_multigoal" not in str(seen)


def test_an_agent_recursing_on_its_goal_keeps_a_short_todo_list(grid):
    agent = gtpyhop.rebel_agent([("at", "robot", (0, 30))], Compliant())
    state = State("s", at={"robot": (0, 0)}, puddles={"cells": frozenset()})
    for tick in range(30):
        decision = agent.decide(state, tick)
        state = move(state.copy(), *decision.action[1:])
        assert len(agent.tasks) <= 2, agent.tasks
    assert state.at["robot"] == (0, 30) and agent.decide(state).status == "idle"


def test_the_trace_names_multigoals_as_gtpyhop_prints_them(grid):
    grid.declare_multigoal_methods(gtpyhop.m_split_multigoal)
    out = io.StringIO()
    start = State("s", at={"robot": (0, 0)}, puddles={"cells": frozenset()})
    goal = Multigoal("corner", at={"robot": (0, 1)})
    gtpyhop.rebel_lookahead(start, [goal], policy=Compliant(), trace=TraceWriter(out))
    first = json.loads(out.getvalue().splitlines()[1])  # after the header
    assert first["chain"][0][0] == ["_multigoal", "<Multigoal corner>"]
    assert "for <Multigoal corner>" in first["sentence"]
