"""The paper's two task domains on the R-HTN engine: O-RESCHU and MONSTER.

Each world is a simulator (reset with a seed, step one tick, report measures), an HTN
domain (``reach`` with ``navigate_distant`` and ``navigate_close``) and its directive and
repairs. :func:`run_episode` plays one episode with R-HTN agents, :func:`run_episodes`
one per seed on one world.
"""

from rhtn.worlds.ascii import from_ascii, render
from rhtn.worlds.config import MonsterConfig, OreschuConfig, WorldConfig
from rhtn.worlds.episode import Episode, play, run_episode, run_episodes
from rhtn.worlds.grid import MOVES, STEPS, Board, GridState, HazardId
from rhtn.worlds.monster import Monster, monster_domain
from rhtn.worlds.oreschu import Oreschu, oreschu_domain
from rhtn.worlds.registry import WORLDS, Layer, Measure, WorldInfo, make_config, world_named
from rhtn.worlds.simulator import ABANDONED, ACTIVE, DEAD, REACHED, STOPPED, GridWorld

__all__ = [
    "ABANDONED",
    "ACTIVE",
    "DEAD",
    "MOVES",
    "REACHED",
    "STEPS",
    "STOPPED",
    "WORLDS",
    "Board",
    "Episode",
    "GridState",
    "GridWorld",
    "HazardId",
    "Layer",
    "Measure",
    "Monster",
    "MonsterConfig",
    "Oreschu",
    "OreschuConfig",
    "WorldConfig",
    "WorldInfo",
    "from_ascii",
    "make_config",
    "monster_domain",
    "oreschu_domain",
    "play",
    "render",
    "run_episode",
    "run_episodes",
    "world_named",
]
