"""Worlds as text: :func:`render` draws a simulator's grid, :func:`from_ascii` builds one.

**Drawing** (``rhtn run --ascii``), one character a cell::

    0-9  an agent (``*`` when several share a cell, or for ids past 9)
    #    a red zone's cell          M    a monster's cell
    a-z  a destination / a gold cell still holding gold (``A-Z``: under a hazard)
    S    the start cell             .    anything else

**Building** (hand-drawn scenarios for tests and examples): rows of whitespace-separated
tokens, one token a cell; a token is ``.`` or a combination of ``S`` (the start), digits
(agents), lowercase letters (goal ``a`` = goal 0) and ``#`` (a hazard's cell)::

    S0123 .  .  .
    .     .  #  #
    .     3  #a #      <- agent 3 here; goal a under the hazard
    .     .  .  .

Hazard cells are cut into ``size`` x ``size`` squares from the top-left, and numbered in
reading order of their top-left corners; the drawing must keep the configuration's gap
rule, and the configuration's counts come from the drawing.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from rhtn.errors import ConfigError
from rhtn.worlds.goals import goal_name
from rhtn.worlds.grid import Board, Cell
from rhtn.worlds.registry import make_config, world_named
from rhtn.worlds.simulator import GridWorld


def render(world: GridWorld) -> str:
    """The grid of ``world`` as text, then one line of measures and one per agent."""
    board = world.board
    state = world.state
    hazard = world_named(world.name).hazard_char
    coins = getattr(world, "coins", None)
    rows = [["."] * board.width for _ in range(board.height)]
    sx, sy = board.start
    rows[sy][sx] = "S"
    for index, (x, y) in enumerate(board.goal_cells):
        if coins is not None and not coins[index]:
            continue
        letter = chr(ord("a") + index) if index < 26 else "?"
        rows[y][x] = letter.upper() if board.hazard_at[y][x] is not None else letter
    for y, line in enumerate(board.hazard_at):
        for x, k in enumerate(line):
            if k is not None and rows[y][x] in ".S":
                rows[y][x] = hazard
    seen: dict[Cell, int] = {}
    for agent, (x, y) in enumerate(state.cells):
        seen[(x, y)] = seen.get((x, y), 0) + 1
        rows[y][x] = str(agent) if agent < 10 and seen[(x, y)] == 1 else "*"
    measures = "  ".join(f"{key} {value}" for key, value in world.measures().items())
    lines = [" ".join(row) for row in rows]
    lines.append(f"tick {world.tick}  {measures}")
    for agent, cell in enumerate(state.cells):
        goal = state.goals[agent]
        heading = "" if goal is None else f" -> {goal_name(goal)}"
        lines.append(
            f"agent {agent}: {world.status[agent]} at {cell}{heading}"
            f"{_agent_detail(world, agent)}"
        )
    return "\n".join(lines)


def legend(world: GridWorld) -> str:
    """What the characters of :func:`render` mean for ``world``."""
    info = world_named(world.name)
    hazard = info.hazard_char
    goals = "  ".join(
        f"{chr(ord('a') + i)} {goal_name(i)}" for i in range(min(26, len(world.board.goal_cells)))
    )
    kind = info.goal_kind
    return (
        f"legend: 0-9 agents (* several on a cell), {hazard} {world.hazard_kind}, S start, "
        f"{kind} by letter (upper case: under a {world.hazard_kind})\n{kind}: {goals}"
    )


def _agent_detail(world: GridWorld, agent: int) -> str:
    energy = getattr(world, "energy", None)
    if energy is not None:
        return f", {energy[agent]} points"
    hp = getattr(world, "hp", None)
    return "" if hp is None else f", {hp} hp"


def from_ascii(
    world: str,
    picture: str,
    *,
    goals: Mapping[int, str | None] | None = None,
    seed: int = 0,
    **settings: Any,
) -> GridWorld:
    """A simulator of ``world`` set up on the drawn map (see the module docstring).

    Args:
        world: ``"oreschu"`` or ``"monster"``.
        picture: the map, rows of tokens.
        goals: agent id -> goal letter (or None). O-RESCHU agents not named get the
            letter of their own id if there is one, else nothing to do; MONSTER's NPC
            not named gets a random gold cell from the user.
        seed: seeds the user, the respawns and the fights.
        **settings: other settings (``energy=3``, ``p=1.0``); the size and the counts
            of agents, goals and hazards come from the picture.
    """
    info = world_named(world)
    rows = [line.split() for line in picture.strip("\n").splitlines() if line.strip()]
    if not rows:
        raise ConfigError("the map is empty")
    width = len(rows[0])
    for y, row in enumerate(rows):
        if len(row) != width:
            raise ConfigError(f"map row {y} has {len(row)} cells, row 0 has {width}")
    height = len(rows)
    start: Cell | None = None
    agents: dict[int, Cell] = {}
    letters: dict[int, Cell] = {}
    hazard_cells: set[Cell] = set()
    for y, row in enumerate(rows):
        for x, token in enumerate(row):
            for ch in token:
                if ch == ".":
                    continue
                if ch == "S":
                    if start is not None:
                        raise ConfigError(f"map cell ({x}, {y}): a second start S")
                    start = (x, y)
                elif ch.isdigit():
                    _add_once(agents, int(ch), (x, y), f"agent {ch}")
                elif "a" <= ch <= "z":
                    _add_once(letters, ord(ch) - ord("a"), (x, y), f"goal {ch}")
                elif ch == "#":
                    hazard_cells.add((x, y))
                else:
                    raise ConfigError(f"map cell ({x}, {y}): unknown mark {ch!r} in {token!r}")
    _check_numbered(agents, "agents", "digits from 0")
    _check_numbered(letters, "goals", "letters from a")
    goals_key, hazards_key, size_key, gap_key = info.config.layout_names()
    default_size = getattr(info.config(), size_key)
    size = settings.get(size_key, default_size)
    corners = _squares(hazard_cells, size if type(size) is int and size > 0 else default_size)
    counts: dict[str, int] = {
        "width": width, "height": height, goals_key: len(letters), hazards_key: len(corners),
    }
    agents_key = info.simulator.agents_setting
    if agents_key is not None:
        counts[agents_key] = len(agents)
    elif len(agents) != 1:
        raise ConfigError(
            f"a {info.name} map has one {info.simulator.agent_kind}, drawn as 0; this one has "
            f"{len(agents)}"
        )
    for key in counts:
        if key in settings:
            raise ConfigError(f"{key} comes from the map; do not pass it")
    config = make_config(info.name, **counts, **settings)
    gap = getattr(config, gap_key)
    cells = [agents[i] for i in range(len(agents))]
    board = Board(
        width, height, start or cells[0], [letters[i] for i in range(len(letters))],
        hazards=len(corners), size=size, gap=gap,
    )
    for k, (x, y) in enumerate(corners):
        if not board.fits(x, y):
            raise ConfigError(
                f"map: hazard {k} at ({x}, {y}) comes closer than {gap_key}={gap} to another"
            )
        board.put(k, x, y)
    chosen = dict(goals or {})
    for agent in chosen:
        if agent not in agents:
            raise ConfigError(f"goals names agent {agent}, which is not on the map")
    picked = [chosen.get(i, _letter(info.simulator.drawn_goal(i, letters))) for i in agents]
    goal_indices = [None if g is None else _goal_index(g, letters) for g in picked]
    simulator = info.simulator(config)
    simulator.set_up(board, cells, goal_indices, seed=seed)
    return simulator


def _letter(goal: int | None) -> str | None:
    return None if goal is None else chr(ord("a") + goal)


def _add_once(found: dict[int, Cell], key: int, cell: Cell, what: str) -> None:
    if key in found:
        raise ConfigError(f"map cell {cell}: {what} is already drawn at {found[key]}")
    found[key] = cell


def _goal_index(letter: str, letters: Mapping[int, Cell]) -> int:
    index = ord(letter) - ord("a") if isinstance(letter, str) and len(letter) == 1 else -1
    if index not in letters:
        raise ConfigError(f"goal {letter!r} is not on the map")
    return index


def _check_numbered(found: Mapping[int, Cell], what: str, how: str) -> None:
    if sorted(found) != list(range(len(found))):
        raise ConfigError(f"the map's {what} must be numbered {how} without gaps")


def _squares(cells: set[Cell], size: int) -> list[Cell]:
    """Cut hazard cells into ``size`` x ``size`` squares; their top-left corners in reading order.

    The first unclaimed cell in reading order is always a square's top-left corner, so
    cutting greedily finds the squares whenever the drawing is made of whole ones.
    """
    left = set(cells)
    corners = []
    for x, y in sorted(cells, key=lambda c: (c[1], c[0])):
        if (x, y) not in left:
            continue
        square = {(x + dx, y + dy) for dy in range(size) for dx in range(size)}
        if not square <= left:
            raise ConfigError(
                f"map: the hazard cells from ({x}, {y}) do not make a {size} x {size} square"
            )
        left -= square
        corners.append((x, y))
    return corners
