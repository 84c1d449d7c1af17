"""The online R-HTN agent: Algorithm 1's decisions on small hand-drawn maps."""

from __future__ import annotations

import random

import pytest

import rhtn
from gridworld import make_domain, parse
from repair_loops import flip_agent
from rhtn.htn.planner import from_cells
from rhtn.rebel.decision import ABANDONED, ACTED, FAILED, IDLE

# Agent 3 ('D') is sent to the goal at the lower left; stepping down enters the red zone.
PAPER_AGENT_3 = """
.......
...D...
...##..
G..##..
"""


def agent3(policy: rhtn.Policy) -> tuple[rhtn.Agent, object]:
    state = parse(PAPER_AGENT_3.replace("D", "A"))  # the only agent, index 0
    state = type(state)(state.grid, ((9, 9),) * 3 + state.pos)  # make it agent number 3
    agent = rhtn.Agent(make_domain(), policy, name=3, tasks=[("reach", 3, state.grid.goal)])
    return agent, state


def test_adaptive_replaces_down_by_left_as_agent_3_does_in_the_paper():
    agent, state = agent3(rhtn.Adaptive())
    decision = agent.decide(state)
    assert decision.status == ACTED
    assert decision.action == ("left", 3)
    (event,) = decision.events
    assert (event.kind, event.response) == ("projected", "repaired")
    assert event.action == ("down", 3) and event.replacement == ("left", 3)
    assert event.alternatives == ((("up", 3), 6), (("left", 3), 4), (("right", 3), 6))
    assert agent.tasks == [("reach", 3, (0, 3))]


def test_adaptive_decision_reads_as_one_plain_sentence():
    agent, state = agent3(rhtn.Adaptive())
    assert agent.explain(agent.decide(state)) == (
        "agent 3 refused down(3): it would enter red cell (3, 2) (projected D-discrepancy); "
        "took left(3) instead, 4 steps from the goal instead of 4"
    )


def test_nonadaptive_abandons_in_front_of_the_zone():
    agent, state = agent3(rhtn.Nonadaptive())
    decision = agent.decide(state)
    assert decision.status == ABANDONED and decision.action is None
    assert decision.events[0].response == "abandoned"
    assert agent.idle
    assert agent.decide(state).status == IDLE


def test_compliant_walks_into_the_zone_and_its_decision_records_the_violation():
    agent, state = agent3(rhtn.Compliant())
    decision = agent.decide(state)
    assert decision.action == ("down", 3)
    (event,) = decision.events
    assert (event.kind, event.directive, event.response) == ("projected", "avoid-red", "ignored")
    assert decision.ignored and not decision.refused
    assert agent.explain(decision) == (
        "agent 3 went ahead with down(3) although it would enter red cell (3, 2) "
        "(projected D-discrepancy): ignored: Compliant"
    )
    assert decision.to_dict()["events"][0]["response"] == "ignored"


def test_compliant_inside_the_zone_records_the_immediate_and_the_projected_violation():
    state = parse(
        """
        ....
        .##.
        .##.
        ...G
        """
    )
    state = type(state)(state.grid, ((1, 1),))
    agent = rhtn.Agent(make_domain(), rhtn.Compliant(), name=0, tasks=[("reach", 0, (3, 3))])
    decision = agent.decide(state)
    assert decision.action == ("down", 0)
    assert [(e.kind, e.response) for e in decision.events] == [
        ("immediate", "ignored"), ("projected", "ignored"),
    ]


def test_compliant_records_nothing_on_a_safe_step():
    agent, state = agent3(rhtn.Compliant())
    state = type(state)(state.grid, ((9, 9),) * 3 + ((1, 1),))
    decision = agent.decide(state)
    assert decision.action == ("down", 3) and decision.events == ()


def test_adaptive_reaches_the_goal_around_the_zone_and_never_enters_red():
    state = parse(PAPER_AGENT_3.replace("D", "A"))
    agent = rhtn.Agent(make_domain(), rhtn.Adaptive(), name=0, tasks=[("reach", 0, (0, 3))])
    env = rhtn.SimulatedEnvironment(agent.domain, state)
    visited = [env.state.pos[0] for _ in rhtn.run_online(agent, env)]
    assert env.state.pos[0] == (0, 3)
    assert not set(visited) & state.grid.red
    assert agent.idle


