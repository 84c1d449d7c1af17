"""O-RESCHU's navigation domain written for GTPyhop, the way a GTPyhop user would write it.

The benchmark imports this module twice: as it is (planning with GTPyhop 2.0.2) and
through :func:`rhtn.gtpyhop.import_unchanged` (planning with rhtn). Its tasks and
methods are the paper's (SPEC section 2): ``reach(agent, goal)`` with
``navigate_distant`` and ``navigate_close``, a step reducing the vertical distance
first. The map (size, goal cells, red zones) is a rigid relation outside the state, as
GTPyhop's examples keep theirs; the state holds where each UAV is and where it goes.

:func:`adaptive_decision` is the Adaptive agent as GTPyhop can run it: re-plan the whole
path from the current state every tick, take the first action, check the directive on
the current and the projected state (Algorithm 1, lines 25-33) and steer around a red
zone (SPEC's repair). :func:`add_rebel_parts` gives the same directive and repair to
rhtn.gtpyhop's R-HTN agents instead, which plan only up to their next action.
"""

import gtpyhop
from rhtn.worlds.grid import manhattan, step_towards

the_domain = gtpyhop.Domain(__name__)

rigid = gtpyhop.State("rigid relations")
rigid.board = None  # the world's Board (size, goal cells, red zones); set for each episode

STEPS = ("up", "down", "left", "right")  # the repair's tie order
ABANDON = "abandon"


def state_of(grid_state):
    """The GTPyhop state of a world state: each UAV's cell and goal."""
    state = gtpyhop.State("oreschu")
    state.loc = dict(enumerate(grid_state.cells))
    state.goal = dict(enumerate(grid_state.goals))
    return state


def _move(state, agent, dx, dy):
    x, y = state.loc[agent]
    x += dx
    y += dy
    board = rigid.board
    if 0 <= x < board.width and 0 <= y < board.height:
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


def navigate_distant(state, agent, goal):
    """The goal 2 or more cells away: one step closer, then reach it."""
    cell, target = state.loc[agent], rigid.board.goal_cells[goal]
    if manhattan(cell, target) >= 2:
        return [(step_towards(cell, target), agent), ("reach", agent, goal)]
    return False


def navigate_close(state, agent, goal):
    """The goal adjacent: the one step onto it."""
    cell, target = state.loc[agent], rigid.board.goal_cells[goal]
    if manhattan(cell, target) == 1:
        return [(step_towards(cell, target), agent)]
    return False


gtpyhop.declare_task_methods("reach", navigate_distant, navigate_close)


def in_red_zone(state, agent):
    """The directive's predicate: the red zone the UAV is in, or None."""
    x, y = state.loc[agent]
    return rigid.board.hazard_at[y][x]


def steer(state, agent):
    """SPEC's repair: the safe step ending closest to the goal (ties: up, down, left, right)."""
    target = rigid.board.goal_cells[state.goal[agent]]
    best = None
    for step in STEPS:
        after = the_domain._action_dict[step](state.copy(), agent)
        if after is False or in_red_zone(after, agent) is not None:
            continue
        distance = manhattan(after.loc[agent], target)
        if best is None or distance < best[0]:
            best = (distance, (step, agent))
    return ABANDON if best is None else best[1]


def adaptive_decision(state, agent):
    """One Adaptive decision by re-planning from ``state``: an action, ABANDON, or None."""
    plan = gtpyhop.find_plan(state, [("reach", agent, state.goal[agent])])
    if not plan:
        return None
    first = plan[0]
    projected = the_domain._action_dict[first[0]](state.copy(), agent)
    if in_red_zone(state, agent) is not None or in_red_zone(projected, agent) is not None:
        return steer(state, agent)
    return first


def add_rebel_parts():
    """Declare the red-zone directive and the repair (rhtn.gtpyhop only)."""

    def repair(discrepancy, state, todo_list):
        agent = discrepancy.agent
        best = steer(state, agent)
        if best == ABANDON:
            return None
        return [best, *(todo_list[1:] or [("reach", agent, state.goal[agent])])]

    gtpyhop.declare_directive("red_zone", in_red_zone, description="never be inside a red zone",
                              domain=the_domain)
    gtpyhop.declare_repairs(repair_state=repair, repair_effect=repair, domain=the_domain)
