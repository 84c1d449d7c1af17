"""``solve`` pauses Python's cyclic garbage collector for the search only."""

from __future__ import annotations

import gc
from pathlib import Path

from rhtn.hddl import load
from rhtn.hddl.search import SOLVED, solve

FILES = Path(__file__).parent / "files"


def test_the_collector_is_on_again_after_the_search():
    problem = load(FILES / "courier-domain.hddl", FILES / "courier-problem.hddl")
    assert gc.isenabled()
    assert solve(problem).status == SOLVED
    assert gc.isenabled()


def test_the_collector_stays_off_when_it_was_off_and_on_after_a_timeout():
    problem = load(FILES / "courier-domain.hddl", FILES / "courier-problem.hddl")
    gc.disable()
    try:
        assert solve(problem).status == SOLVED
        assert not gc.isenabled()
    finally:
        gc.enable()
    assert solve(problem, max_expansions=1).status != SOLVED
    assert gc.isenabled()
