"""A directive shield for any policy: R-HTN's RepairTasksIfNeeded in front of every action.

:class:`DirectiveShield` wraps :class:`~rhtn.envs.MonsterEnv` (Gymnasium) or
:class:`~rhtn.envs.OreschuEnv` (PettingZoo). Whatever chooses the actions, a learned
policy or a random one, each agent's proposed move is checked at its turn, on the state
it would act in, by an R-HTN :class:`~rhtn.rebel.agent.Agent` whose task list is that one
move: the agent runs Algorithm 1's RepairTasksIfNeeded with the world's own directives
(every directive on the current state ``s``, then on the projection ``a0(s)``) and
answers the D-discrepancy with the world's own repairs. What the agent decides is done:

- ``"nonadaptive"``: on any D-discrepancy the agent abandons its goal instead of moving
  (docs/worlds.md: O-RESCHU's agent then stays where it is for good, MONSTER's user assigns the
  next gold cell);
- ``"adaptive"``: the move is replaced by the repair's (docs/worlds.md: the safe move closest to
  the goal; MONSTER's Coward gives up a gold cell that holds a monster); with no safe
  move at all the agent stops.

``info["shield"]`` (per agent under PettingZoo) lists the step's interventions, each
with the decision's sentence ("agent 0 refused down(0): it would step onto monster 4
(projected D-discrepancy); took left(0) instead, 7 steps from pink instead of 9").
``shield.interventions`` keeps the episode's, as :class:`Intervention` values.

"Stay" is checked too, as an action that changes nothing: staying inside a hazard is an
immediate D-discrepancy. A move off the grid, which the world executes as staying, is
checked as staying.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import gymnasium
from pettingzoo import ParallelEnv
from pettingzoo.utils.wrappers import BaseParallelWrapper

from rhtn.envs.driver import Order, WorldDriver
from rhtn.errors import ConfigError
from rhtn.htn.domain import Domain
from rhtn.rebel import decision as _decision
from rhtn.rebel.agent import Agent
from rhtn.rebel.decision import ABANDONED, ACTED, Decision
from rhtn.rebel.policies import Policy, PolicyLike
from rhtn.worlds.simulator import GridWorld
from rhtn.worlds.strategies import Strategy
from rhtn.worlds.variants import DEFAULT_VARIANT, careful_variants, choose

REPAIRED = _decision.REPAIRED
"""An intervention that replaced the proposed move by the repair's."""
ABANDONED_GOAL = _decision.ABANDONED
"""An intervention in which the agent abandoned its goal instead of moving."""
STOPPED = "stopped"
"""An intervention in which the agent, with no safe move at all, stopped for good."""
WENT_AHEAD = _decision.UNCHANGED
"""A D-discrepancy the policy answered by keeping the move (a Policy of one's own may)."""


@dataclass(frozen=True, slots=True)
class Intervention:
    """One D-discrepancy the shield met in a proposed move, and what came of it.

    Attributes:
        agent: the world's id of the agent.
        tick: the tick the move was proposed for (1 for the first step).
        proposed: the proposed move (one of :data:`~rhtn.worlds.grid.MOVES`).
        executed: the move executed instead, or None when the agent abandoned or stopped.
        response: :data:`REPAIRED`, :data:`ABANDONED_GOAL`, :data:`STOPPED`, or
            :data:`WENT_AHEAD` when the policy kept the move despite the D-discrepancy.
        decision: the R-HTN decision behind it, with its D-discrepancy events.
        sentence: the decision as a sentence.
    """

    agent: int
    tick: int
    proposed: str
    executed: str | None
    response: str
    decision: Decision
    sentence: str

    def to_dict(self, domain: Domain | None = None) -> dict[str, Any]:
        """A JSON-ready dict: these fields, the decision as :meth:`Decision.to_dict` gives it."""
        decision = self.decision.to_dict(domain.format_task) if domain else self.decision.to_dict()
        return {
            "agent": self.agent,
            "tick": self.tick,
            "proposed": self.proposed,
            "executed": self.executed,
            "response": self.response,
            "sentence": self.sentence,
            "decision": decision,
        }


def shield_policy(policy: PolicyLike) -> tuple[Policy, Strategy]:
    """The policy a shield applies and its repair strategy: a careful variant by name
    (:data:`rhtn.worlds.variants.VARIANTS`: ``"adaptive"``, ``"nonadaptive"``,
    ``"adaptive-plan"``, ...), or a Policy class or object that heeds directives."""
    chosen = choose(policy)
    if not chosen.policy.heeds_directives:
        raise ConfigError(
            f"a shield with the {chosen.name} policy would let every action through; "
            f"choose one that heeds directives: {', '.join(careful_variants())}"
        )
    return chosen.policy, chosen.strategy


