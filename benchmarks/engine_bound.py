"""A lower bound for the online engine: the direct loop making the calls no R-HTN agent can skip.

:func:`bound_episode` plays the episodes of :func:`direct_loop.direct_episode`, decision
for decision, but asks the world's own HTN domain for what an online R-HTN agent must
ask it (Algorithm 1 on the paper's agents):

- the ``reach`` methods, in order, until one gives a decomposition: its first subtask is
  the step (RSeekPlan's descent to ``a0``);
- the step's action on the state: the projected state ``a0(s)``;
- for an agent that heeds directives, every directive's predicate on ``s`` and on
  ``a0(s)`` (RepairTasksIfNeeded's checks);
- for Adaptive's repair, every move's action and the directives on its result (the safe
  moves ``A(s)`` the repair chooses from), then the closest to the goal in tie order.

Everything else an engine does (the task list, the decomposition tree, the policy and
repair objects, the decision's status) is left out. So no engine that calls the same
domain can take less CPU than this loop; ``bench_reproduce.py`` times it beside the
floor and the engine, and ``tests/worlds/test_direct_loop.py`` checks it gives the same
measures. It follows SPEC v2's defaults only.
"""

from __future__ import annotations

from typing import Any

from rhtn.worlds.readings import TIE_STEPS
from rhtn.worlds.registry import make_config, world_named
from rhtn.worlds.simulator import ACTIVE
from rhtn.worlds.variants import PAPER_VARIANTS


def bound_episode(world: str, agent: str, p: float = 0.0, seed: int = 0) -> dict:
    """One episode of ``world`` with ``agent``, deciding through the domain's own calls."""
    if agent not in PAPER_VARIANTS:
        raise ValueError(f"unknown agent {agent!r}")
    settings = make_config(world, p=p)
    sim = world_named(world).simulator(settings)
    sim.reset(seed)
    domain = sim.domain
    methods = [method.fn for method in domain.methods["reach"]]
    actions = domain.actions
    predicates = [directive.predicate for directive in domain.directives]
    steps = TIE_STEPS[settings.repair_ties]
    board = sim.board
    hazard_at, goal_cells = board.hazard_at, board.goal_cells
    status = sim.status
    heeds = agent != "compliant"
    adaptive = agent == "adaptive"
    while not sim.done:
        for i in range(len(status)):
            if status[i] != ACTIVE:
                continue
            state = sim.state
            goal = state.goals[i]
            for method in methods:
                subtasks = method(state, i, goal)
                if subtasks:
                    break
            move = subtasks[0][0]
            projected = actions[move](state, i)
            if heeds and any(holds(state, i) or holds(projected, i) for holds in predicates):
                gx, gy = goal_cells[goal]
                if not adaptive or hazard_at[gy][gx] is not None:
                    sim.abandon(i)
                    continue
                move = _closest_safe(actions, predicates, state, i, steps, (gx, gy))
                if move is None:
                    sim.abandon(i, stopped=True)
                    continue
            sim.act(i, move)
            if sim.done:
                break
        sim.end_tick()
    return {"domain": world, "agent": agent, "p": sim.config.p, "seed": seed,
            "ticks": sim.tick, **sim.measures()}


def _closest_safe(actions: Any, predicates: list[Any], state: Any, agent: int,
                  steps: tuple[str, ...], goal: tuple[int, int]) -> str | None:
    """The move of ``A(s)`` closest to ``goal``, the first in tie order; None when none is safe."""
    best, closest = None, 0
    for step in steps:
        after = actions[step](state, agent)
        if after is None or any(holds(after, agent) for holds in predicates):
            continue
        x, y = after.cells[agent]
        distance = abs(goal[0] - x) + abs(goal[1] - y)
        if best is None or distance < closest:
            best, closest = step, distance
    return best
