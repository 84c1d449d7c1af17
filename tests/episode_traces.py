"""Small hand-drawn episode traces (docs/trace-format.md) for the pictures and the replay page.

O-RESCHU, 6 x 6, red zone 7 at (2, 2) (2 x 2), start S at (2, 5), two agents:

      x  0 1 2 3 4 5
    y 0  . P . . . .      P: goal 0 "pink" (agent 0's destination)
      1  . . . . G .      G: goal 1 "green" (agent 1's destination)
      2  . . Z Z . .      Z: red zone 7
      3  . . Z Z . .
      4  . . . . . .
      5  . . S . . .      S: the start, both agents on it at tick 0

Both go up first (vertical distance first). At tick 2 each would step up into the zone:
agent 0 refuses up(0) and takes left(0) (4 steps from pink; down and right leave 6);
agent 1 refuses up(1) and takes right(1) (4 from green; down and left leave 6), and
refuses again at tick 3, up into (3, 3), and takes right(1) (3; down and left leave 5).
Hand-checked paths:

    agent 0: (2,5) (2,4) (1,4) (1,3) (1,2) (1,1) (1,0)   reaches pink at tick 6
    agent 1: (2,5) (2,4) (3,4) (4,4) (4,3) (4,2) (4,1)   reaches green at tick 6

Decisions are built with the core's own :class:`rhtn.rebel.decision.Decision`, so their
``sentence`` fields are the real ones.
"""

from __future__ import annotations

import copy
from typing import Any

from rhtn.rebel.decision import ACTED, IDLE, REPAIRED, Decision, DirectiveEvent

WIDTH = HEIGHT = 6
START = (2, 5)
ZONE = {"id": 7, "cell": [2, 2], "size": 2}
ZONE_CELLS = [(2, 2), (3, 2), (2, 3), (3, 3)]
GOALS = [
    {"id": 0, "cell": [1, 0], "name": "pink", "color": "#ff69b4", "coins": 0},
    {"id": 1, "cell": [4, 1], "name": "green", "color": "#2e7d32", "coins": 0},
]
PATHS = {
    0: [(2, 5), (2, 4), (1, 4), (1, 3), (1, 2), (1, 1), (1, 0)],
    1: [(2, 5), (2, 4), (3, 4), (4, 4), (4, 3), (4, 2), (4, 1)],
}
MOVES = {  # the move that takes each agent from PATHS[a][t - 1] to PATHS[a][t]
    0: ["up", "left", "up", "up", "up", "up"],
    1: ["up", "right", "right", "up", "up", "up"],
}
LAST_TICK = 6
REFUSALS = {  # (agent, tick) -> (the refused move, the move taken instead, note)
    (0, 2): ("up", "left", "4 steps from pink"),
    (1, 2): ("up", "right", "4 steps from green"),
    (1, 3): ("up", "right", "3 steps from green"),
}


def oreschu_records(names: tuple[str, str] = ("0", "1")) -> list[dict[str, Any]]:
    """The O-RESCHU episode above as trace records: episode, ticks 0-6, decisions, measures."""
    episode = {
        "type": "episode",
        "version": 1,
        "domain": "oreschu",
        "agent": "adaptive",
        "p": 0.0,
        "seed": 3,
        "config": {"width": WIDTH, "height": HEIGHT},
        "config_hash": "hand-drawn",
        "width": WIDTH,
        "height": HEIGHT,
        "start": list(START),
        "hazard_kind": "red zone",
        "goals": copy.deepcopy(GOALS),
        "agents": [{"id": 0, "name": names[0], "goal": 0}, {"id": 1, "name": names[1], "goal": 1}],
    }
    records: list[dict[str, Any]] = [episode, _tick(0)]
    for tick in range(1, LAST_TICK + 1):
        for agent in (0, 1):
            records.append(_decision(agent, tick))
        records.append(_tick(tick))
    records.append({"type": "measures", **_measures(LAST_TICK)})
    return records


def cell_at(agent: int, tick: int) -> tuple[int, int]:
    """Where ``agent`` stands in the tick record ``tick``."""
    path = PATHS[agent]
    return path[min(tick, len(path) - 1)]


def _reached(agent: int, tick: int) -> bool:
    return tick >= len(PATHS[agent]) - 1


def _measures(tick: int) -> dict[str, int]:
    steps = sum(min(tick, len(PATHS[a]) - 1) for a in PATHS)
    goals = sum(1 for a in PATHS if _reached(a, tick))
    return {"goals": goals, "discrepancies": 0, "penalty": steps}


