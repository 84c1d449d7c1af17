"""``decide(record=False)`` and ``decide_action``, for callers that keep no record: the same
decision, without its chain or without any Decision at all."""

import pytest

from rhtn.rebel.agent import Agent
from rhtn.rebel.decision import ABANDONED, ACTED
from rhtn.worlds import Oreschu
from rhtn.worlds.simulator import ACTIVE


def test_a_decision_without_record_is_the_same_decision_without_its_chain():
    compared = 0
    for seed in range(6):
        world = Oreschu(p=0.4)
        world.reset(seed)
        pairs = [
            tuple(Agent(world.domain, name=i, tasks=[("reach", i, goal)]) for _ in range(2))
            for i, goal in enumerate(world.state.goals)
        ]
        while not world.done:
            for i, (kept, fast) in enumerate(pairs):
                if world.status[i] != ACTIVE:
                    continue
                full = kept.decide(world.state, world.tick + 1)
                bare = fast.decide(world.state, world.tick + 1, record=False)
                assert bare.chain == () and full.chain
                assert (bare.status, bare.action, bare.events, bare.tick, bare.task) == (
                    full.status, full.action, full.events, full.tick, full.task)
                compared += 1
                if full.status == ACTED:
                    world.act(i, full.action[0])
                elif full.status == ABANDONED:
                    world.abandon(i, stopped=bool(full.events) and full.events[-1].stop)
                else:
                    world.abandon(i)
                if world.done:
                    break
            world.end_tick()
    assert compared > 300


@pytest.mark.parametrize("policy", ["compliant", "nonadaptive", "adaptive"])
@pytest.mark.parametrize("lookahead", [1, 3])
def test_decide_action_takes_the_decision_decide_takes(policy, lookahead):
    statuses = set()
    for seed in range(4):
        world = Oreschu(p=0.4)
        world.reset(seed)
        pairs = [
            tuple(Agent(world.domain, policy, name=i, tasks=[("reach", i, goal)],
                        lookahead=lookahead) for _ in range(2))
            for i, goal in enumerate(world.state.goals)
        ]
        while not world.done:
            for i, (kept, fast) in enumerate(pairs):
                if world.status[i] != ACTIVE:
                    continue
                full = kept.decide(world.state, world.tick + 1)
                status, action, stop = fast.decide_action(world.state)
                assert (status, action, stop) == (full.status, full.action, full.stopped)
                assert fast.tasks == kept.tasks
                statuses.add(status)
                if status == ACTED:
                    world.act(i, action[0])
                else:
                    world.abandon(i, stopped=stop)
                if world.done:
                    break
            world.end_tick()
    assert ACTED in statuses
    if policy != "compliant":
        assert ABANDONED in statuses
