"""``decide(record=False)`` and ``decide_action``, for callers that keep no record: the same
decision, without its chain or without any Decision at all."""

import pytest

from rhtn.rebel.agent import Agent
from rhtn.rebel.decision import ABANDONED, ACTED
from rhtn.worlds import Oreschu
from rhtn.worlds.simulator import ACTIVE


def _play(seeds, make_agent, decide):
    """Play O-RESCHU episodes (p = 0.4) with two equal agents per goal, ``kept`` and ``fast``.

    ``decide(kept, fast, world)`` makes both decide, asserts what it compares, and returns
    ``(status, action, stopped)``, which the world then applies to the agent.
    """
    for seed in seeds:
        world = Oreschu(p=0.4)
        world.reset(seed)
        pairs = [
            tuple(make_agent(world.domain, i, goal) for _ in range(2))
            for i, goal in enumerate(world.state.goals)
        ]
        while not world.done:
            for i, (kept, fast) in enumerate(pairs):
                if world.status[i] != ACTIVE:
                    continue
                status, action, stopped = decide(kept, fast, world)
                if status == ACTED:
                    world.act(i, action[0])
                else:
                    world.abandon(i, stopped=stopped)
                if world.done:
                    break
            world.end_tick()


def test_a_decision_without_record_is_the_same_decision_without_its_chain():
    compared = 0

    def decide(kept, fast, world):
        nonlocal compared
        full = kept.decide(world.state, world.tick + 1)
        bare = fast.decide(world.state, world.tick + 1, record=False)
        assert bare.chain == () and full.chain
        assert (bare.status, bare.action, bare.events, bare.tick, bare.task) == (
            full.status, full.action, full.events, full.tick, full.task)
        compared += 1
        stopped = full.status == ABANDONED and bool(full.events) and full.events[-1].stop
        return full.status, full.action, stopped

    _play(range(6), lambda domain, i, goal: Agent(domain, name=i, tasks=[("reach", i, goal)]),
          decide)
    assert compared > 300


@pytest.mark.parametrize("policy", ["compliant", "nonadaptive", "adaptive"])
@pytest.mark.parametrize("lookahead", [1, 3])
def test_decide_action_takes_the_decision_decide_takes(policy, lookahead):
    statuses = set()

    def decide(kept, fast, world):
        full = kept.decide(world.state, world.tick + 1)
        status, action, stop = fast.decide_action(world.state)
        assert (status, action, stop) == (full.status, full.action, full.stopped)
        assert fast.tasks == kept.tasks
        statuses.add(status)
        return status, action, stop

    _play(range(4), lambda domain, i, goal: Agent(domain, policy, name=i,
                                                  tasks=[("reach", i, goal)],
                                                  lookahead=lookahead), decide)
    assert ACTED in statuses
    if policy != "compliant":
        assert ABANDONED in statuses


def _line_with_a_wall(checked):
    """A line 0..4 whose cell 2 breaks the directive ``wall``; ``checked`` counts its checks."""
    from rhtn.htn.domain import Domain

    domain = Domain("line")
    domain.add_action(lambda x: x + 1, name="right")
    domain.add_method("go", lambda x, g: [("right",), ("go", g)] if x < g else None)
    domain.add_method("go", lambda x, g: [] if x == g else None)

    @domain.directive("wall")
    def wall(x, agent):
        checked.append(x)
        return x == 2

    return domain


def test_compliant_decide_action_checks_no_directive_but_decide_records_what_it_ignores():
    checked: list[int] = []
    domain = _line_with_a_wall(checked)
    fast = Agent(domain, "compliant", tasks=[("go", 4)])
    assert [fast.decide_action(x)[:2] for x in (0, 1, 2)] == [
        (ACTED, ("right",)), (ACTED, ("right",)), (ACTED, ("right",))]
    assert checked == []  # nobody keeps the ignored events: nothing to check
    kept = Agent(domain, "compliant", tasks=[("go", 4)])
    decisions = [kept.decide(x) for x in (0, 1, 2)]
    assert [d.action for d in decisions] == [("right",)] * 3
    assert [len(d.events) for d in decisions] == [0, 1, 1]
    assert checked  # decide checks, so that its events show what Compliant ignored
