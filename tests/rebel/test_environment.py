"""The online loop and the simulated environment."""

import pytest

import rhtn
from gridworld import make_domain, parse


def test_run_online_stops_when_the_agent_is_idle():
    agent = rhtn.Agent(make_domain(), rhtn.Adaptive(), name=0, tasks=[("reach", 0, (2, 0))])
    env = rhtn.SimulatedEnvironment(agent.domain, parse("A.G"))
    statuses = [d.status for d in rhtn.run_online(agent, env)]
    assert statuses == ["acted", "acted", "idle"]
    assert env.state.pos == ((2, 0),)


def test_run_online_honours_max_steps():
    agent = rhtn.Agent(make_domain(), rhtn.Adaptive(), name=0, tasks=[("reach", 0, (5, 0))])
    env = rhtn.SimulatedEnvironment(agent.domain, parse("A....G"))
    assert len(list(rhtn.run_online(agent, env, max_steps=2))) == 2


def test_environment_refuses_an_inapplicable_action():
    env = rhtn.SimulatedEnvironment(make_domain(), parse("A"))
    with pytest.raises(RuntimeError, match="not applicable"):
        env.execute(("up", 0))