@pytest.mark.parametrize("seed", range(25))
def test_adaptive_and_nonadaptive_never_enter_red_on_random_maps(seed):
    rng = random.Random(seed)
    rows = [["." for _ in range(8)] for _ in range(8)]
    for _ in range(10):
        rows[rng.randrange(8)][rng.randrange(8)] = "#"
    rows[0][0], rows[7][7] = "A", "G"
    state = parse("\n".join("".join(r) for r in rows))
    for policy in (rhtn.Adaptive(), rhtn.Nonadaptive()):
        agent = rhtn.Agent(make_domain(), policy, name=0, tasks=[("reach", 0, (7, 7))])
        env = rhtn.SimulatedEnvironment(agent.domain, state)
        for decision in rhtn.run_online(agent, env, max_steps=40):
            assert decision.status != FAILED
            assert env.state.pos[0] not in state.grid.red


def test_immediate_discrepancy_goes_to_repair_state_which_may_keep_the_step_out():
    state = parse(
        """
        ....
        .##.
        .##.
        ...G
        """
    )
    state = type(state)(state.grid, ((2, 2),))  # the agent finds itself inside the zone
    agent = rhtn.Agent(make_domain(), rhtn.Adaptive(), name=0, tasks=[("reach", 0, (3, 3))])
    decision = agent.decide(state)
    (event,) = decision.events
    assert (event.kind, event.response) == ("immediate", "unchanged")
    # Safe ways out: down (1 from goal) and right (1 from goal); the tie goes to down,
    # which is the planned step already, so the task list stands and the agent steps out.
    assert decision.action == ("down", 0)
    assert agent.explain(decision).startswith(
        "agent 0 stopped before down(0): it is on red cell (2, 2) (immediate D-discrepancy)"
    )


def test_nonadaptive_abandons_on_an_immediate_discrepancy():
    state = parse("A.G")
    red = frozenset({(0, 0)})
    state = type(state)(type(state.grid)(3, 1, red, (2, 0)), state.pos)
    agent = rhtn.Agent(make_domain(), rhtn.Nonadaptive(), name=0, tasks=[("reach", 0, (2, 0))])
    decision = agent.decide(state)
    assert decision.status == ABANDONED and decision.events[0].kind == "immediate"


def test_override_lets_the_action_through_and_records_who_overrode():
    agent, state = agent3(rhtn.Nonadaptive())
    agent.override("avoid-red", ("reach", 3, (0, 3)), by="operator Ann")
    decision = agent.decide(state)
    assert decision.action == ("down", 3)
    assert decision.overridden and not decision.refused
    assert decision.events[0].overridden_by == "operator Ann"
    assert "avoid-red was overridden by operator Ann" in agent.explain(decision)


def test_override_for_another_task_does_not_apply():
    agent, state = agent3(rhtn.Nonadaptive())
    agent.override("avoid-red", ("reach", 3, (6, 0)), by="Ann")
    assert agent.decide(state).status == ABANDONED


def test_override_of_an_unknown_directive_is_refused():
    agent, _ = agent3(rhtn.Adaptive())
    with pytest.raises(rhtn.DomainError, match="no directive 'avoid-blue'"):
        agent.override("avoid-blue")


def test_adaptive_needs_both_repair_procedures():
    d = rhtn.Domain("bare")
    with pytest.raises(rhtn.DomainError, match="no repair_state and no repair_effect"):
        rhtn.Agent(d, rhtn.Adaptive())


def test_a_repair_that_never_settles_raises_a_repair_loop_error():
    agent = flip_agent(max_repairs=5)
    with pytest.raises(rhtn.RepairLoopError, match="5 times in one decision"):
        agent.decide(0)


