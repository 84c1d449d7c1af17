"""The agent variants by name: the paper's three, two beyond it, and any plugin's.

=================  ==============================================================
``compliant``      ignores directives (paper)
``nonadaptive``    abandons its goal on any D-discrepancy (paper)
``adaptive``       repairs with the greedy Manhattan step (paper, docs/worlds.md)
``adaptive-plan``  repairs with the first step of a shortest safe path; stops when
                   boxed in (:mod:`rhtn.worlds.planning`)
``adaptive-wait``  ``adaptive-plan`` that waits beside a covered goal while hazards
                   move, for at most ``patience`` ticks (:mod:`rhtn.worlds.patience`)
=================  ==============================================================

A :class:`Variant` is a name, a policy (what the agent does about a D-discrepancy,
:mod:`rhtn.rebel.policies`) and a repair strategy (the repair procedure its world's
domain registers, :mod:`rhtn.worlds.strategies`), both as objects: an episode builds
its agents from them, nothing dispatches on the name. A third-party variant joins through
the entry-point group ``rhtn.variants`` (:mod:`rhtn.worlds.plugins`).

Every variant but Compliant is *careful*: it never knowingly makes a move that breaks a
hard directive. How far an agent looks ahead (``lookahead``) is an option of every
variant, given to :func:`rhtn.worlds.run_episode` beside it.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any

from rhtn.errors import ConfigError
from rhtn.rebel.policies import PAPER_POLICIES, Adaptive, Policy, PolicyLike, policy_error
from rhtn.worlds.plugins import Registry
from rhtn.worlds.strategies import GreedyRepair, PlanRepair, RepairStrategy, Strategy, WaitRepair


@dataclass(frozen=True, slots=True)
class Drawing:
    """How figures draw a variant's line, so it looks the same in every figure.

    Attributes:
        colour: a matplotlib colour (``"#2ca02c"``); None takes the next colour of
            matplotlib's cycle, which differs from figure to figure.
        marker: a matplotlib marker (``"^"``).
        linestyle: a matplotlib line style (``"-"``, ``"--"``).
        zorder: the line's layer: higher is drawn on top.
    """

    colour: str | None = None
    marker: str = "o"
    linestyle: str = "-"
    zorder: int = 2


@dataclass(frozen=True, slots=True)
class Variant:
    """An agent variant: its name, its policy and its repair strategy.

    Attributes:
        name: the name tables, figures and ``--agent`` know it by.
        policy: the variant's :class:`~rhtn.rebel.policies.Policy` class.
        repair: the repair strategy its world's domain uses.
        paper: True for the paper's three variants.
        summary: one line on what it does, for listings.
        drawing: how figures draw its line (default: matplotlib's next colour, circles).
    """

    name: str
    policy: type[Policy]
    repair: RepairStrategy = field(default_factory=GreedyRepair)
    paper: bool = False
    summary: str = ""
    drawing: Drawing = Drawing()

    @property
    def careful(self) -> bool:
        """True when the variant heeds directives (every variant but Compliant)."""
        return self.policy.heeds_directives

    def with_options(self, **options: object) -> Variant:
        """The variant with its repair's own settings changed (``patience=5``).

        Raises :class:`ConfigError` for a setting its repair does not have, naming the
        variants that have it.
        """
        own = self.repair.options()
        for key in options:
            if key not in own:
                having = [v.name for v in VARIANTS.values() if key in v.repair.options()]
                raise ConfigError(
                    f"{key} is an option of {' and '.join(having) or 'no variant'}, "
                    f"not of {self.name}"
                )
        if not options:
            return self
        repair: Any = self.repair  # a repair with settings is a dataclass (RepairStrategy)
        return dataclasses.replace(self, repair=dataclasses.replace(repair, **options))


def _first_line(policy: type[Policy]) -> str:
    return (policy.__doc__ or "").strip().splitlines()[0]


# Nonadaptive and Adaptive often share a line at 0 (discrepancies, deaths): Nonadaptive
# is drawn dashed and on top, so both stay visible.
_PAPER_DRAWINGS: dict[str, Drawing] = {
    "compliant": Drawing("#d62728", "o"),
    "nonadaptive": Drawing("#7f7f7f", "s", linestyle="--", zorder=3),
    "adaptive": Drawing("#2ca02c", "^"),
}

PAPER: tuple[Variant, ...] = tuple(
    Variant(p.name, p, paper=True, summary=_first_line(p), drawing=_PAPER_DRAWINGS[p.name])
    for p in PAPER_POLICIES
)
"""The paper's three variants (Compliant, Nonadaptive, Adaptive), in the paper's order."""

ADAPTIVE: Variant = next(v for v in PAPER if v.policy is Adaptive)
"""The paper's Adaptive: the variant the others are compared with."""

ADAPTIVE_PLAN = Variant("adaptive-plan", Adaptive, PlanRepair(),
                        summary="repairs with the first step of a shortest safe path",
                        drawing=Drawing("#1f77b4", "D"))
"""Adaptive repairing with the first step of a shortest safe path."""

ADAPTIVE_WAIT = Variant(
    "adaptive-wait", Adaptive, WaitRepair(),
    summary="adaptive-plan that waits beside a covered goal, for at most patience ticks",
    drawing=Drawing("#9467bd", "v"))
"""``adaptive-plan`` that waits beside a covered goal, for at most ``patience`` ticks."""

BUILTIN_VARIANTS: tuple[Variant, ...] = (*PAPER, ADAPTIVE_PLAN, ADAPTIVE_WAIT)
"""rhtn's own variants, in the order tables and figures list them."""

VARIANTS: Registry[Variant] = Registry("agent", "rhtn.variants", Variant, BUILTIN_VARIANTS)
"""Read-only: variant name -> :class:`Variant`, rhtn's own first, then the plugins'."""

PAPER_VARIANTS: tuple[str, ...] = tuple(v.name for v in BUILTIN_VARIANTS if v.paper)
"""The names of the paper's variants (:attr:`Variant.paper`), in the paper's order: the
agents of the paper's grid, its claims and its figures."""

DEFAULT_VARIANT: str = ADAPTIVE.name
"""The variant a command runs when none is named: the paper's Adaptive."""

EXTENDED: tuple[str, ...] = tuple(v.name for v in BUILTIN_VARIANTS if not v.paper)
"""rhtn's own variants beyond the paper."""

CAREFUL: tuple[str, ...] = tuple(v.name for v in BUILTIN_VARIANTS if v.careful)
"""rhtn's own variants that heed directives: under wind too, they incur no D-discrepancy."""


def careful_variants() -> tuple[str, ...]:
    """Every registered variant that heeds directives, plugins' included (loads them)."""
    return tuple(name for name, variant in VARIANTS.items() if variant.careful)


def variant_named(name: object, *, patience: int | None = None) -> Variant:
    """The variant called ``name``; ``patience`` sets ``adaptive-wait``'s bound.

    >>> variant_named("adaptive-wait", patience=5).repair
    WaitRepair(patience=5, name='wait', waits=True)
    """
    variant = VARIANTS.named(name, "choose a variant:")
    return variant if patience is None else variant.with_options(patience=patience)


@dataclass(frozen=True, slots=True)
class Chosen:
    """What an ``agent`` argument amounts to: the name records carry, the policy, the strategy."""

    name: str
    policy: Policy
    strategy: Strategy


def choose(agent: PolicyLike, *, patience: int | None = None, lookahead: int = 1) -> Chosen:
    """The variant an ``agent`` argument names: a variant's name, a Policy class or object.

    A Policy of a registered variant (``Adaptive()``) gets that variant's repair; a
    Policy of one's own gets the paper's greedy repair. ``patience`` is refused for a
    Policy: it is a setting of a variant's repair. Raises :class:`ConfigError` for
    anything else, a bad ``patience`` or a bad ``lookahead``.
    """
    if isinstance(agent, str):
        variant = variant_named(agent, patience=patience)
        return Chosen(variant.name, variant.policy(), Strategy(variant.repair, lookahead))
    if isinstance(agent, type) and issubclass(agent, Policy):
        agent = agent()
    if not isinstance(agent, Policy):
        raise ConfigError(policy_error(agent, VARIANTS))
    if patience is not None:
        raise ConfigError(f"patience goes with an agent named {ADAPTIVE_WAIT.name}, not a Policy")
    repair: RepairStrategy = GreedyRepair()
    for variant in VARIANTS.values():
        if variant.name == agent.name and type(agent) is variant.policy:
            repair = variant.repair
            break
    return Chosen(agent.name, agent, Strategy(repair, lookahead))
