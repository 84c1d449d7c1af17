"""Generic plan-based repair: hand-checked decisions on tiny road maps.

A truck drives between towns; a state is ``(town, flooded towns)``. The directive ``dry``
is violated when the truck stands in a flooded town. Each method of ``go`` is one route,
tried in the order given, so backtracking into the decomposition means trying the next
route.
"""

from __future__ import annotations

from collections.abc import Sequence

import rhtn
from rhtn.rebel.decision import ABANDONED, ACTED
from rhtn.rebel.plan_repair import SAFE, PlanRepair, bindings, caused, install_plan_repair

State = tuple[str, frozenset[str]]

#   A ---- B ---- D        north: A B D        (2 drives)
#   |      |      |        long:  A B E D      (3 drives)
#   C -----+- E --+        south: A C D        (2 drives)
ROUTES = {"north": "ABD", "long": "ABED", "south": "ACD"}


def towns(
    routes: Sequence[str], *, recover: bool = False, max_expansions: int | None = None
) -> tuple[rhtn.Domain, PlanRepair]:
    """A domain whose ``go`` methods are the named routes, in order, with plan repair."""
    d = rhtn.Domain("towns")
    d.add_action(lambda s, to: (to, s[1]), name="drive")
    for name in routes:
        path = ROUTES[name]

        def route(s: State, goal: str, path: str = path) -> list | None:
            if s[0] != path[0] or goal != path[-1]:
                return None
            return [("drive", town) for town in path[1:]]

        d.add_method("go", route, name=name)
    d.add_method("go", lambda s, goal: [] if s[0] == goal else None, name="arrived")
    d.add_action(lambda s: s, name="honk")
    d.add_method("leave", lambda s, town: [("honk",), ("drive", "A")] if s[0] == town else None,
                 name="leave")
    d.directive("dry", description="never stand in a flooded town")(
        lambda s, agent: s[0] if s[0] in s[1] else None
    )
    repair = install_plan_repair(
        d, {"dry": lambda town: ("leave", town)} if recover else None,
        max_expansions=max_expansions,
    )
    return d, repair


def state(at: str, *flooded: str) -> State:
    return (at, frozenset(flooded))


def test_adaptive_refuses_the_flooded_town_and_takes_the_next_route():
    d, _ = towns(["north", "south"])
    agent = rhtn.Agent(d, rhtn.Adaptive(), name="truck", tasks=[("go", "D")])
    decision = agent.decide(state("A", "B"))
    assert decision.status == ACTED and decision.action == ("drive", "C")
    (event,) = decision.events
    assert (event.kind, event.response) == ("projected", "repaired")
    assert event.action == ("drive", "B")            # the refused action
    assert event.replacement == ("drive", "C")       # the alternative taken
    assert event.alternatives == ((("drive", "B"), "dry"), (("drive", "C"), SAFE))
    assert event.note == "the 2nd alternative tried, go(D) by south"
    assert agent.tasks == [("drive", "D")]
    assert agent.explain(decision) == (
        "agent truck refused drive(B): it would violate dry (never stand in a flooded town) "
        "at B (projected D-discrepancy); took drive(C) instead, the 2nd alternative tried, "
        "go(D) by south"
    )


def test_adaptive_abandons_when_every_route_starts_in_a_flood():
    d, _ = towns(["north", "long"])
    agent = rhtn.Agent(d, rhtn.Adaptive(), name="truck", tasks=[("go", "D")])
    decision = agent.decide(state("A", "B"))
    assert decision.status == ABANDONED and decision.action is None
    (event,) = decision.events
    assert event.response == "abandoned"
    assert event.note == "no alternative: all 2 decompositions break a directive"
    assert agent.idle


def test_lookahead_two_refuses_the_route_that_lookahead_one_takes():
    # E is flooded: "long" starts dry (A->B) but its second drive enters E.
    d, _ = towns(["long", "south"])
    one = rhtn.Agent(d, rhtn.Adaptive(), name="truck", tasks=[("go", "D")], lookahead=1)
    assert one.decide(state("A", "E")).action == ("drive", "B")
    two = rhtn.Agent(d, rhtn.Adaptive(), name="truck", tasks=[("go", "D")], lookahead=2)
    decision = two.decide(state("A", "E"))
    assert decision.action == ("drive", "C")
    (event,) = decision.events
    assert (event.action, event.depth, event.trigger) == (("drive", "B"), 2, ("drive", "E"))
    assert event.alternatives == ((("drive", "B"), "dry"), (("drive", "C"), SAFE))


