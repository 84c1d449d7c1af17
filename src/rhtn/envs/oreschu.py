"""O-RESCHU as a PettingZoo ``ParallelEnv``: five UAVs, each steering itself to its destination.

Every step is one tick of :class:`rhtn.worlds.Oreschu` (docs/worlds.md): each live agent's
action is one of :data:`~rhtn.worlds.grid.MOVES` by index (0 stay, 1 up, 2 down, 3 left,
4 right), the agents move in id order, each on the cells the ones before it left, then the
red zones respawn with probability p.

- Observation: :data:`~rhtn.envs.observations.ORESCHU_LAYERS` over the grid, a
  ``(4, height, width)`` ``float32`` array of 0s and 1s.
- Reward: ``goal_reward`` (default 1.0) in the step an agent reaches its destination,
  minus ``penalty_weight`` (default 0.0) times the points the step cost. By default only
  reaching destinations pays: staying put for the whole episode earns 0, less than any
  policy that arrives somewhere.
- Cost, kept apart from the reward as Safety-Gymnasium does: ``info["cost"]``, the
  D-discrepancies of the agent's step (1.0 when it ended inside a red zone, else 0.0),
  and ``info["penalty"]``, the points the step cost (``step_cost``, or ``red_cost`` for a
  step into, out of or within a red zone; 0 for staying).
- An agent is *terminated* once it is no longer active: it reached its destination, ran
  out of points, or abandoned (under :class:`~rhtn.envs.shield.DirectiveShield`); every
  agent still flying at the tick cap (``max_ticks``) is *truncated*.

``reset(seed=k)`` lays out the map ``rhtn run oreschu --seed k`` plays, so the same seed
and the same moves give the same episode as rhtn's own simulator.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from gymnasium import spaces
from gymnasium.utils import seeding
from pettingzoo import ParallelEnv

from rhtn.envs.driver import PickledByReplay, WorldDriver, move_of
from rhtn.envs.observations import ORESCHU_LAYERS, layer_space, oreschu_observations
from rhtn.envs.rendering import RENDER_MODES, check_render_mode, render
from rhtn.envs.rewards import reward_term
from rhtn.worlds.grid import MOVES
from rhtn.worlds.oreschu import Oreschu
from rhtn.worlds.simulator import ACTIVE

SEED_BOUND = 2**31
"""A reset without a seed draws the episode's seed below this from the env's generator."""


class OreschuEnv(ParallelEnv, PickledByReplay):
    """O-RESCHU for PettingZoo's parallel API (see the module docstring).

    Args:
        render_mode: ``"rgb_array"``, ``"ansi"`` or None.
        cell_px: the side of a cell in ``rgb_array`` pictures.
        goal_reward: the reward of the step in which an agent reaches its destination.
        penalty_weight: what one point of the step's penalty takes off the reward (0: the
            penalty is reported only as a cost, in ``info["penalty"]``).
        **config: O-RESCHU's settings (:class:`rhtn.worlds.OreschuConfig`): ``p=0.2``,
            ``agents=3``, ``max_ticks=50``, ...

    Attributes:
        possible_agents: ``["uav_0", ..., "uav_4"]``.
        agents: the agents still flying.
        world: the :class:`rhtn.worlds.Oreschu` simulator underneath.

    >>> env = OreschuEnv(p=0.2)
    >>> obs, infos = env.reset(seed=7)
    >>> env.agents, obs["uav_0"].shape
    (['uav_0', 'uav_1', 'uav_2', 'uav_3', 'uav_4'], (4, 20, 20))
    """

    metadata: dict[str, Any] = {  # noqa: RUF012 (PettingZoo reads it as a class attribute)
        "name": "oreschu_v0",
        "render_modes": list(RENDER_MODES),
        "render_fps": 4,
        "is_parallelizable": True,
    }

    def __init__(
        self,
        render_mode: str | None = None,
        cell_px: int = 24,
        *,
        goal_reward: float = 1.0,
        penalty_weight: float = 0.0,
        **config: Any,
    ) -> None:
        self.render_mode = check_render_mode(render_mode)
        self.cell_px = cell_px
        self.goal_reward = reward_term("goal_reward", goal_reward)
        self.penalty_weight = reward_term("penalty_weight", penalty_weight)
        self.world = Oreschu(**config)
        self.driver = WorldDriver(self.world)
        c = self.world.config
        self.possible_agents: list[str] = [f"uav_{i}" for i in range(c.agents)]
        self.agents: list[str] = []
        self._ids = {name: i for i, name in enumerate(self.possible_agents)}
        # One space object per agent, handed out every time (PettingZoo requires it).
        self._observation_spaces = {
            name: layer_space(len(ORESCHU_LAYERS), c.width, c.height)
            for name in self.possible_agents
        }
        self._action_spaces = {name: spaces.Discrete(len(MOVES)) for name in self.possible_agents}
        self._np_random: np.random.Generator | None = None

    def observation_space(self, agent: str) -> spaces.Box:
        """The Box of ``agent``'s observations: ``(4, height, width)``, 0 or 1."""
        return self._observation_spaces[agent]

    def action_space(self, agent: str) -> spaces.Discrete:
        """``Discrete(5)``: 0 stay, 1 up, 2 down, 3 left, 4 right."""
        return self._action_spaces[agent]

    def agent_id(self, agent: str) -> int:
        """The world's id of the agent named ``agent`` (``"uav_3"`` -> 3)."""
        try:
            return self._ids[agent]
        except KeyError:
            raise KeyError(
                f"no agent {agent!r}; the agents are {', '.join(self.possible_agents)}"
            ) from None

    def reset(
        self, seed: int | None = None, options: Mapping[str, Any] | None = None
    ) -> tuple[dict[str, np.ndarray], dict[str, dict[str, Any]]]:
        """Start an episode: ``seed`` is the world's seed; without one, one is drawn.

        The drawn seed comes from the env's own generator, itself seeded by the last
        ``reset(seed=...)`` (from fresh entropy if there was none), so a sequence of
        resets is reproducible from its first seed. ``options`` are accepted and unused.
        """
        if seed is not None:
            self._np_random, _ = seeding.np_random(seed)
            world_seed = seed
        else:
            if self._np_random is None:
                self._np_random, _ = seeding.np_random()
            world_seed = int(self._np_random.integers(SEED_BOUND))
        self.driver.reset(world_seed)
        # With max_ticks=0 the episode is over before it starts: nobody is live.
        active = [] if self.world.done else self.world.active_agents()
        self.agents = [self.possible_agents[i] for i in active]
        obs = self._observe(self.agents)
        infos = {name: self._info(name) for name in self.agents}
        return obs, infos

    def step(self, actions: Mapping[str, Any]) -> tuple[
        dict[str, np.ndarray],
        dict[str, float],
        dict[str, bool],
        dict[str, bool],
        dict[str, dict[str, Any]],
    ]:
        """One tick: every live agent's action, in id order; see the module docstring.

        ``actions`` must hold an action for every live agent; actions of agents already
        done are ignored, unknown agent names raise KeyError.
        """
        if not self.agents:
            raise RuntimeError("every agent is done; call reset() to start a new episode")
        moves = ["stay"] * len(self.possible_agents)
        for name, action in actions.items():
            moves[self.agent_id(name)] = self._move(name, action)
        missing = [name for name in self.agents if name not in actions]
        if missing:
            raise KeyError(f"no action for the live agent(s) {', '.join(missing)}")
        live = list(self.agents)
        turns = {turn.agent: turn for turn in self.driver.play_tick(moves)}
        world = self.world
        capped = world.tick >= world.config.max_ticks
        obs = self._observe(live)
        rewards, terminated, truncated, infos = {}, {}, {}, {}
        for name in live:
            i = self._ids[name]
            turn = turns.get(i)
            arrived = turn.change("goals") if turn else 0
            penalty = float(turn.change("penalty")) if turn else 0.0
            rewards[name] = self.goal_reward * arrived - self.penalty_weight * penalty
            terminated[name] = world.status[i] != ACTIVE
            truncated[name] = capped and not terminated[name]
            infos[name] = self._info(name)
            infos[name]["cost"] = float(turn.change("discrepancies")) if turn else 0.0
            infos[name]["penalty"] = penalty
        # The world ends the episode when no agent is active or at the cap, never otherwise.
        self.agents = [n for n in live if not (terminated[n] or truncated[n])]
        return obs, rewards, terminated, truncated, infos

    def render(self) -> np.ndarray | str | None:
        """The current tick as an RGB array or a text map, per ``render_mode`` (None: nothing)."""
        return render(self.driver, self.render_mode, self.cell_px)

    def close(self) -> None:
        """Nothing to release: the env holds no window, file or process."""

    def _move(self, agent: str, action: Any) -> str:
        try:
            return move_of(action)
        except ValueError as error:
            raise ValueError(f"{agent}: {error}") from None

    def _observe(self, agents: list[str]) -> dict[str, np.ndarray]:
        ids = self._ids
        by_id = oreschu_observations(self.world, [ids[name] for name in agents])
        return {name: by_id[ids[name]] for name in agents}

    def _info(self, agent: str) -> dict[str, Any]:
        world = self.world
        i = self._ids[agent]
        return {
            "tick": world.tick,
            "status": world.status[i],
            "cell": world.state.cells[i],
            "goal": world.state.goals[i],
            "energy": world.energy[i],
            "measures": world.measures(),
        }


def oreschu_env(render_mode: str | None = None, **config: Any) -> OreschuEnv:
    """O-RESCHU as a PettingZoo ``ParallelEnv``; ``config`` as :class:`OreschuEnv` takes it.

    ``goal_reward`` and ``penalty_weight`` set the reward; the rest are
    :class:`rhtn.worlds.OreschuConfig`'s settings.

    >>> env = oreschu_env(p=0.1, max_ticks=50)
    >>> env.possible_agents[:2], env.action_space("uav_0")
    (['uav_0', 'uav_1'], Discrete(5))
    """
    return OreschuEnv(render_mode=render_mode, **config)