def shield_domain(domain: Domain) -> Domain:
    """The world's domain with one more action, ``stay``, so a stay can be checked like a move.

    Everything else is the world's own: the same action and method functions, the same
    :class:`~rhtn.rebel.directives.Directive` objects, the same repair procedures.
    """
    shielded = domain.copy()
    if "stay" not in shielded.actions:
        shielded.add_action(_stay, name="stay")
    return shielded


def _stay(state: Any, agent: Any) -> Any:
    """Staying: the state is unchanged."""
    return state


class DirectiveCheck:
    """The guard a shield puts between the proposed moves and the world (a :data:`Guard`).

    Called at an agent's turn with the world and the proposed move, it lets one R-HTN
    agent decide on the task list ``[(move, agent)]`` in the world's current state and
    returns the :class:`~rhtn.envs.driver.Order` that decision amounts to, recording an
    :class:`Intervention` whenever it is not the proposed move.

    Attributes:
        policy: the policy the agents decide under.
        interventions: the episode's interventions, oldest first (cleared by :meth:`reset`).
        step_interventions: those of the current step (cleared by :meth:`begin_step`).
    """

    def __init__(self, policy: PolicyLike) -> None:
        self.policy, self.strategy = shield_policy(policy)
        self.interventions: list[Intervention] = []
        self.step_interventions: list[Intervention] = []
        self._source: Domain | None = None
        self._domain: Domain | None = None
        self._agents: dict[int, Agent] = {}

    def __getstate__(self) -> dict[str, Any]:
        """The policy and the interventions; the domain and its agents are rebuilt on use.

        The domain's actions and methods are closures, which cannot be pickled.
        """
        saved = dict(self.__dict__)
        saved.update(_source=None, _domain=None, _agents={})
        return saved

    def reset(self) -> None:
        """A new episode: forget the interventions."""
        self.interventions = []
        self.step_interventions = []

    def begin_step(self) -> None:
        """A new step: start its list of interventions."""
        self.step_interventions = []

    def domain_of(self, world: GridWorld) -> Domain:
        """The shield's view of ``world``'s domain for its variant's repair (built once)."""
        source = world.domain_for(self.strategy)
        if self._source is not source or self._domain is None:
            self._source = source
            self._domain = shield_domain(source)
            self._agents = {}
        return self._domain

    def __call__(self, world: GridWorld, agent: int, move: str) -> Order:
        """Check ``move`` for ``agent`` as RepairTasksIfNeeded would; the order to execute."""
        domain = self.domain_of(world)
        state = world.state
        task = (move, agent)
        if move == "stay" or domain.apply(state, task) is None:
            task = ("stay", agent)  # the world executes a move off the grid as staying
        checker = self._agents.get(agent)
        if checker is None:
            checker = self._agents[agent] = Agent(domain, self.policy, name=agent)
        checker.assign([task])
        # The tick the move is for, as run_episode numbers its decisions.
        decision = checker.decide(state, world.tick + 1)
        if decision.status == ACTED and not decision.events:
            return Order(move)
        if decision.status == ACTED:
            executed = decision.action[0]  # type: ignore[index]
            order = Order(executed)
            # A policy of one's own may answer a D-discrepancy by keeping the move.
            response = REPAIRED if executed != task[0] else WENT_AHEAD
        elif decision.status == ABANDONED:
            stopped = decision.events[-1].stop
            order = Order(abandon=True, stopped=stopped)
            executed, response = None, STOPPED if stopped else ABANDONED_GOAL
        else:  # a single applicable action always yields an action or an abandonment
            raise RuntimeError(
                f"the shield's agent {agent} could not decide on {task!r}: "
                f"{checker.explain(decision)}"
            )
        intervention = Intervention(
            agent, world.tick + 1, move, executed, response, decision,
            checker.explain(decision),
        )
        self.interventions.append(intervention)
        self.step_interventions.append(intervention)
        return order

    def step_records(self, agent: int) -> list[dict[str, Any]]:
        """The current step's interventions for ``agent``, as JSON-ready dicts."""
        return [i.to_dict(self._domain) for i in self.step_interventions if i.agent == agent]


def _driver_of(env: Any) -> WorldDriver:
    """The driver of the rhtn env under ``env``'s wrappers; refuses a second shield on it."""
    layer = env
    while layer is not None:
        if isinstance(layer, DirectiveShield | ParallelDirectiveShield):
            raise ConfigError(
                "this environment is already inside a DirectiveShield; one shield per "
                "environment checks every move already"
            )
        inner = layer.__dict__.get("env") if hasattr(layer, "__dict__") else None
        layer = inner if inner is not layer else None
    driver = getattr(env.unwrapped, "driver", None)
    if not isinstance(driver, WorldDriver):
        raise TypeError(
            f"DirectiveShield wraps rhtn's environments (MonsterEnv, OreschuEnv), whose "
            f"directives it checks; {type(env.unwrapped).__name__} has none"
        )
    return driver


