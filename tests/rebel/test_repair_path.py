"""The repair path (a decision that meets a D-discrepancy) when nobody keeps its record.

``Agent.decide_action`` builds no event, writes no violation phrase, and tells the repair
that nobody reads its note; ``Agent.decide`` keeps all of it. Both take the same decision.
"""

from __future__ import annotations

import pytest

import rhtn
from repair_loops import flip_agent
from rhtn import run_episode
from rhtn.errors import DomainError
from rhtn.rebel.decision import ABANDONED, ACTED
from rhtn.rebel.directives import PROJECTED, Discrepancy
from rhtn.rebel.repairs import Abandon, Repair, as_response
from rhtn.worlds import from_ascii, play
from rhtn.worlds.navigation import steer_around

# Agent 0 heads down for pink ("a") straight through a red zone; left and right are as close.
SPLIT = """
.  S0 .
.  #  .
.  a  .
"""

# Agent 0 is walled in by red zones on all four sides.
BOXED = """
.  #  .
#  S0 #
.  #  a
"""


def _agent(picture, policy="adaptive", **settings):
    world = from_ascii("oreschu", picture, zone_size=1, zone_gap=0, **settings)
    goal = world.state.goals[0]
    return rhtn.Agent(world.domain, policy, name=0, tasks=[("reach", 0, goal)]), world.state


def test_decide_and_decide_action_take_the_same_hand_checked_repair():
    kept, state = _agent(SPLIT)
    fast, _ = _agent(SPLIT)
    decision = kept.decide(state)
    # Down enters the zone at (1, 1); up is off the map; left and right both end 3 steps
    # from pink, and left comes first in the order up, down, left, right.
    assert (decision.status, decision.action) == (ACTED, ("left", 0))
    assert kept.explain(decision) == (
        "agent 0 refused down(0): it would enter red zone 0 (projected D-discrepancy); took "
        "left(0) instead, 3 steps from pink, as close as right(0) and first in the order "
        "up, down, left, right"
    )
    assert fast.decide_action(state) == (ACTED, ("left", 0), False)
    assert fast.tasks == kept.tasks == [("reach", 0, 0)]


def test_decide_and_decide_action_agree_on_a_boxed_in_stop():
    kept, state = _agent(BOXED)
    fast, _ = _agent(BOXED)
    decision = kept.decide(state)
    assert decision.status == ABANDONED and decision.stopped
    assert kept.explain(decision).endswith("abandoned its task: no safe move: boxed in")
    assert fast.decide_action(state) == (ABANDONED, None, True)
    assert fast.idle and kept.idle


def test_a_nonadaptive_abandonment_without_record_is_no_stop():
    fast, state = _agent(SPLIT, "nonadaptive")
    assert fast.decide_action(state) == (ABANDONED, None, False)


def _counting_explain(domain, calls):
    """Give ``domain``'s directive an ``explain`` that counts its calls, phrasing as before."""
    (directive,) = domain.directives
    phrase = directive.explain

    def explain(witness, projected):
        calls.append(witness)
        return phrase(witness, projected)

    domain.directives[0] = type(directive)(directive.name, directive.predicate,
                                           directive.description, directive.priority,
                                           explain, directive.hard)


def test_without_record_no_violation_phrase_is_written():
    calls: list[object] = []
    fast, state = _agent(SPLIT)
    _counting_explain(fast.domain, calls)
    assert fast.decide_action(state)[:2] == (ACTED, ("left", 0))
    assert calls == []
    kept, _ = _agent(SPLIT)
    _counting_explain(kept.domain, calls)
    (event,) = kept.decide(state).events
    assert event.violation == "it would enter red zone 0" and calls == [0]


def test_steer_around_leaves_the_note_empty_only_when_nobody_records_it():
    agent, state = _agent(SPLIT)
    directive = agent.domain.directives[0]
    tasks = [("down", 0), ("reach", 0, 0)]
    recorded = steer_around(agent.domain, Discrepancy(PROJECTED, directive, 0, 0, tasks[0]),
                            state, tasks)
    bare = steer_around(agent.domain, Discrepancy(PROJECTED, directive, 0, 0, tasks[0],
                                                  recorded=False), state, tasks)
    assert recorded.note.startswith("3 steps from pink, as close as right(0)")
    assert bare == Repair(recorded.tasks, recorded.replacement, recorded.alternatives, "")
    assert recorded.alternatives == ((("left", 0), 3), (("right", 0), 3))


def test_recorded_is_no_part_of_a_discrepancys_value():
    directive = rhtn.Directive("d", lambda s, a: True)
    one = Discrepancy(PROJECTED, directive, 1, 0, ("up", 0))
    other = Discrepancy(PROJECTED, directive, 1, 0, ("up", 0), recorded=False)
    assert one.recorded and not other.recorded
    assert one == other and hash(one) == hash(other) and repr(one) == repr(other)


