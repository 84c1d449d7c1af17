"""``decide(record=False)``, for callers that keep no record: the same decision, no chain."""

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
