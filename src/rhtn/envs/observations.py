"""Observations as layers of the grid: fixed-shape ``float32`` arrays of 0s and 1s.

An observation is a stack of ``height`` x ``width`` layers, one per kind of thing, indexed
``[layer, y, x]`` (channels first, ``y`` the row, as the painter's pictures are). A cell
holds 1.0 where the layer's thing is and 0.0 elsewhere:

- O-RESCHU, for each agent (:data:`ORESCHU_LAYERS`): its own cell, the other agents'
  cells, the red zones' cells, its destination;
- MONSTER (:data:`MONSTER_LAYERS`): the NPC's cell, the monsters' cells, the gold cell
  it is sent to (none once every goal is resolved), the cells that still hold gold.

The shape depends on the grid only, never on the episode, so one Box space fits them all.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import TYPE_CHECKING

import numpy as np

from rhtn.worlds.registry import MONSTER, ORESCHU

if TYPE_CHECKING:
    from gymnasium import spaces

    from rhtn.worlds.grid import Board, Cell
    from rhtn.worlds.monster import Monster
    from rhtn.worlds.oreschu import Oreschu

ORESCHU_LAYERS: tuple[str, ...] = ORESCHU.layer_names
"""The layers of an O-RESCHU agent's observation, in order (its registry entry's)."""

MONSTER_LAYERS: tuple[str, ...] = MONSTER.layer_names
"""The layers of the MONSTER NPC's observation, in order (its registry entry's)."""


def layer_space(layers: int, width: int, height: int) -> spaces.Box:
    """The Box of ``layers`` grid layers of ``height`` x ``width`` cells, each 0 or 1."""
    from gymnasium import spaces

    return spaces.Box(0.0, 1.0, shape=(layers, height, width), dtype=np.float32)


def oreschu_observation(world: Oreschu, agent: int) -> np.ndarray:
    """What O-RESCHU agent ``agent`` sees: :data:`ORESCHU_LAYERS` over the grid."""
    return oreschu_observations(world, (agent,))[agent]


def oreschu_observations(world: Oreschu, agents: Iterable[int]) -> dict[int, np.ndarray]:
    """The observations of several O-RESCHU agents of one state, by agent id.

    The layers every agent shares (the red zones) are painted once and copied.
    """
    board = world.board
    state = world.state
    shared = np.zeros((len(ORESCHU_LAYERS), board.height, board.width), dtype=np.float32)
    _paint_hazards(shared[2], board)
    for x, y in state.cells:
        shared[1, y, x] = 1.0
    observations = {}
    for agent in agents:
        obs = shared.copy()
        x, y = state.cells[agent]
        obs[0, y, x] = 1.0
        # The "others" layer counts every agent but this one: clear its cell unless
        # another agent stands there too.
        if state.cells.count((x, y)) == 1:
            obs[1, y, x] = 0.0
        target = state.goal_cell(agent)
        if target is not None:
            obs[3, target[1], target[0]] = 1.0
        observations[agent] = obs
    return observations


def monster_observation(world: Monster) -> np.ndarray:
    """What MONSTER's NPC sees: :data:`MONSTER_LAYERS` over the grid."""
    board = world.board
    state = world.state
    obs = np.zeros((len(MONSTER_LAYERS), board.height, board.width), dtype=np.float32)
    x, y = state.cells[0]
    obs[0, y, x] = 1.0
    _paint_hazards(obs[1], board)
    target = state.goal_cell(0)
    if target is not None:
        obs[2, target[1], target[0]] = 1.0
    for (gx, gy), coins in zip(board.goal_cells, world.coins, strict=True):
        if coins:
            obs[3, gy, gx] = 1.0
    return obs


def _paint_hazards(layer: np.ndarray, board: Board) -> None:
    """Set the cells of every hazard on the map (its square from the top-left corner)."""
    s = board.size
    corner: Cell | None
    for corner in board.hazards:
        if corner is not None:
            x, y = corner
            layer[y:y + s, x:x + s] = 1.0