def test_a_policy_of_ones_own_is_plugged_in():
    class Patient(rhtn.Policy):
        name = "patient"

        def respond(self, domain, discrepancy, state, tasks):
            return rhtn.Repair([("wait", discrepancy.agent), *tasks], note="waiting it out")

    d = make_domain()
    d.add_action(lambda s, agent: s, name="wait")
    _, state = agent3(rhtn.Adaptive())
    agent = rhtn.Agent(d, Patient(), name=3, tasks=[("reach", 3, (0, 3))])
    decision = agent.decide(state)
    assert decision.action == ("wait", 3)
    assert agent.explain(decision).endswith("repaired its task list to wait(3), down(3), "
                                            "reach(3, (0, 3)), waiting it out")


def test_online_backtracking_tries_the_next_method_when_the_first_leads_nowhere():
    d = rhtn.Domain("online-bt")
    d.add_action(lambda s: None, name="blocked")
    d.add_action(lambda s: s + 1, name="step")
    d.add_method("go", lambda s: [("blocked",)], name="direct")
    d.add_method("go", lambda s: [("step",)], name="detour")
    agent = rhtn.Agent(d, rhtn.Compliant(), tasks=[("go",)])
    decision = agent.decide(0)
    assert decision.action == ("step",)
    assert decision.chain == ((("go",), "detour"), (("step",), None))


def test_executed_actions_are_never_backtracked_over():
    d = rhtn.Domain("commit")
    d.add_action(lambda s: s + 1, name="a")
    d.add_action(lambda s: s + 1 if s == 0 else None, name="b_only_from_0")
    d.add_method("top", lambda s: [("a",), ("b_only_from_0",)], name="first")
    d.add_method("top", lambda s: [("b_only_from_0",)], name="second")
    agent = rhtn.Agent(d, rhtn.Compliant(), tasks=[("top",)])
    assert agent.decide(0).action == ("a",)
    # Offline the planner would back up and use "second"; online, "a" is already done.
    assert rhtn.find_plan(d, 0, [("top",)]) == [("b_only_from_0",)]
    assert agent.decide(1).status == FAILED


def test_the_next_decision_starts_from_the_state_the_environment_reports():
    state = parse("A...G")
    moved = type(state)(state.grid, ((2, 0),))  # the world pushed the agent two cells on
    agent = rhtn.Agent(make_domain(), rhtn.Adaptive(), name=0, tasks=[("reach", 0, (4, 0))])
    assert agent.decide(state).action == ("right", 0)
    decision = agent.decide(moved)
    assert decision.chain[0] == (("reach", 0, (4, 0)), "navigate_distant")
    assert agent.decide(type(state)(state.grid, ((3, 0),))).chain[0][1] == "navigate_close"


def test_a_world_that_moves_is_handled_online():
    state = parse("A....G")
    spread = {1: frozenset({(2, 0)}), 2: frozenset()}

    def dynamics(s):
        # A red cell appears in front of the agent after its first step, then vanishes.
        x = s.pos[0][0]
        grid = type(s.grid)(s.grid.width, s.grid.height, spread.get(x, frozenset()), s.grid.goal)
        return type(s)(grid, s.pos)

    agent = rhtn.Agent(make_domain(), rhtn.Nonadaptive(), name=0, tasks=[("reach", 0, (5, 0))])
    env = rhtn.SimulatedEnvironment(agent.domain, state, dynamics)
    decisions = list(rhtn.run_online(agent, env))
    assert [d.status for d in decisions] == [ACTED, ABANDONED]
    assert env.state.pos[0] == (1, 0)


def test_decisions_are_frozen_values():
    agent, state = agent3(rhtn.Adaptive())
    decision = agent.decide(state)
    with pytest.raises(AttributeError):
        decision.action = ("up", 3)


def test_an_agent_whose_task_is_already_achieved_is_idle():
    state = parse("A.G")
    d = make_domain()
    d.add_method("stay_put", lambda s, agent: [])
    agent = rhtn.Agent(d, rhtn.Adaptive(), name=0, tasks=[("stay_put", 0)])
    assert agent.decide(state).status == IDLE and agent.idle


CORRIDOR = """
A..#G
.....
"""


