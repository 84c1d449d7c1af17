"""rhtn: rebellious online HTN planning (R-HTN).

Agents plan with a Hierarchical Task Network while they act; built-in directives are
checked on the current and the next projected state, and an agent that would violate
one either stops (Nonadaptive) or repairs its own task list (Adaptive) instead of
blindly obeying (Compliant).

Heavy parts (matplotlib, Ray, Gymnasium) are imported only when used.
"""

from __future__ import annotations

from importlib import import_module
from typing import TYPE_CHECKING, Any

from rhtn.errors import (
    BudgetExceeded,
    ConfigError,
    DomainError,
    KeptViolationError,
    RepairLoopError,
    RhtnError,
)
from rhtn.version import __version__

if TYPE_CHECKING:  # what the names below are, for type checkers; loaded on first use
    from rhtn.htn import Decomposition, Domain, Task, decompose, find_plan, format_task
    from rhtn.rebel import (
        Abandon,
        Adaptive,
        Agent,
        Compliant,
        Decision,
        Directive,
        DirectiveEvent,
        Discrepancy,
        Nonadaptive,
        Policy,
        Repair,
        SimulatedEnvironment,
        TraceWriter,
        read_trace,
        run_online,
    )
    from rhtn.worlds.episode import run_episode, run_episodes

# Each name the package offers and the module that defines it. They load on first use,
# so that importing one layer (``rhtn.htn``) does not load the layers above it.
_EXPORTS = {
    **dict.fromkeys(
        ("Decomposition", "Domain", "Task", "decompose", "find_plan", "format_task"), "rhtn.htn"
    ),
    **dict.fromkeys(
        ("Abandon", "Adaptive", "Agent", "Compliant", "Decision", "Directive",
         "DirectiveEvent", "Discrepancy", "Nonadaptive", "Policy", "Repair",
         "SimulatedEnvironment", "TraceWriter", "read_trace", "run_online"),
        "rhtn.rebel",
    ),
    **dict.fromkeys(("run_episode", "run_episodes"), "rhtn.worlds.episode"),
}

__all__ = [
    "Abandon",
    "Adaptive",
    "Agent",
    "BudgetExceeded",
    "Compliant",
    "ConfigError",
    "Decision",
    "Decomposition",
    "Directive",
    "DirectiveEvent",
    "Discrepancy",
    "Domain",
    "DomainError",
    "KeptViolationError",
    "Nonadaptive",
    "Policy",
    "Repair",
    "RepairLoopError",
    "RhtnError",
    "SimulatedEnvironment",
    "Task",
    "TraceWriter",
    "__version__",
    "decompose",
    "find_plan",
    "format_task",
    "read_trace",
    "run_episode",
    "run_episodes",
    "run_online",
]


def __getattr__(name: str) -> Any:
    """Load one of the package's names on first use."""
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'rhtn' has no attribute {name!r}")
    value = getattr(import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted([*globals(), *_EXPORTS])
