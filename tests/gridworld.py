"""A tiny grid domain for the core's tests, built from an ASCII picture.

    legend: '.' free, '#' red (a directive forbids it), 'A'..'E' agents 0..4, 'G' the goal

It follows the paper's O-RESCHU domain: ``reach(agent, goal)`` with ``navigate_distant``
and ``navigate_close`` (vertical distance first), and the Adaptive repair that replaces a
blocked step by the safe move closest to the goal (ties: up, down, left, right).
"""

from __future__ import annotations

from dataclasses import dataclass

import rhtn
from rhtn.htn.tasks import Task

MOVES = (("up", 0, -1), ("down", 0, 1), ("left", -1, 0), ("right", 1, 0))


@dataclass(frozen=True, slots=True)
class Grid:
    """The static map: never copied by actions."""

    width: int
    height: int
    red: frozenset[tuple[int, int]]
    goal: tuple[int, int] | None


class GridState:
    """The per-step state: agent positions, plus a reference to the static map."""

    __slots__ = ("grid", "pos")

    def __init__(self, grid: Grid, pos: tuple[tuple[int, int], ...]) -> None:
        self.grid = grid
        self.pos = pos

    def moved(self, agent: int, cell: tuple[int, int]) -> GridState:
        pos = list(self.pos)
        pos[agent] = cell
        return GridState(self.grid, tuple(pos))

    def __eq__(self, other: object) -> bool:
        return isinstance(other, GridState) and self.pos == other.pos

    def __repr__(self) -> str:
        return f"GridState({self.pos})"


def parse(picture: str) -> GridState:
    """Build a state from a picture (rows top to bottom)."""
    rows = [line.strip() for line in picture.strip().splitlines()]
    red, agents, goal = set(), {}, None
    for y, row in enumerate(rows):
        for x, ch in enumerate(row):
            if ch == "#":
                red.add((x, y))
            elif ch == "G":
                goal = (x, y)
            elif ch in "ABCDE":
                agents["ABCDE".index(ch)] = (x, y)
    pos = tuple(agents[i] for i in sorted(agents))
    return GridState(Grid(len(rows[0]), len(rows), frozenset(red), goal), pos)


def manhattan(a: tuple[int, int], b: tuple[int, int]) -> int:
    return abs(a[0] - b[0]) + abs(a[1] - b[1])


def make_domain() -> rhtn.Domain:
    """The paper's navigation domain with the red-zone directive and the greedy repair."""
    d = rhtn.Domain("gridworld")

    def mover(name: str, dx: int, dy: int):
        def move(state: GridState, agent: int) -> GridState | None:
            x, y = state.pos[agent]
            nx, ny = x + dx, y + dy
            if not (0 <= nx < state.grid.width and 0 <= ny < state.grid.height):
                return None
            return state.moved(agent, (nx, ny))

        d.add_action(move, name=name)

    for name, dx, dy in MOVES:
        mover(name, dx, dy)

    def step_towards(cell: tuple[int, int], goal: tuple[int, int]) -> str:
        (x, y), (gx, gy) = cell, goal
        if y != gy:
            return "up" if gy < y else "down"
        return "left" if gx < x else "right"

    @d.method("reach")
    def navigate_distant(state: GridState, agent: int, goal: tuple[int, int]):
        cell = state.pos[agent]
        if manhattan(cell, goal) < 2:
            return None
        return [(step_towards(cell, goal), agent), ("reach", agent, goal)]

    @d.method("reach")
    def navigate_close(state: GridState, agent: int, goal: tuple[int, int]):
        cell = state.pos[agent]
        if manhattan(cell, goal) != 1:
            return None
        return [(step_towards(cell, goal), agent)]

    @d.directive(
        "avoid-red",
        description="never be on a red cell",
        explain=lambda cell, projected: (
            f"it would enter red cell {cell}" if projected else f"it is on red cell {cell}"
        ),
    )
    def on_red(state: GridState, agent: int):
        cell = state.pos[agent]
        return cell if cell in state.grid.red else None

    def repair(disc: rhtn.Discrepancy, state: GridState, tasks: list[Task]):
        agent = disc.action[1]
        goal = next(t[2] for t in tasks if t[0] == "reach")
        options = []
        for name, _, _ in MOVES:
            after = d.apply(state, (name, agent))
            if after is None or after.pos[agent] in state.grid.red:
                continue
            options.append(((name, agent), manhattan(after.pos[agent], goal)))
        if not options:
            return rhtn.Abandon("no safe move: boxed in", stop=True)
        best, dist = min(options, key=lambda o: o[1])  # min keeps the first of equals
        blocked = d.apply(state, disc.action)
        before = manhattan(blocked.pos[agent], goal) if blocked else None
        return rhtn.Repair(
            [best, *tasks[1:]], replacement=best, alternatives=tuple(options),
            note=f"{dist} steps from the goal instead of {before}",
        )

    d.repair_effect(repair)
    d.repair_state(repair)
    return d


def run(agent: rhtn.Agent, state: GridState, steps: int = 50) -> tuple[list, GridState]:
    """Run ``agent`` in a static world; return its decisions and the final state."""
    env = rhtn.SimulatedEnvironment(agent.domain, state)
    decisions = list(rhtn.run_online(agent, env, max_steps=steps))
    return decisions, env.state
