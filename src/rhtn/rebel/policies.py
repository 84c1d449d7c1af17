"""The agent variants of the paper as values: Compliant, Nonadaptive and Adaptive.

A policy decides what an agent does about a D-discrepancy. Plug in your own by
subclassing :class:`Policy` and overriding :meth:`Policy.respond`.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from typing import TYPE_CHECKING, Any, TypeAlias

from rhtn.errors import ConfigError, DomainError
from rhtn.htn.tasks import Task
from rhtn.rebel.directives import IMMEDIATE, Discrepancy
from rhtn.rebel.repairs import Abandon, Response, as_response

if TYPE_CHECKING:
    from rhtn.htn.domain import Domain


class Policy:
    """How an agent responds to D-discrepancies.

    ``heeds_directives`` False means directives are never checked (Compliant).
    :meth:`respond` gets the discrepancy, the current state and the task list
    ``(a0, t1, ..., tn)``, and returns a :class:`~rhtn.rebel.repairs.Repair` (or a plain
    task list) to go on with, or an :class:`~rhtn.rebel.repairs.Abandon` (or None).
    """

    name = "policy"
    heeds_directives = True

    def check(self, domain: Domain) -> None:
        """Raise :class:`DomainError` if ``domain`` lacks what this policy needs."""

    def respond(
        self, domain: Domain, discrepancy: Discrepancy, state: Any, tasks: list[Task]
    ) -> Response | list[Task] | None:
        """Answer a D-discrepancy; the base policy abandons."""
        return Abandon()

    def __repr__(self) -> str:
        return f"{type(self).__name__}()"

    def __eq__(self, other: object) -> bool:
        return type(self) is type(other)

    def __hash__(self) -> int:
        return hash(type(self))


class Compliant(Policy):
    """Ignores directives: plans and acts on the HTN domain alone (paper Section 3)."""

    name = "compliant"
    heeds_directives = False


class Nonadaptive(Policy):
    """On any D-discrepancy, immediate or projected, abandons its task and awaits a new one."""

    name = "nonadaptive"

    def respond(
        self, domain: Domain, discrepancy: Discrepancy, state: Any, tasks: list[Task]
    ) -> Response:
        """Abandon the task list."""
        return _AWAITS_A_NEW_TASK


_AWAITS_A_NEW_TASK = Abandon("it abandons its task and awaits a new one")
"""Nonadaptive's answer, always the same (an Abandon is a value: one serves every call)."""


class Adaptive(Policy):
    """Repairs its task list with the domain's repair procedures and goes on.

    Immediate discrepancies go to the domain's ``repair_state``, projected ones to its
    ``repair_effect`` (Algorithm 1, lines 28 and 31). A repair that finds no alternative
    abandons.
    """

    name = "adaptive"

    def check(self, domain: Domain) -> None:
        """Adaptive needs both repair procedures on the domain."""
        missing = [
            name
            for name, fn in (
                ("repair_state", domain.repair_state_fn),
                ("repair_effect", domain.repair_effect_fn),
            )
            if fn is None
        ]
        if missing:
            raise DomainError(
                f"domain {domain.name!r} has no {' and no '.join(missing)} procedure; an "
                f"Adaptive agent needs both (register them with @domain.repair_state and "
                f"@domain.repair_effect)"
            )

    def respond(
        self, domain: Domain, discrepancy: Discrepancy, state: Any, tasks: list[Task]
    ) -> Response:
        """Call the domain's repair for this kind of discrepancy."""
        if discrepancy.kind == IMMEDIATE:
            fn, where = domain.repair_state_fn, "repair_state"
        else:
            fn, where = domain.repair_effect_fn, "repair_effect"
        assert fn is not None  # check() ran when the agent was made
        # The repair's name is written only into an error message: formatted only then.
        return as_response(fn(discrepancy, state, tasks), lambda: f"{domain.name}.{where}")


PAPER_POLICIES: tuple[type[Policy], ...] = (Compliant, Nonadaptive, Adaptive)
"""The paper's three policies, in the paper's order. Each class's ``name`` is its name
everywhere: :data:`rhtn.worlds.variants.VARIANTS` builds the paper's variants from these."""

PAPER_NAMES: tuple[str, ...] = tuple(policy.name for policy in PAPER_POLICIES)
"""The names of :data:`PAPER_POLICIES`."""


def policy_named(name: str) -> Policy:
    """The paper's policy called ``name`` (``compliant``, ``nonadaptive``, ``adaptive``).

    The variants beyond the paper, and plugins', are :mod:`rhtn.worlds.variants`'.
    """
    for policy in PAPER_POLICIES:
        if policy.name == name:
            return policy()
    raise ConfigError(f"unknown agent {name!r}; choose one of {', '.join(PAPER_NAMES)}")


PolicyLike: TypeAlias = "str | type[Policy] | Policy"
"""What every part of rhtn accepts as a policy: a name, a Policy subclass or an instance."""


def as_policy(
    policy: object,
    named: Callable[[str], Policy] = policy_named,
    names: Iterable[str] = PAPER_NAMES,
) -> Policy:
    """The policy ``policy`` stands for: a name (looked up with ``named``), a class, an instance.

    ``names`` are the names ``named`` knows, for the error message. Anything else is
    refused with one :class:`~rhtn.errors.ConfigError`, the same wherever a policy is
    taken (``rhtn.Agent``, ``run_episode``, ``play``, ``DirectiveShield``).

    >>> as_policy("adaptive"), as_policy(Compliant), as_policy(Nonadaptive())
    (Adaptive(), Compliant(), Nonadaptive())
    """
    if isinstance(policy, Policy):
        return policy
    if isinstance(policy, str):
        return named(policy)
    if isinstance(policy, type) and issubclass(policy, Policy):
        return policy()
    raise ConfigError(policy_error(policy, names))


def policy_error(policy: object, names: Iterable[str] = PAPER_NAMES) -> str:
    """The one message for a value that is not a policy."""
    return (
        f"a policy is a name ({', '.join(names)}), a Policy subclass or a Policy "
        f"instance, not {policy!r}"
    )