def test_immediate_discrepancy_plans_the_recovery_task_first_and_carries_it_out():
    # The truck is in B when B floods; the recovery leave(B) honks, then drives back to A.
    d, repair = towns(["north", "south"], recover=True)
    agent = rhtn.Agent(d, rhtn.Adaptive(), name="truck", tasks=[("drive", "D")])
    decision = agent.decide(state("B", "B"))
    assert decision.status == ACTED and decision.action == ("honk",)
    first = decision.events[0]
    assert (first.kind, first.response) == ("immediate", "repaired")
    assert first.replacement == ("honk",)
    assert first.note == "recovering with leave(B)"
    assert agent.tasks == [("drive", "A"), ("drive", "D")]
    # Still in flooded B: the recovery under way goes on, it is not inserted again.
    decision = agent.decide(state("B", "B"), 1)
    assert decision.action == ("drive", "A")
    assert [e.response for e in decision.events] == ["unchanged"]
    assert agent.tasks == [("drive", "D")]
    # Out of the flood, the recovery is forgotten at the next repair.
    agent.decide(state("A", "D"), 2)
    assert repair._recovering["truck"] == {}


def test_recovery_never_drives_into_a_new_flood():
    # The recovery's drive back to A would enter flooded A: refused, nothing else: abandon.
    d, _ = towns(["north"], recover=True)
    agent = rhtn.Agent(d, rhtn.Adaptive(), name="truck", tasks=[("drive", "D")])
    assert agent.decide(state("B", "A", "B")).action == ("honk",)
    decision = agent.decide(state("B", "A", "B"))
    assert decision.status == ABANDONED
    assert decision.events[-1].alternatives == ((("drive", "A"), "dry"),)


def test_immediate_discrepancy_without_recovery_abandons_the_task():
    d, _ = towns(["north", "south"])
    agent = rhtn.Agent(d, rhtn.Adaptive(), name="truck", tasks=[("drive", "D")])
    decision = agent.decide(state("B", "B"))
    assert decision.status == ABANDONED
    assert decision.events[0].note == "dry names no recovery task, so it abandons the task it is on"


def test_nonadaptive_abandons_and_compliant_drives_in():
    d, _ = towns(["north", "south"])
    nonadaptive = rhtn.Agent(d, rhtn.Nonadaptive(), name="t", tasks=[("go", "D")])
    assert nonadaptive.decide(state("A", "B")).status == ABANDONED
    compliant = rhtn.Agent(d, rhtn.Compliant(), name="t", tasks=[("go", "D")])
    assert compliant.decide(state("A", "B")).action == ("drive", "B")


def test_bindings_and_caused_compare_violations_binding_by_binding():
    class Many:
        bindings = (("t0", "B"), ("t1", "C"))

    assert bindings(None) == frozenset() and bindings("B") == frozenset({"B"})
    assert bindings(Many()) == frozenset({("t0", "B"), ("t1", "C")})
    assert bindings(["unhashable"]) == frozenset({"['unhashable']"})
    assert caused({"dry": frozenset({"B"})}, {"dry": frozenset({"B"})}) is None
    assert caused({"dry": frozenset({"B"})}, {"dry": frozenset({"B", "C"})}) == "dry"
    assert caused({}, {"dry": frozenset({"B"})}) == "dry"


def test_the_next_binding_of_a_generator_method_is_an_alternative():
    # One method, one decomposition per neighbour of A in alphabetical order: B, C.
    d = rhtn.Domain("bindings")
    d.add_action(lambda s, to: (to, s[1]), name="drive")

    @d.method("go")
    def via_any(s: State, goal: str):
        for town in ("B", "C"):
            yield [("drive", town), ("drive", goal)]

    d.directive("dry")(lambda s, agent: s[0] if s[0] in s[1] else None)
    install_plan_repair(d)
    agent = rhtn.Agent(d, rhtn.Adaptive(), name="t", tasks=[("go", "D")])
    decision = agent.decide(state("A", "B"))
    assert decision.action == ("drive", "C")
    assert decision.events[0].note == "the 2nd alternative tried, go(D) by via_any"
