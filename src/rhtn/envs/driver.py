"""Driving a world one tick at a time from outside actions: what both environments share.

An environment gets one move per agent and a tick; :class:`WorldDriver` plays that tick
on the world's simulator exactly as :func:`rhtn.run_episode` does: the active agents take
their turns in id order, each on the state the ones before it left, then the hazards
respawn. What each turn changed (a step's cost, a D-discrepancy, gold) is read off the
world's own measures, so the environments' rewards and costs are the simulator's numbers.

A *guard* may stand between the proposed move and the simulator: called at the agent's
turn, on the state at that moment, it answers with the :class:`Order` to execute. This is
the hook :class:`~rhtn.envs.shield.DirectiveShield` uses, so it checks every move on the
state the agent would really act in.

A driver pickles as its world's class, configuration and seed and the orders executed
since the reset; unpickling rebuilds the world and replays them. The world itself holds
its domain, whose actions and methods are closures that cannot be pickled, and the
replay gives back exactly the same state, random streams included.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from rhtn.worlds.grid import MOVES, unknown_move
from rhtn.worlds.simulator import GridWorld


@dataclass(frozen=True, slots=True)
class Order:
    """What one agent does in its turn: a move, or giving up its goal instead of moving.

    Attributes:
        move: one of :data:`~rhtn.worlds.grid.MOVES`.
        abandon: the agent abandons its goal (the world decides what follows: O-RESCHU's
            agent stays where it is for good, MONSTER's user assigns the next gold cell).
        stopped: with ``abandon``, the agent had no safe move at all and stops for good.
    """

    move: str = "stay"
    abandon: bool = False
    stopped: bool = False


def move_of(action: Any) -> str:
    """The move an action of ``Discrete(5)`` stands for: 0 stay, 1 up, 2 down, 3 left, 4 right.

    Accepts Python and NumPy integers (what ``space.sample()`` returns), a 0-d integer
    array, and nothing else: ValueError. Cheaper than ``Discrete.contains``, which matters
    at one call per agent per tick.
    """
    if isinstance(action, np.ndarray) and action.shape == ():
        action = action.item()
    if isinstance(action, int | np.integer) and not isinstance(action, bool | np.bool_):
        index = int(action)
        if 0 <= index < len(MOVES):
            return MOVES[index]
    raise ValueError(f"{action!r} is not an action of Discrete({len(MOVES)})")


Guard = Callable[[GridWorld, int, str], Order]
"""``guard(world, agent, move) -> Order``: called at each agent's turn with its proposed move."""


@dataclass(frozen=True, slots=True)
class Turn:
    """What happened in one agent's turn of one tick.

    Attributes:
        agent: the agent's id.
        proposed: the move it was given.
        order: what was executed (the proposal itself unless a guard changed it).
        changes: how each of the world's measures changed in this turn, e.g.
            ``{"penalty": 20, "discrepancies": 1}``; measures that did not change are left out.
    """

    agent: int
    proposed: str
    order: Order
    changes: dict[str, int] = field(default_factory=dict)

    def change(self, measure: str) -> int:
        """How much ``measure`` changed in this turn (0 when it did not)."""
        return self.changes.get(measure, 0)


class WorldDriver:
    """Plays ticks of a world's simulator from one move per agent, and keeps each agent's path.

    Args:
        world: an :class:`~rhtn.worlds.simulator.GridWorld` (O-RESCHU or MONSTER).

    Attributes:
        world: the simulator.
        paths: each agent's cells since the reset, oldest first, a cell recorded only when
            the agent moved (what the painter draws as its path).
    """

    def __init__(self, world: GridWorld) -> None:
        self.world = world
        self.paths: dict[int, list[list[int]]] = {}
        self._guard: Guard | None = None
        self._episode: dict[str, Any] | None = None
        self._seed: int | None = None
        self._by_hand = False
        self._history: list[list[Order]] = []

    def reset(self, seed: int) -> None:
        """Start the episode with this seed: the map ``rhtn run --seed`` plays with it."""
        self.world.reset(seed)
        self.begin()
        self._seed, self._by_hand = seed, False

    def begin(self) -> None:
        """Take the world as it stands (reset, or set up on a drawn map) as the episode's start."""
        self._seed, self._by_hand, self._history = None, True, []
        self._episode = self.world.episode_record("env")
        self.paths = {i: [list(cell)] for i, cell in enumerate(self.world.state.cells)}

    @contextmanager
    def guarded(self, guard: Guard) -> Iterator[None]:
        """Let ``guard`` decide every agent's turn of the ticks played inside this block.

        One guard at a time: a second one inside the block (a shield around a shield of
        the same env) raises RuntimeError rather than silently overruling the first.
        """
        if self._guard is not None:
            raise RuntimeError(
                "this environment's moves are already guarded (one DirectiveShield per "
                "environment)"
            )
        self._guard = guard
        try:
            yield
        finally:
            self._guard = None

    def play_tick(self, moves: Sequence[str]) -> list[Turn]:
        """One tick: ``moves[i]`` proposed to agent ``i``; returns the turns of the active agents.

        The world's own tick loop (:meth:`~rhtn.worlds.GridWorld.play_tick`, the one
        :func:`rhtn.run_episode` plays too): in id order, each agent that is still active
        when its turn comes executes its order (the move, or the abandonment), the tick
        stops early once the episode is over (MONSTER's NPC died), and then the hazards
        respawn and the tick count advances.
        """
        world = self.world
        if world.done:
            raise RuntimeError(f"{world.name}: the episode is over; reset the world first")
        if len(moves) != len(world.status):
            raise ValueError(
                f"{world.name}: a tick needs one move for each of the {len(world.status)} "
                f"agents, got {len(moves)}"
            )
        for move in moves:
            if move not in MOVES:
                raise unknown_move(move)
        guard = self._guard
        turns: list[Turn] = []
        executed: list[Order] = []
        self._history.append(executed)

        def turn(agent: int) -> None:
            move = moves[agent]
            order = Order(move) if guard is None else guard(world, agent, move)
            executed.append(order)
            before = world.measures()
            if order.abandon:
                world.abandon(agent, stopped=order.stopped)
            else:
                world.act(agent, order.move)
            after = world.measures()
            changes = {k: v - before[k] for k, v in after.items() if v != before[k]}
            turns.append(Turn(agent, move, order, changes))

        world.play_tick(turn)
        for agent, cell in enumerate(world.state.cells):
            path = self.paths.setdefault(agent, [])
            if not path or path[-1] != list(cell):
                path.append(list(cell))
        return turns

    def __getstate__(self) -> dict[str, Any]:
        """The world's class, configuration, seed and the orders executed since the reset."""
        if self._by_hand:
            raise TypeError(
                f"a {self.world.name} world set up by hand (not reset from a seed) cannot be "
                f"pickled: reset the environment with a seed first"
            )
        if self._guard is not None:
            raise TypeError("an environment cannot be pickled in the middle of a guarded step")
        return {
            "world_type": type(self.world),
            "config": self.world.config,
            "seed": self._seed,
            "history": self._history,
        }

    def __setstate__(self, saved: dict[str, Any]) -> None:
        """Rebuild the world from its configuration and replay the episode's orders."""
        self.__init__(saved["world_type"](saved["config"]))  # type: ignore[misc]
        if saved["seed"] is None:
            return
        self.reset(saved["seed"])
        for orders in saved["history"]:
            self._guard = _Replay(orders)
            try:
                self.play_tick(["stay"] * len(self.world.status))
            finally:
                self._guard = None

    def episode_record(self) -> dict[str, Any]:
        """The trace's ``episode`` record of the current episode (docs/trace-format.md)."""
        if self._episode is None:
            raise RuntimeError("the environment has not been reset yet")
        return self._episode



class PickledByReplay:
    """Pickling for an environment that holds ``world`` and the ``driver`` that plays it.

    The world's HTN domain is made of closures and cannot be pickled; the driver pickles
    as its seed and the orders executed so far, and rebuilds the world by replaying them.
    So an environment pickles everything but ``world`` and takes the driver's rebuilt one.
    """

    world: Any
    driver: WorldDriver

    def __getstate__(self) -> dict[str, Any]:
        """Everything but the world, which the driver pickles as its seed and orders."""
        saved = dict(self.__dict__)
        del saved["world"]
        return saved

    def __setstate__(self, saved: dict[str, Any]) -> None:
        """Restore the attributes; the world is the one the driver rebuilt and replayed."""
        self.__dict__.update(saved)
        self.world = self.driver.world

class _Replay:
    """A guard that answers each turn of one tick with the order recorded for it."""

    def __init__(self, orders: Sequence[Order]) -> None:
        self._orders = iter(orders)

    def __call__(self, world: GridWorld, agent: int, move: str) -> Order:
        return next(self._orders)
