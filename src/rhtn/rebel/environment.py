"""The online loop's other half: an environment that executes actions and reports states.

Algorithm 1, line 14: the agent's chosen action is *executed* and the state observed
afterwards may differ from the projection ``a0(s)``, because the world moves too.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from typing import Any, Protocol

from rhtn.htn.domain import Domain
from rhtn.htn.tasks import Task
from rhtn.rebel.agent import Agent
from rhtn.rebel.decision import ACTED, Decision


class Environment(Protocol):
    """What :func:`run_online` needs from a world: a state to observe and a way to act."""

    def observe(self) -> Any:
        """The current state, as the agent sees it."""
        ...

    def execute(self, action: Task) -> Any:
        """Execute ``action`` and return the state observed afterwards."""
        ...


class SimulatedEnvironment:
    """A world that executes actions with the domain's own transition functions.

    ``dynamics(state) -> state``, if given, moves the world after every action (a red
    zone drifting, a door closing), so the observed state can differ from ``a0(s)``.
    """

    def __init__(
        self, domain: Domain, state: Any, dynamics: Callable[[Any], Any] | None = None
    ) -> None:
        self.domain = domain
        self.state = state
        self.dynamics = dynamics

    def observe(self) -> Any:
        """The current state."""
        return self.state

    def execute(self, action: Task) -> Any:
        """Apply ``action``, then the world's own dynamics; return the new state."""
        new_state = self.domain.apply(self.state, action)
        if new_state is None:
            raise RuntimeError(f"{action!r} is not applicable in the environment's state")
        self.state = new_state if self.dynamics is None else self.dynamics(new_state)
        return self.state


def run_online(agent: Agent, env: Environment, *, max_steps: int = 10_000) -> Iterator[Decision]:
    """Let ``agent`` plan and act in ``env`` until it stops acting; yield every decision.

    The loop ends after the first decision that executes nothing (the agent is idle, has
    abandoned its task, or found no plan), or after ``max_steps`` actions.
    """
    state = env.observe()
    for tick in range(max_steps):
        decision = agent.decide(state, tick)
        yield decision
        if decision.status != ACTED:
            return
        state = env.execute(decision.action)  # type: ignore[arg-type]