def _tick(tick: int) -> dict[str, Any]:
    agents = []
    for agent in (0, 1):
        steps = min(tick, len(PATHS[agent]) - 1)
        agents.append(
            {
                "id": agent,
                "cell": list(cell_at(agent, tick)),
                "status": "reached" if _reached(agent, tick) else "active",
                "goal": agent,
                "energy": 38 - steps,
            }
        )
    return {
        "type": "tick",
        "tick": tick,
        "hazards": [copy.deepcopy(ZONE)],
        "agents": agents,
        "measures": _measures(tick),
    }


def _decision(agent: int, tick: int) -> dict[str, Any]:
    goal = ("reach", agent, GOALS[agent]["name"])
    if tick > len(MOVES[agent]):
        return Decision(agent, IDLE, None, tick=tick).to_dict()
    move = (MOVES[agent][tick - 1], agent)
    events: tuple[DirectiveEvent, ...] = ()
    if (agent, tick) in REFUSALS:
        refused, taken, note = REFUSALS[(agent, tick)]
        events = (
            DirectiveEvent(
                kind="projected",
                directive="avoid red zone 7",
                witness=7,
                violation="it would enter red zone 7",
                action=(refused, agent),
                response=REPAIRED,
                replacement=(taken, agent),
                alternatives=(((taken, agent), 0),),
                note=note,
                tasks=((taken, agent), goal),
            ),
        )
    chain = ((goal, "navigate_distant"), (move, None))
    return Decision(agent, ACTED, move, chain, events, tick=tick, task=goal).to_dict()


def monster_records() -> list[dict[str, Any]]:
    """A 6 x 6 MONSTER episode: monster 4 at (3, 1), gold at (0, 0) and (5, 5), one NPC.

        x  0 1 2 3 4 5
      y 0  g . . . . .      g: gold 0 "gold" (5 coins), the NPC's goal
        1  . . . M M .      M: monster 4, 10 hp
        2  . . . M M .
        3  . . . . . .
        4  . . . . . .
        5  . . S . . h      h: gold 1 "silver" (5 coins); S: start

    The NPC walks up from (2, 5) to (2, 0) in five ticks, then left twice and collects
    gold 0 at tick 7.
    """
    goals = [
        {"id": 0, "cell": [0, 0], "name": "gold", "color": "#ffd700", "coins": 5},
        {"id": 1, "cell": [5, 5], "name": "silver", "color": "#9e9e9e", "coins": 5},
    ]
    episode = {
        "type": "episode",
        "version": 1,
        "domain": "monster",
        "agent": "adaptive",
        "p": 0.0,
        "seed": 1,
        "config": {},
        "config_hash": "hand-drawn",
        "width": 6,
        "height": 6,
        "start": [2, 5],
        "hazard_kind": "monster",
        "goals": goals,
        "agents": [{"id": 0, "name": "npc", "goal": 0}],
    }
    path = [(2, 5), (2, 4), (2, 3), (2, 2), (2, 1), (2, 0), (1, 0), (0, 0)]
    records: list[dict[str, Any]] = [episode]
    for tick, cell in enumerate(path):
        got = tick == len(path) - 1
        records.append(
            {
                "type": "tick",
                "tick": tick,
                "hazards": [{"id": 4, "cell": [3, 1], "size": 2, "hp": 10}],
                "agents": [
                    {
                        "id": 0,
                        "cell": list(cell),
                        "status": "active",
                        "goal": 1 if got else 0,
                        "hp": 10,
                    }
                ],
                "gold": [0 if got else 5, 5],
                "measures": {
                    "goals": int(got),
                    "gold": 5 if got else 0,
                    "deaths": 0,
                    "discrepancies": 0,
                },
            }
        )
    records.append({"type": "measures", "goals": 1, "gold": 5, "deaths": 0, "discrepancies": 0})
    return records


def dominant_colour(image: Any, cell: tuple[int, int], cell_px: int, top: int = 0) -> tuple:
    """The most frequent RGB colour inside ``cell`` (inside its grid lines) of an RGB array.

    ``top`` is the height of anything drawn above the map (a caption strip).
    """
    from collections import Counter

    x, y = cell
    box = image[
        top + y * cell_px + 1 : top + (y + 1) * cell_px - 1, x * cell_px + 1 : (x + 1) * cell_px - 1
    ]
    counts = Counter(tuple(int(v) for v in pixel) for pixel in box.reshape(-1, 3))
    return counts.most_common(1)[0][0]


def disc_colours(image: Any, cell: tuple[int, int], cell_px: int, top: int = 0) -> set:
    """The colours of a lone agent's disc in ``cell``, sampled left, right, above and below
    its id label, between the label and the disc's outline."""
    x, y = cell
    cx, cy = x * cell_px + cell_px // 2, top + y * cell_px + cell_px // 2
    d = round(cell_px * 0.3)
    return {
        tuple(int(v) for v in image[cy + dy, cx + dx])
        for dx, dy in ((-d, 0), (d, 0), (0, -d), (0, d))
    }
