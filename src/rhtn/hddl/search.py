"""Plan a compiled HDDL problem: the core planner, with an outcome that says how it ended."""

from __future__ import annotations

import gc
import time
from dataclasses import dataclass

from rhtn.errors import BudgetExceeded
from rhtn.hddl.problem import Problem
from rhtn.htn.planner import Decomposition, decompose

SOLVED = "solved"
UNSOLVABLE = "unsolvable"
TIMEOUT = "timeout"
OUT_OF_EXPANSIONS = "out-of-expansions"


@dataclass(frozen=True)
class Outcome:
    """How a search ended: ``status`` is SOLVED, UNSOLVABLE (space exhausted), TIMEOUT
    (the time limit) or OUT_OF_EXPANSIONS (the expansion budget).

    ``decomposition`` holds the plan and its tree when solved; ``expansions`` counts the
    planner's task expansions (None when the space was exhausted: the planner does not
    report it then); ``seconds`` is the search's wall time.
    """

    status: str
    decomposition: Decomposition | None
    expansions: int | None
    seconds: float


def solve(
    problem: Problem, *, time_limit: float | None = None, max_expansions: int | None = None
) -> Outcome:
    """Search ``problem`` depth first (see :func:`rhtn.decompose`) within the budgets.

    Python's cyclic garbage collector is paused during the search: the search makes no
    reference cycles (its task lists, tree nodes and states are tuples freed by their
    reference counts), so each collection would only rescan the ever larger tree and
    choice stack (Towers pfile_14, 16,383 moves: 7.4-9.3 s with it, 3.5-3.9 s without).
    """
    started = time.perf_counter()
    collecting = gc.isenabled()
    gc.disable()
    try:
        result = decompose(problem.domain, problem.state, problem.tasks,
                           time_limit=time_limit, max_expansions=max_expansions)
    except BudgetExceeded as err:
        status = TIMEOUT if err.budget == "time_limit" else OUT_OF_EXPANSIONS
        return Outcome(status, None, err.expansions, time.perf_counter() - started)
    finally:
        if collecting:
            gc.enable()
    seconds = time.perf_counter() - started
    if result is None:
        return Outcome(UNSOLVABLE, None, None, seconds)
    return Outcome(SOLVED, result, result.expansions, seconds)
