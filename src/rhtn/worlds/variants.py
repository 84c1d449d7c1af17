"""The agent variants by name: the paper's three, and two beyond it.

=================  ==============================================================
``compliant``      ignores directives (paper)
``nonadaptive``    abandons its goal on any D-discrepancy (paper)
``adaptive``       repairs with the greedy Manhattan step (paper, SPEC 2)
``adaptive-plan``  repairs with the first step of a shortest safe path; stops when
                   boxed in (:mod:`rhtn.worlds.planning`)
``adaptive-wait``  ``adaptive-plan`` that waits beside a covered goal while hazards
                   move, for at most ``patience`` ticks (:mod:`rhtn.worlds.patience`)
=================  ==============================================================

Every variant but Compliant is *careful*: it never knowingly makes a move that breaks a
hard directive. How far an agent looks ahead (``lookahead``) is an option of every
variant, given to :func:`rhtn.worlds.run_episode` beside it.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from types import MappingProxyType
from typing import Any

from rhtn.errors import ConfigError
from rhtn.rebel.policies import Adaptive, Compliant, Nonadaptive, Policy
from rhtn.worlds.patience import DEFAULT_PATIENCE
from rhtn.worlds.strategies import Strategy


class PlanAdaptive(Adaptive):
    """Adaptive with the plan-based repair: A(s) from shortest safe paths (paper Section 6)."""

    name = "adaptive-plan"
    repair = "plan"


class PatientAdaptive(Adaptive):
    """``adaptive-plan`` that waits beside a covered goal for at most ``patience`` ticks."""

    name = "adaptive-wait"
    repair = "wait"

    def __init__(self, patience: int = DEFAULT_PATIENCE) -> None:
        if type(patience) is not int or patience < 0:
            raise ConfigError(f"patience must be a whole number >= 0, not {patience!r}")
        self.patience = patience

    def __repr__(self) -> str:
        return f"PatientAdaptive(patience={self.patience})"

    def __eq__(self, other: object) -> bool:
        return isinstance(other, PatientAdaptive) and other.patience == self.patience

    def __hash__(self) -> int:
        return hash((PatientAdaptive, self.patience))


#: Every variant by name, in the order tables and figures list them.
VARIANTS: Mapping[str, Callable[[], Policy]] = MappingProxyType(
    {
        "compliant": Compliant,
        "nonadaptive": Nonadaptive,
        "adaptive": Adaptive,
        "adaptive-plan": PlanAdaptive,
        "adaptive-wait": PatientAdaptive,
    }
)

#: The variants beyond the paper.
EXTENDED: tuple[str, ...] = ("adaptive-plan", "adaptive-wait")

#: The variants that heed directives: under wind too, they incur no D-discrepancy.
CAREFUL: tuple[str, ...] = ("nonadaptive", "adaptive", "adaptive-plan", "adaptive-wait")


def variant_named(name: object, *, patience: int | None = None) -> Policy:
    """The policy of the variant called ``name``; ``patience`` sets ``adaptive-wait``'s bound.

    >>> variant_named("adaptive-wait", patience=5)
    PatientAdaptive(patience=5)
    """
    maker = VARIANTS.get(name) if isinstance(name, str) else None
    if maker is None:
        raise ConfigError(f"unknown agent {name!r}; choose a variant: {', '.join(VARIANTS)}")
    if patience is not None:
        if maker is not PatientAdaptive:
            raise ConfigError(f"patience is an option of adaptive-wait, not of {name}")
        return PatientAdaptive(patience)
    return maker()


def strategy_of(policy: Policy, lookahead: int = 1) -> Strategy:
    """The repair strategy ``policy`` uses, looking ``lookahead`` actions ahead."""
    repair: Any = getattr(policy, "repair", "greedy")
    patience = getattr(policy, "patience", DEFAULT_PATIENCE)
    return Strategy(repair, lookahead, patience)