class _Shield:
    """What both shields share: the check, the driver it guards, and the guarded step."""

    check: DirectiveCheck
    _driver: WorldDriver

    def _attach(self, env: Any, policy: PolicyLike) -> None:
        self.check = DirectiveCheck(policy)
        self._driver = _driver_of(env)

    @property
    def interventions(self) -> list[Intervention]:
        """The episode's interventions so far, oldest first."""
        return self.check.interventions

    def _guarded_step(self, step: Callable[[Any], Any], actions: Any) -> Any:
        """``step(actions)`` with every agent's move checked at its turn."""
        self.check.begin_step()
        with self._driver.guarded(self.check):
            return step(actions)


class DirectiveShield(_Shield, gymnasium.Wrapper, gymnasium.utils.RecordConstructorArgs):
    """Check every proposed action against the world's directives before it is executed.

    ``DirectiveShield(env, policy="adaptive")`` wraps the Gymnasium MONSTER env (or any
    wrapper around it); given a PettingZoo O-RESCHU env it returns a
    :class:`ParallelDirectiveShield` instead, which does the same for every agent.
    See the module docstring for what each policy does.

    Args:
        env: an rhtn environment, possibly wrapped.
        policy: ``"adaptive"`` (repair the move) or ``"nonadaptive"`` (abandon the goal),
            or a :class:`~rhtn.rebel.policies.Policy` of your own that heeds directives.

    >>> from rhtn.envs import MonsterEnv
    >>> env = DirectiveShield(MonsterEnv(), policy="adaptive")
    >>> obs, info = env.reset(seed=3)
    >>> obs, reward, terminated, truncated, info = env.step(2)
    >>> info["shield"]
    []
    """

    def __new__(cls, env: Any = None, policy: PolicyLike = DEFAULT_VARIANT) -> Any:
        # No env: unpickling, which restores the attributes itself.
        if env is not None and not isinstance(env, gymnasium.Env):
            return ParallelDirectiveShield(env, policy)
        return super().__new__(cls)

    def __init__(self, env: gymnasium.Env, policy: PolicyLike = DEFAULT_VARIANT) -> None:
        # Recorded so that the env's spec can recreate the shield (gymnasium.make, check_env).
        gymnasium.utils.RecordConstructorArgs.__init__(self, policy=policy)
        gymnasium.Wrapper.__init__(self, env)
        self._attach(env, policy)

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[Any, dict[str, Any]]:
        """Reset the env and forget the interventions of the last episode."""
        self.check.reset()
        return self.env.reset(seed=seed, options=options)

    def step(self, action: Any) -> tuple[Any, Any, bool, bool, dict[str, Any]]:
        """Step with the action checked at the agent's turn; ``info["shield"]`` lists changes."""
        obs, reward, terminated, truncated, info = self._guarded_step(self.env.step, action)
        info = dict(info)
        info["shield"] = self.check.step_records(0)
        return obs, reward, terminated, truncated, info


class ParallelDirectiveShield(_Shield, BaseParallelWrapper):
    """:class:`DirectiveShield` for a PettingZoo ``ParallelEnv``: every agent's action checked.

    Agents take their turns in id order, so each agent's move is checked on the state the
    agents before it left (their moves as executed, repairs included).
    ``infos[agent]["shield"]`` lists that agent's interventions in the step.
    """

    def __init__(self, env: ParallelEnv, policy: PolicyLike = DEFAULT_VARIANT) -> None:
        BaseParallelWrapper.__init__(self, env)
        self._attach(env, policy)

    def reset(
        self, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[Any, Any], dict[Any, dict[str, Any]]]:
        """Reset the env and forget the interventions of the last episode."""
        self.check.reset()
        return self.env.reset(seed=seed, options=options)

    def step(self, actions: dict[Any, Any]) -> tuple[
        dict[Any, Any], dict[Any, float], dict[Any, bool], dict[Any, bool], dict[Any, Any]
    ]:
        """Step with every action checked at its agent's turn; see :class:`DirectiveShield`."""
        obs, rewards, terminated, truncated, infos = self._guarded_step(self.env.step, actions)
        base = self.env.unwrapped
        infos = {
            name: {**info, "shield": self.check.step_records(base.agent_id(name))}
            for name, info in infos.items()
        }
        return obs, rewards, terminated, truncated, infos
