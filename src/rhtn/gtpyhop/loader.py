"""Import GTPyhop domain modules unchanged, their ``import gtpyhop`` resolving to rhtn.gtpyhop.

A GTPyhop domain file begins with ``import gtpyhop``. :func:`import_unchanged` imports
such a module (GTPyhop's own examples included) with ``gtpyhop`` bound to
:mod:`rhtn.gtpyhop`, without editing it. Submodules that are not the planner
(``gtpyhop.examples``, ``gtpyhop.test_harness``) still come from an installed GTPyhop
package, if there is one. Afterwards ``sys.modules`` and ``sys.path`` are as they were,
so the real GTPyhop stays importable in the same process (the benchmark plans with
both): the modules imported keep their own binding of ``gtpyhop``.

>>> import sys
>>> with gtpyhop_alias() as g:
...     import gtpyhop
...     print(gtpyhop is g, g.__name__)
True rhtn.gtpyhop
>>> sys.modules.get('gtpyhop') is g
False
"""

from __future__ import annotations

import importlib
import importlib.util
import sys
import threading
import types
from collections.abc import Iterator
from contextlib import contextmanager

_lock = threading.RLock()


def _is_gtpyhop(name: str) -> bool:
    return name == "gtpyhop" or name.startswith("gtpyhop.")


def _installed_gtpyhop_dirs() -> list[str]:
    """The directories of an installed GTPyhop package, found without importing it."""
    module = sys.modules.get("gtpyhop")
    if module is not None:
        return [p for p in getattr(module, "__path__", []) if p]
    try:
        spec = importlib.util.find_spec("gtpyhop")
    except (ImportError, ValueError):
        return []
    return list(spec.submodule_search_locations or []) if spec is not None else []


@contextmanager
def gtpyhop_alias() -> Iterator[types.ModuleType]:
    """While inside, ``import gtpyhop`` gives :mod:`rhtn.gtpyhop`; everything is put back after.

    Not for use while other threads import GTPyhop: ``sys.modules`` is process-wide.
    """
    # The package this module belongs to, loaded before any of its modules: looked up
    # rather than imported, so that the package and its loader do not import each other.
    ours = sys.modules[__name__.rpartition(".")[0]]

    with _lock:
        if sys.modules.get("gtpyhop") is ours:  # already inside an alias
            yield ours
            return
        real_dirs = [d for d in _installed_gtpyhop_dirs() if d not in ours.__path__]
        saved_modules = {k: v for k, v in sys.modules.items() if _is_gtpyhop(k)}
        saved_path = list(ours.__path__)
        saved_sys_path = list(sys.path)
        saved_names = set(vars(ours))
        for name in saved_modules:
            del sys.modules[name]
        sys.modules["gtpyhop"] = ours
        # Our own package directory first, then the installed GTPyhop's, so that
        # gtpyhop.examples and gtpyhop.test_harness are found where pip put them.
        ours.__path__[:] = saved_path + real_dirs
        try:
            yield ours
        finally:
            for name in [k for k in sys.modules if _is_gtpyhop(k)]:
                del sys.modules[name]
            sys.modules.update(saved_modules)
            ours.__path__[:] = saved_path
            sys.path[:] = saved_sys_path  # GTPyhop's examples append '../' to sys.path
            # Importing gtpyhop.examples set it as an attribute of rhtn.gtpyhop: undo.
            for name in set(vars(ours)) - saved_names:
                if isinstance(vars(ours)[name], types.ModuleType):
                    delattr(ours, name)


def import_unchanged(module_name: str) -> types.ModuleType:
    """Import the GTPyhop domain module ``module_name`` with ``gtpyhop`` = rhtn.gtpyhop.

    ``import_unchanged('gtpyhop.examples.blocks_htn')`` gives GTPyhop's blocks-world
    example, its domain declared in rhtn.gtpyhop (and current, as importing it would
    make it in GTPyhop). Each call imports the module afresh.
    """
    with gtpyhop_alias():
        if not _is_gtpyhop(module_name):
            for name in [k for k in sys.modules
                         if k == module_name or k.startswith(module_name + ".")]:
                del sys.modules[name]
        return importlib.import_module(module_name)
