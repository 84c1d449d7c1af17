"""GTPyhop 2.0.2 itself, set up as the reference planner the equivalence tests compare
rhtn.gtpyhop with (import it only where ``pytest.importorskip("gtpyhop")`` has passed)."""

from __future__ import annotations

import contextlib
import importlib
import io
import sys
from collections.abc import Iterator
from types import ModuleType
from typing import Any


def import_reference(name: str) -> ModuleType:
    """GTPyhop 2.0.2's own module ``name`` (one of its examples), imported as GTPyhop does,
    with ``sys.path`` put back afterwards: GTPyhop's example packages append ``"../"`` to
    it on import, which would make whatever lies beside the working directory importable
    for every later test (a clone in /tmp then finds Ray's ``/tmp/ray`` session folder as
    a namespace package ``ray``, and the Ray tests run without Ray instead of skipping)."""
    before = list(sys.path)
    try:
        return importlib.import_module(name)
    finally:
        sys.path[:] = before


@contextlib.contextmanager
def recursive_planning(domain: Any) -> Iterator[None]:
    """GTPyhop 2.0.2 planning on ``domain`` with its recursive strategy, quietly, on a
    stack deep enough for its recursion (20,000 frames); its strategy, verbosity and
    current domain, and the interpreter's recursion limit, are put back afterwards."""
    gtpyhop = importlib.import_module("gtpyhop")
    main = importlib.import_module("gtpyhop.main")
    strategy, verbose = main._current_seek_plan, main.verbose
    current = gtpyhop.get_current_domain()
    limit = sys.getrecursionlimit()
    try:
        sys.setrecursionlimit(max(limit, 20_000))
        main.verbose = 0
        gtpyhop.set_current_domain(domain)
        with contextlib.redirect_stdout(io.StringIO()):
            gtpyhop.set_recursive_planning(True)
        yield
    finally:
        sys.setrecursionlimit(limit)
        main._current_seek_plan, main.verbose = strategy, verbose
        main.current_domain = current
