"""Any registered world as a Gymnasium ``Env``: ``rhtn/World-v0``, a plugin's world included.

``WorldEnv(world="wildfire", p=0.2)`` (or ``gymnasium.make("rhtn/World-v0",
world="wildfire", p=0.2)``) plays the simulator of :data:`rhtn.worlds.registry.WORLDS`
that ``world`` names, one tick per step, through the same :class:`~rhtn.envs.driver.
WorldDriver` the two paper worlds' environments use (so :class:`~rhtn.envs.shield.
DirectiveShield` wraps it too):

- Action: one move per agent, ``MultiDiscrete([5] * agents)`` (0 stay, 1 up, 2 down,
  3 left, 4 right); a world of one agent takes a plain ``Discrete(5)``.
- Observation: per agent, the world's observation layers
  (:attr:`rhtn.worlds.registry.WorldInfo.layers`) over the grid, a
  ``(agents, layers, height, width)`` ``float32`` array of 0s and 1s.
- Reward: ``goal_reward`` (default 1) per goal reached in the step.
- ``info["cost"]``: the step's D-discrepancies, as Safety-Gymnasium reports costs.
- *terminated* once no agent is active; *truncated* at the tick cap otherwise.

The paper's worlds keep their own environments (:class:`~rhtn.envs.MonsterEnv`,
:func:`~rhtn.envs.oreschu_env`), whose rewards are theirs; this one is for any world.
"""

from __future__ import annotations

from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces

from rhtn.envs.driver import WorldDriver, move_of
from rhtn.envs.observations import layer_space
from rhtn.envs.rendering import RENDER_MODES, check_render_mode, render
from rhtn.worlds.grid import MOVES
from rhtn.worlds.registry import DEFAULT_WORLD, WorldInfo, world_named
from rhtn.worlds.simulator import ACTIVE

SEED_BOUND = 2**31
"""A reset without a seed draws the episode's seed below this from the env's generator."""


def observe(info: WorldInfo, world: Any) -> np.ndarray:
    """Every agent's observation of ``world``: its layers, ``(agents, layers, h, w)``."""
    board = world.board
    obs = np.zeros((len(world.state.cells), len(info.layers), board.height, board.width),
                   dtype=np.float32)
    for agent in range(len(world.state.cells)):
        for index, layer in enumerate(info.layers):
            for x, y in layer.cells(world, agent):
                obs[agent, index, y, x] = 1.0
    return obs


class WorldEnv(gymnasium.Env):
    """A registered world for Gymnasium (see the module docstring).

    Args:
        world: a name in :data:`rhtn.worlds.registry.WORLDS` (``"wildfire"``).
        render_mode: ``"rgb_array"``, ``"ansi"`` or None.
        cell_px: the side of a cell in ``rgb_array`` pictures.
        goal_reward: the reward of each goal reached.
        **config: the world's settings.
    """

    metadata: dict[str, Any] = {  # noqa: RUF012 (Gymnasium reads it as a class attribute)
        "render_modes": list(RENDER_MODES),
        "render_fps": 4,
    }

    def __init__(
        self,
        world: str = DEFAULT_WORLD,
        render_mode: str | None = None,
        cell_px: int = 24,
        goal_reward: float = 1.0,
        **config: Any,
    ) -> None:
        self.render_mode = check_render_mode(render_mode)
        self.cell_px = cell_px
        self.goal_reward = float(goal_reward)
        self.info = world_named(world)
        self.world = self.info.simulator(**config)
        self.driver = WorldDriver(self.world)
        c = self.world.config
        setting = self.info.simulator.agents_setting
        self.agents = 1 if setting is None else int(getattr(c, setting))
        layers = layer_space(len(self.info.layers), c.width, c.height)
        self.observation_space = spaces.Box(
            0.0, 1.0, shape=(self.agents, *layers.shape), dtype=np.float32
        )
        self.action_space: spaces.Space[Any] = (
            spaces.Discrete(len(MOVES)) if self.agents == 1
            else spaces.MultiDiscrete([len(MOVES)] * self.agents)
        )

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Start an episode: ``seed`` is the world's seed (``rhtn run WORLD --seed``'s map)."""
        super().reset(seed=seed)
        world_seed = seed if seed is not None else int(self.np_random.integers(SEED_BOUND))
        self.driver.reset(world_seed)
        return observe(self.info, self.world), self._info()

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """One tick with one move per agent; see the module docstring."""
        world = self.world
        if world.done:
            raise gymnasium.error.ResetNeeded("the episode is over; call reset() before step()")
        actions = [action] if self.agents == 1 else list(np.asarray(action).reshape(-1))
        if len(actions) != self.agents:
            raise ValueError(f"{action!r} is not one move for each of the {self.agents} agents")
        turns = self.driver.play_tick([move_of(a) for a in actions])
        goals = sum(turn.change("goals") for turn in turns)
        cost = sum(turn.change("discrepancies") for turn in turns)
        terminated = ACTIVE not in world.status
        truncated = not terminated and world.tick >= world.config.max_ticks
        info = self._info()
        info["cost"] = float(cost)
        return observe(self.info, world), self.goal_reward * goals, terminated, truncated, info

    def render(self) -> np.ndarray | str | None:
        """The current tick as an RGB array or a text map, per ``render_mode``."""
        return render(self.driver, self.render_mode, self.cell_px)

    def _info(self) -> dict[str, Any]:
        world = self.world
        return {"tick": world.tick, "status": list(world.status), "measures": world.measures()}