def test_as_response_asks_for_a_lazy_name_only_to_write_an_error():
    asked: list[int] = []

    def where():
        asked.append(1)
        return "oreschu.repair_effect"

    assert as_response([("left", 3)], where) == Repair((("left", 3),))
    assert as_response(Repair([("left", 3)]), where).tasks == (("left", 3),)
    assert as_response(None, where) == Abandon()
    assert asked == []
    for bad, message in [
        (42, "oreschu.repair_effect returned 42; a repair returns"),
        ([("left", 3), ["up", 3]], "the task list returned by oreschu.repair_effect holds"),
        (Repair([["up", 3]]), "the task list returned by oreschu.repair_effect holds"),
    ]:
        for name in (where, "oreschu.repair_effect"):
            with pytest.raises(DomainError, match=message):
                as_response(bad, name)


class _Counted(rhtn.Policy):
    """A policy of one's own answering with ``answer``, counting how often it is named."""

    name = "counted"

    def __init__(self, answer):
        self.answer = answer
        self.named = 0

    def respond(self, domain, discrepancy, state, tasks):
        return self.answer(discrepancy, tasks)

    def __repr__(self):
        self.named += 1
        return "Counted()"


@pytest.mark.parametrize("decide", ["decide", "decide_action"])
def test_a_policy_of_ones_own_is_named_only_in_an_error(decide):
    policy = _Counted(lambda d, tasks: [("left", d.agent), *tasks[1:]])
    agent, state = _agent(SPLIT, policy)
    getattr(agent, decide)(state)
    assert agent.tasks == [("reach", 0, 0)] and policy.named == 0


@pytest.mark.parametrize("decide", ["decide", "decide_action"])
@pytest.mark.parametrize("answer, message", [
    # A malformed task is refused before an undeclared one earlier in the list, as before.
    ([("teleport", 0), ["up", 0]], r"the task list returned by the policy Counted\(\) holds"),
    ([("teleport", 0)], r"repairTaskListEffect, policy Counted\(\)\) .* \('teleport', 0\)"),
    (Repair([("left", 0), ("teleport", 0)]), r"returned the task \('teleport', 0\)"),
    ("left", r"the policy Counted\(\) returned 'left'"),
])
def test_a_bad_answer_of_a_policy_gets_the_same_error_either_way(decide, answer, message):
    agent, state = _agent(SPLIT, _Counted(lambda d, tasks: answer))
    with pytest.raises(DomainError, match=message):
        getattr(agent, decide)(state)


def test_a_repair_loop_names_the_same_last_events_either_way():
    messages = []
    for decide in ("decide", "decide_action"):
        with pytest.raises(rhtn.RepairLoopError) as raised:
            getattr(flip_agent(max_repairs=2), decide)(0)
        messages.append(str(raised.value))
    assert messages[0] == messages[1]
    assert messages[0].endswith(
        "the agent refused go(1): it would violate never (projected D-discrepancy); "
        "repaired its task list to go(1), pad(2)"
    )


def _lava(strict):
    """A corridor 0..5 whose cells 1..3 are lava; the effect repair keeps the step."""
    d = rhtn.Domain("lava")
    d.add_action(lambda x: x + 1, name="right")
    d.add_method("reach", lambda x, g: [("right",), ("reach", g)] if x < g else [])
    d.directive("lava")(lambda x, agent: 1 <= x <= 3)
    d.repair_effect(lambda disc, x, tasks: list(tasks))
    d.repair_state(lambda disc, x, tasks: list(tasks))
    return rhtn.Agent(d, "adaptive", tasks=[("reach", 5)], strict=strict)


def test_a_strict_agent_raises_the_same_error_either_way():
    messages = []
    for decide in ("decide", "decide_action"):
        with pytest.raises(rhtn.KeptViolationError) as raised:
            getattr(_lava(True), decide)(0)
        messages.append(str(raised.value))
    assert messages[0] == messages[1]
    assert "repair kept the violating step" in messages[0]
    assert _lava(False).decide_action(0) == (ACTED, ("right",), False)


# Every reading of SPEC section 5 the greedy repair follows, and the worlds' own settings
# that reach it (soft directives, wind, the covered goal): the lab's quick episodes
# (decide_action) give exactly the measures of episodes whose every decision is recorded.
READINGS = [
    {},
    {"repair_ties": "left-right-up-down"},
    {"repair_ties": "random"},
    {"repair_stay": True},
    {"repair_no_reversal": True},
    {"repair_distance": "path"},
    {"step_order": "random"},
    {"abandon_covered_goal": False},
    {"wind": 0.2},
]


@pytest.mark.parametrize("world", ["oreschu", "monster"])
@pytest.mark.parametrize("settings", READINGS, ids=lambda s: ",".join(s) or "v2")
@pytest.mark.parametrize("agent, lookahead", [("adaptive", 1), ("adaptive", 3),
                                              ("nonadaptive", 1)])
