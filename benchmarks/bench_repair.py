"""The repair path: what one decision that meets a D-discrepancy costs, by policy.

    PYTHONPATH=src python benchmarks/bench_repair.py [--stride 13] [--repeat 7]

Plays every ``stride``-th episode of the paper's grid and keeps each decision that went
through the repair path (``Agent._checked``): the agent, its task list and serial before
the decision, and the state with a copy of the map as it was then (the hazards move
later). It then replays those decisions, best of ``repeat`` rounds, and prints the
microseconds per decision for each policy, with ``Agent.decide_action`` (what the lab's
episodes call: no record) and ``Agent.decide`` (what a trace or a replay keeps). Every
replay is checked to decide exactly as the episode did.
"""

from __future__ import annotations

import argparse
import copy
import time
from typing import Any

from rhtn.lab.grid import paper_grid
from rhtn.rebel.agent import Agent
from rhtn.worlds.episode import run_episode
from rhtn.worlds.grid import GridState

Scene = tuple[Agent, GridState, Any, int, tuple[Any, ...]]
"""A decision to replay: the agent, the state, its task list and serial, what it decided."""


def capture(stride: int) -> list[Scene]:
    """The decisions of every ``stride``-th episode of the paper's grid that met a
    D-discrepancy, with what each decided."""
    scenes: list[Scene] = []
    checked, decide_action = Agent._checked, Agent.decide_action
    met = [False]

    def checking(self: Agent, *args: Any, **kwargs: Any) -> Any:
        met[0] = True
        return checked(self, *args, **kwargs)

    def deciding(self: Agent, state: GridState) -> Any:
        cells, serial = self._cells, self._serial
        met[0] = False
        decided = decide_action(self, state)
        if met[0]:
            board = copy.copy(state.board)
            board.hazard_at = [list(row) for row in state.board.hazard_at]
            scenes.append((self, GridState(board, state.cells, state.goals), cells, serial,
                           decided))
        return decided

    Agent._checked, Agent.decide_action = checking, deciding  # type: ignore[method-assign]
    try:
        for spec in list(paper_grid().specs())[::stride]:
            run_episode(spec.world, spec.agent, spec.p_value, spec.seed)
    finally:
        Agent._checked, Agent.decide_action = checked, decide_action  # type: ignore[method-assign]
    return scenes


def replay(scenes: list[Scene], record: bool) -> float:
    """Seconds to take every decision of ``scenes`` again, checking each against the
    episode's (``record``: with ``decide``, else ``decide_action``)."""
    started = time.perf_counter()
    for agent, state, cells, serial, decided in scenes:
        agent._cells, agent._serial = cells, serial
        if record:
            decision = agent.decide(state)
            again = (decision.status, decision.action, decision.stopped)
        else:
            again = agent.decide_action(state)
        if again != decided:
            raise AssertionError(f"agent {agent.name} decided {again}, not {decided}")
    return time.perf_counter() - started


def main() -> None:
    """Print the microseconds per repair-path decision, by policy, without and with record."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--stride", type=int, default=13, help="every n-th episode of the grid")
    parser.add_argument("--repeat", type=int, default=7, help="rounds; the best counts")
    args = parser.parse_args()
    by_policy: dict[str, list[Scene]] = {}
    for scene in capture(args.stride):
        by_policy.setdefault(scene[0].policy.name, []).append(scene)
    print("| policy | decisions | decide_action us | decide us |")
    print("| --- | ---: | ---: | ---: |")
    for name, scenes in sorted(by_policy.items()):
        best = {record: min(replay(scenes, record) for _ in range(args.repeat))
                for record in (False, True)}
        print(f"| {name} | {len(scenes)} | {best[False] / len(scenes) * 1e6:.2f} | "
              f"{best[True] / len(scenes) * 1e6:.2f} |")


if __name__ == "__main__":
    main()
