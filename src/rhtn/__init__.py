"""rhtn: rebellious online HTN planning (R-HTN).

Agents plan with a Hierarchical Task Network while they act; built-in directives are
checked on the current and the next projected state, and an agent that would violate
one either stops (Nonadaptive) or repairs its own task list (Adaptive) instead of
blindly obeying (Compliant).

Heavy parts (matplotlib, Ray, Gymnasium) are imported only when used.
"""

from rhtn.errors import (
    BudgetExceeded,
    ConfigError,
    DomainError,
    KeptViolationError,
    RepairLoopError,
    RhtnError,
)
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
from rhtn.worlds.episode import run_episode

__version__ = "0.1.0"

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
    "run_online",
]