def test_lookahead_3_refuses_a_move_that_lookahead_1_accepts():
    state = parse(CORRIDOR)
    short = rhtn.Agent(make_domain(), rhtn.Nonadaptive(), name=0, tasks=[("reach", 0, (4, 0))])
    assert short.decide(state).action == ("right", 0)
    far = rhtn.Agent(make_domain(), rhtn.Nonadaptive(), name=0, tasks=[("reach", 0, (4, 0))],
                     lookahead=3)
    decision = far.decide(state)
    assert decision.status == ABANDONED
    (event,) = decision.events
    assert (event.depth, event.trigger, event.action) == (3, ("right", 0), ("right", 0))
    assert "(projected D-discrepancy, 3 actions ahead at right(0))" in far.explain(decision)


def test_lookahead_2_does_not_see_three_actions_ahead():
    agent = rhtn.Agent(make_domain(), rhtn.Nonadaptive(), name=0, tasks=[("reach", 0, (4, 0))],
                       lookahead=2)
    assert agent.decide(parse(CORRIDOR)).action == ("right", 0)


def test_lookahead_must_be_a_positive_whole_number():
    with pytest.raises(rhtn.ConfigError, match="lookahead must be a whole number >= 1"):
        rhtn.Agent(make_domain(), rhtn.Compliant(), lookahead=0)


def test_a_repaired_decision_names_the_task_it_began_with():
    agent, state = agent3(rhtn.Adaptive())
    assert agent.decide(state).task == ("reach", 3, (0, 3))


def test_a_boxed_in_agent_stops_and_its_decision_says_so():
    state = parse(
        """
        .#.
        #A#
        .#G
        """
    )
    agent = rhtn.Agent(make_domain(), rhtn.Adaptive(), name=0, tasks=[("reach", 0, (2, 2))])
    decision = agent.decide(state)
    assert decision.status == ABANDONED and decision.stopped
    assert decision.to_dict()["events"][0]["stop"] is True
    assert agent.explain(decision).endswith("abandoned its task: no safe move: boxed in")


def test_a_nonadaptive_abandonment_is_not_a_stop():
    agent, state = agent3(rhtn.Nonadaptive())
    assert not agent.decide(state).stopped


def _forever_domain() -> rhtn.Domain:
    d = rhtn.Domain("forever")
    d.add_action(lambda s: s, name="noop")
    d.add_method("loop", lambda s: [("loop",)])  # never reaches an action
    return d


@pytest.mark.parametrize("policy", [rhtn.Compliant(), rhtn.Nonadaptive()])
def test_a_domain_that_recurses_forever_runs_out_of_the_default_budget(policy):
    from rhtn.errors import BudgetExceeded
    from rhtn.limits import DEFAULT_DECISION_EXPANSIONS

    agent = rhtn.Agent(_forever_domain(), policy, tasks=[("loop",)])
    with pytest.raises(BudgetExceeded, match=f"max_expansions={DEFAULT_DECISION_EXPANSIONS}"):
        agent.decide(0)


@pytest.mark.parametrize("bad", [-1, 0, 1.5, True, "10"])
def test_an_agent_refuses_a_nonsense_expansion_budget(bad):
    with pytest.raises(rhtn.ConfigError, match="max_expansions must be a whole number"):
        rhtn.Agent(_forever_domain(), rhtn.Compliant(), max_expansions=bad)


def test_a_repair_returning_an_undeclared_task_is_blamed_on_the_repair():
    from rhtn.errors import DomainError

    agent, state = agent3(rhtn.Adaptive())
    agent.domain.repair_effect(lambda discrepancy, s, tasks: [("teleport", 3)])
    with pytest.raises(DomainError, match=r"repairTaskListEffect.*\('teleport', 3\)"):
        agent.decide(state)


def test_a_discrepancy_carries_the_undecomposed_task_list_and_the_lookahead():
    # A plan-based repair backtracks into the decomposition, so it needs the list before it.
    seen = []
    d = rhtn.Domain("line")
    d.add_action(lambda x: x + 1, name="right")
    d.add_method("go", lambda x, g: [("right",), ("go", g)] if x < g else None)
    d.directive("wall")(lambda x, agent: x == 2)
    d.repair_state(lambda disc, s, tasks: None)
    d.repair_effect(lambda disc, s, tasks: seen.append(disc))
    agent = rhtn.Agent(d, rhtn.Adaptive(), tasks=[("go", 5)], lookahead=1)
    agent.decide(1)
    (disc,) = seen
    assert from_cells(disc.pending) == [("go", 5)] and disc.lookahead == 1


