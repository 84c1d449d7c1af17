"""R-HTN's rebel parts: directives, discrepancies, repairs, policies and the online agent."""

from rhtn.rebel.agent import Agent
from rhtn.rebel.decision import Decision, DirectiveEvent
from rhtn.rebel.directives import IMMEDIATE, PROJECTED, Directive, Discrepancy
from rhtn.rebel.environment import Environment, SimulatedEnvironment, run_online
from rhtn.rebel.policies import (
    PAPER_POLICIES,
    Adaptive,
    Compliant,
    Nonadaptive,
    Policy,
    policy_named,
)
from rhtn.rebel.repairs import Abandon, Repair, replace_first
from rhtn.rebel.trace import TraceError, TraceWriter, iter_trace, read_trace

__all__ = [
    "IMMEDIATE",
    "PAPER_POLICIES",
    "PROJECTED",
    "Abandon",
    "Adaptive",
    "Agent",
    "Compliant",
    "Decision",
    "Directive",
    "DirectiveEvent",
    "Discrepancy",
    "Environment",
    "Nonadaptive",
    "Policy",
    "Repair",
    "SimulatedEnvironment",
    "TraceError",
    "TraceWriter",
    "iter_trace",
    "policy_named",
    "read_trace",
    "replace_first",
    "run_online",
]
