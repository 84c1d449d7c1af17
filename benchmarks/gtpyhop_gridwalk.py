"""A grid walk written for GTPyhop, the way a GTPyhop user would write it.

UAVs walk to their goal cells on an open grid, one step at a time, a step reducing the
larger remaining distance first (vertical on a tie): the navigation of the paper's
worlds without their red zones. ``bench_gtpyhop.py`` imports this module twice, as it
is (planning with GTPyhop 2.0.2) and through :func:`rhtn.gtpyhop.import_unchanged`
(planning with rhtn.gtpyhop), and plans the same walks in rhtn's own API too. The grid's
size is a rigid relation outside the state, as GTPyhop's examples keep theirs; the
state holds where each UAV is.
"""

import gtpyhop

the_domain = gtpyhop.Domain(__name__)

rigid = gtpyhop.State("rigid relations")
rigid.width = rigid.height = 1000


def _move(state, agent, dx, dy):
    x, y = state.loc[agent]
    x += dx
    y += dy
    if 0 <= x < rigid.width and 0 <= y < rigid.height:
        state.loc[agent] = (x, y)
        return state
    return False


def up(state, agent):
    """Move one cell up (y - 1)."""
    return _move(state, agent, 0, -1)


def down(state, agent):
    """Move one cell down (y + 1)."""
    return _move(state, agent, 0, 1)


def left(state, agent):
    """Move one cell left (x - 1)."""
    return _move(state, agent, -1, 0)


def right(state, agent):
    """Move one cell right (x + 1)."""
    return _move(state, agent, 1, 0)


gtpyhop.declare_actions(up, down, left, right)


def distance(cell, target):
    """The Manhattan distance between two cells."""
    return abs(cell[0] - target[0]) + abs(cell[1] - target[1])


def step_towards(cell, target):
    """The step of a shortest path: along the larger remaining distance, vertical on a tie."""
    dx, dy = target[0] - cell[0], target[1] - cell[1]
    if abs(dy) >= abs(dx):
        return "down" if dy > 0 else "up"
    return "right" if dx > 0 else "left"


def walk_distant(state, agent, target):
    """The target 2 or more cells away: one step closer, then walk on."""
    cell = state.loc[agent]
    if distance(cell, target) >= 2:
        return [(step_towards(cell, target), agent), ("walk", agent, target)]
    return False


def walk_close(state, agent, target):
    """The target adjacent: the one step onto it."""
    cell = state.loc[agent]
    if distance(cell, target) == 1:
        return [(step_towards(cell, target), agent)]
    return False


def arrived(state, agent, target):
    """Already there: nothing to do."""
    return [] if state.loc[agent] == target else False


gtpyhop.declare_task_methods("walk", walk_distant, walk_close, arrived)
