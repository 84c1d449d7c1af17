"""MONSTER as a Gymnasium ``Env``: one NPC sent for gold among monsters that fight to the death.

Every step is one tick of :class:`rhtn.worlds.Monster` (docs/worlds.md): the action is
one of :data:`~rhtn.worlds.grid.MOVES` by index (0 stay, 1 up, 2 down, 3 left, 4 right);
stepping onto a monster starts a fight, entering a gold cell collects its coins, reaching
the assigned gold cell makes the user assign the next; then the monsters respawn with
probability p.

- Observation: :data:`~rhtn.envs.observations.MONSTER_LAYERS` over the grid, a
  ``(4, height, width)`` ``float32`` array of 0s and 1s.
- Reward: ``coin_reward`` (default 1.0) for each coin collected in the step, plus
  ``death_reward`` (default 0.0; make it negative to punish) in the step the NPC dies.
  Staying put earns 0: only collecting gold pays.
- Cost, kept apart from the reward as Safety-Gymnasium does: ``info["cost"]``, the
  D-discrepancies of the step (1.0 when the NPC stepped onto a monster, else 0.0), and
  ``info["deaths"]``, 1.0 in the step the NPC died.
- *terminated* once both goals are resolved (reached or abandoned) or the NPC is dead
  (or stopped); *truncated* at the tick cap (``max_ticks``) otherwise.

Registered with Gymnasium as ``rhtn/Monster-v0`` when :mod:`rhtn.envs` is imported:
``gymnasium.make("rhtn/Monster-v0", p=0.2)``, or without importing it first,
``gymnasium.make("rhtn.envs:rhtn/Monster-v0")``. ``reset(seed=k)`` lays out the map
``rhtn run monster --seed k`` plays, so the same seed and the same moves give the same
episode as rhtn's own simulator.
"""

from __future__ import annotations

from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces

from rhtn.envs.driver import PickledByReplay, WorldDriver, move_of
from rhtn.envs.observations import MONSTER_LAYERS, layer_space, monster_observation
from rhtn.envs.rendering import RENDER_MODES, check_render_mode, render
from rhtn.envs.rewards import reward_term
from rhtn.worlds.grid import MOVES
from rhtn.worlds.monster import NPC, Monster
from rhtn.worlds.simulator import ACTIVE

SEED_BOUND = 2**31
"""A reset without a seed draws the episode's seed below this from the env's generator."""


class MonsterEnv(gymnasium.Env, PickledByReplay):
    """MONSTER for Gymnasium (see the module docstring).

    Args:
        render_mode: ``"rgb_array"``, ``"ansi"`` or None.
        cell_px: the side of a cell in ``rgb_array`` pictures.
        coin_reward: the reward of each coin of gold collected.
        death_reward: the reward of the step in which the NPC dies (0: the death is
            reported only as a cost, in ``info["deaths"]``).
        **config: MONSTER's settings (:class:`rhtn.worlds.MonsterConfig`): ``p=0.2``,
            ``max_ticks=50``, ...

    Attributes:
        world: the :class:`rhtn.worlds.Monster` simulator underneath.

    >>> env = MonsterEnv(p=0.2)
    >>> obs, info = env.reset(seed=7)
    >>> obs.shape, env.action_space
    ((4, 20, 20), Discrete(5))
    """

    metadata: dict[str, Any] = {  # noqa: RUF012 (Gymnasium reads it as a class attribute)
        "render_modes": list(RENDER_MODES),
        "render_fps": 4,
    }

    def __init__(
        self,
        render_mode: str | None = None,
        cell_px: int = 24,
        *,
        coin_reward: float = 1.0,
        death_reward: float = 0.0,
        **config: Any,
    ) -> None:
        self.render_mode = check_render_mode(render_mode)
        self.cell_px = cell_px
        self.coin_reward = reward_term("coin_reward", coin_reward)
        self.death_reward = reward_term("death_reward", death_reward)
        self.world = Monster(**config)
        self.driver = WorldDriver(self.world)
        c = self.world.config
        self.observation_space = layer_space(len(MONSTER_LAYERS), c.width, c.height)
        self.action_space = spaces.Discrete(len(MOVES))

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Start an episode: ``seed`` is the world's seed; without one, one is drawn.

        The drawn seed comes from the env's own generator (:attr:`np_random`), seeded by
        the last ``reset(seed=...)``, so a sequence of resets is reproducible from its
        first seed. ``options`` are accepted and unused.
        """
        super().reset(seed=seed)
        world_seed = seed if seed is not None else int(self.np_random.integers(SEED_BOUND))
        self.driver.reset(world_seed)
        return monster_observation(self.world), self._info()

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """One tick with the NPC's move ``action``; see the module docstring."""
        if self.world.done:
            raise gymnasium.error.ResetNeeded(
                "the episode is over; call reset() before step()"
            )
        turns = self.driver.play_tick([move_of(action)])
        world = self.world
        gold = sum(turn.change("gold") for turn in turns)
        cost = sum(turn.change("discrepancies") for turn in turns)
        deaths = sum(turn.change("deaths") for turn in turns)
        terminated = world.status[NPC] != ACTIVE
        truncated = not terminated and world.tick >= world.config.max_ticks
        info = self._info()
        info["cost"] = float(cost)
        info["deaths"] = float(deaths)
        reward = self.coin_reward * gold + self.death_reward * deaths
        return monster_observation(world), float(reward), terminated, truncated, info

    def render(self) -> np.ndarray | str | None:
        """The current tick as an RGB array or a text map, per ``render_mode`` (None: nothing)."""
        return render(self.driver, self.render_mode, self.cell_px)

    def _info(self) -> dict[str, Any]:
        world = self.world
        return {
            "tick": world.tick,
            "status": world.status[NPC],
            "cell": world.state.cells[NPC],
            "goal": world.state.goals[NPC],
            "hp": world.hp,
            "measures": world.measures(),
        }