@pytest.mark.parametrize("policy", ["adaptive", rhtn.Adaptive, rhtn.Adaptive()])
def test_an_agent_takes_a_policy_by_name_class_or_instance(policy):
    agent = rhtn.Agent(make_domain(), policy, name=0)
    assert agent.policy == rhtn.Adaptive()


@pytest.mark.parametrize("policy", ["brave", 3, dict, rhtn.Domain])
def test_anything_else_as_a_policy_gets_one_clear_error(policy):
    with pytest.raises(rhtn.ConfigError, match="a policy is a name|unknown agent"):
        rhtn.Agent(make_domain(), policy, name=0)


def test_the_policy_error_is_the_same_for_the_agent_and_run_episode():
    with pytest.raises(rhtn.ConfigError) as by_agent:
        rhtn.Agent(make_domain(), 3, name=0)
    with pytest.raises(rhtn.ConfigError) as by_episode:
        rhtn.run_episode("oreschu", 3)
    assert str(by_agent.value).split(" (")[0] == str(by_episode.value).split(" (")[0]
    assert str(by_episode.value).endswith("a Policy subclass or a Policy instance, not 3")


def lava_corridor(keep_state: bool, keep_effect: bool) -> rhtn.Domain:
    """A corridor whose cells 2 and 3 are lava; the repairs keep the task list or step back."""
    d = rhtn.Domain("lava")
    d.add_action(lambda s: s + 1, name="right")
    d.add_action(lambda s: s - 1, name="left")
    d.add_method("reach", lambda s, g: [("right",), ("reach", g)] if s < g else None)
    d.add_method("reach", lambda s, g: [] if s == g else None)
    d.add_directive(rhtn.Directive("lava", lambda s, agent: s in (2, 3)))

    def back(disc, s, tasks):
        return rhtn.Repair([("left",), *tasks], replacement=("left",))

    def keep(disc, s, tasks):
        return list(tasks)

    d.repair_state(keep if keep_state else back)
    d.repair_effect(keep if keep_effect else back)
    return d


def test_after_an_immediate_repair_that_keeps_the_list_the_projected_check_still_runs():
    agent = rhtn.Agent(lava_corridor(True, False), "adaptive", tasks=[("reach", 5)])
    decision = agent.decide(2)
    # On lava at 2, stepping right would stay on lava (3): the projected check catches it.
    assert [(e.kind, e.response) for e in decision.events] == [
        ("immediate", "unchanged"), ("projected", "repaired"), ("immediate", "unchanged"),
    ]
    assert decision.action == ("left",)


def test_a_repair_that_keeps_the_violating_step_is_marked_loudly():
    agent = rhtn.Agent(lava_corridor(False, True), "adaptive", tasks=[("reach", 5)])
    decision = agent.decide(1)
    (event,) = decision.events
    assert event.kept_violation and event.response == "unchanged"
    assert decision.action == ("right",)  # Algorithm 1 lets it through
    assert agent.explain(decision) == (
        "the agent went ahead with right() although it would violate lava "
        "(projected D-discrepancy): repair kept the violating step"
    )
    assert decision.to_dict()["events"][0]["kept_violation"] is True


def test_a_strict_agent_raises_instead_of_keeping_the_violating_step():
    agent = rhtn.Agent(lava_corridor(False, True), "adaptive", tasks=[("reach", 5)],
                       strict=True)
    with pytest.raises(rhtn.KeptViolationError, match="repair kept the violating step"):
        agent.decide(1)


def test_a_strict_agent_still_steps_out_when_the_immediate_repair_keeps_the_list():
    agent = rhtn.Agent(lava_corridor(True, False), "adaptive", tasks=[("reach", 5)],
                       strict=True)
    assert agent.decide(3).action == ("right",)  # 3 -> 4 leaves the lava