def test_quick_and_recorded_episodes_measure_the_same_under_every_reading(
        world, settings, agent, lookahead):
    met = 0
    for seed in range(3):
        quick = run_episode(world, agent, 0.3, seed, lookahead=lookahead, **settings)
        recorded = run_episode(world, agent, 0.3, seed, lookahead=lookahead, decisions=True,
                               **settings)
        met += sum(bool(d.events) for d in recorded.pop("decisions"))
        assert quick == recorded
    assert met  # the repair path was taken


def test_quick_and_recorded_episodes_measure_the_same_with_soft_directives():
    met = 0
    for seed in range(4):
        quick = run_episode("oreschu", "adaptive", 0.3, seed, energy_directive=True)
        recorded = run_episode("oreschu", "adaptive", 0.3, seed, energy_directive=True,
                               decisions=True)
        met += sum(bool(d.events) for d in recorded.pop("decisions"))
        assert quick == recorded
    assert met


def test_an_override_lets_the_step_through_either_way():
    kept, state = _agent(SPLIT)
    fast, _ = _agent(SPLIT)
    for agent in (kept, fast):
        agent.override("red_zone", by="the operator")
    decision = kept.decide(state)
    assert decision.action == ("down", 0) and decision.overridden
    assert kept.explain(decision).endswith("red_zone was overridden by the operator")
    assert fast.decide_action(state) == (ACTED, ("down", 0), False)
    assert fast.tasks == kept.tasks


@pytest.mark.parametrize("cls", [Discrepancy, Repair])
def test_the_hand_written_constructors_take_the_fields_in_order_with_their_defaults(cls):
    import dataclasses
    import inspect

    parameters = list(inspect.signature(cls).parameters.values())
    assert [(p.name, p.default) for p in parameters] == [
        (f.name, inspect.Parameter.empty if f.default is dataclasses.MISSING else f.default)
        for f in dataclasses.fields(cls)
    ]


def test_a_discrepancy_and_a_repair_stay_frozen_values():
    import dataclasses

    directive = rhtn.Directive("d", lambda s, a: True)
    one = Discrepancy(PROJECTED, directive, 7, 2, ("up", 2), 3, ("left", 2), "cells", 4, False)
    assert [getattr(one, f.name) for f in dataclasses.fields(one)] == [
        PROJECTED, directive, 7, 2, ("up", 2), 3, ("left", 2), "cells", 4, False]
    assert dataclasses.replace(one, witness=8).witness == 8
    repair = Repair([("up", 2)], ("up", 2), [(("up", 2), 1)], "why")
    assert (repair.tasks, repair.alternatives) == ((("up", 2),), ((("up", 2), 1),))
    assert repair == Repair((("up", 2),), ("up", 2), ((("up", 2), 1),), "why")
    assert hash(repair) == hash(dataclasses.replace(repair))
    for value, name in ((one, "witness"), (repair, "note")):
        with pytest.raises(dataclasses.FrozenInstanceError):
            setattr(value, name, None)


def _side_by_side(world):
    """Play ``world``'s agent 0 to the end with two equal agents, one deciding with
    ``decide`` (kept) and one with ``decide_action``; assert each step agrees and return
    the kept decisions."""
    goal = world.state.goals[0]
    kept, fast = (rhtn.Agent(world.domain, "adaptive", name=0, tasks=[("reach", 0, goal)])
                  for _ in range(2))
    decisions = []
    while world.status[0] == "active" and not world.done:
        decision = kept.decide(world.state)
        assert fast.decide_action(world.state) == (
            decision.status, decision.action, decision.stopped)
        assert fast.tasks == kept.tasks
        decisions.append(decision)
        if decision.status == ACTED:
            world.act(0, decision.action[0])
        else:
            world.abandon(0, stopped=decision.stopped)
        world.end_tick()
    return decisions


COVERED = """
S0 .  .  .  .
.  .  .  .  .
.  .  .  #a #
.  .  .  #  #
"""


def test_a_covered_destination_is_abandoned_the_same_way_with_or_without_its_note():
    decisions = _side_by_side(from_ascii("oreschu", COVERED))
    assert [d.status for d in decisions].count(ABANDONED) == 1
    assert decisions[-1].status == ABANDONED and not decisions[-1].stopped
    assert decisions[-1].events[-1].note == "its destination pink lies inside red zone 0"


@pytest.mark.parametrize("world, picture, note", [
    ("oreschu", COVERED, "its destination pink lies inside red zone 0"),
    ("monster", """
     S0 .  .  b
     .  .  #a #
     .  .  #  #
     """, "its gold cell pink holds monster 0"),
])
def test_a_covered_goal_ends_the_episode_the_same_way_quick_or_recorded(world, picture, note):
    quick = play(from_ascii(world, picture, goals={0: "a"}), "adaptive")
    recorded = play(from_ascii(world, picture, goals={0: "a"}), "adaptive", decisions=True)
    (gives_up,) = [d for d in recorded.pop("decisions") if d.status == ABANDONED]
    assert gives_up.events[-1].note == note
    assert quick == recorded
