"""GTPyhop's API over rhtn's planner: bring GTPyhop domains unchanged, add directives on top.

``import rhtn.gtpyhop as gtpyhop`` and a GTPyhop domain written for GTPyhop runs as it
is: ``Domain``, ``State``, ``Multigoal``, ``declare_actions`` and friends,
``find_plan``, ``run_lazy_lookahead``, ``gtpyhop.current_domain``,
``gtpyhop.verbose``. Planning goes through rhtn's iterative search, specialised to
GTPyhop domains (:mod:`rhtn.gtpyhop.search`), with GTPyhop 1.0's semantics: full
backtracking, and an action that leaves the state unchanged stays in the plan. To run
a module that says ``import gtpyhop`` without editing it, load it with
:func:`import_unchanged`.

On top of GTPyhop: :func:`declare_directive`, :func:`declare_repairs`, and R-HTN agents
that act through the domain's commands (:func:`rebel_lookahead`,
``run_lazy_lookahead(..., policy=Adaptive())``, :func:`rebel_agent`).

>>> import rhtn.gtpyhop as gtpyhop
>>> _ = gtpyhop.Domain("counter")
>>> def inc(s):
...     s.n['x'] += 1
...     return s
>>> _ = gtpyhop.declare_actions(inc)
>>> _ = gtpyhop.declare_unigoal_methods('n', lambda s, a, v: [('inc',), ('n', a, v)])
>>> gtpyhop.set_verbose_level(0)
Verbose level set to 0.
>>> gtpyhop.find_plan(gtpyhop.State('s', n={'x': 0}), [('n', 'x', 2)])
[('inc',), ('inc',)]
"""

from __future__ import annotations

import sys
import types

from rhtn.gtpyhop.adapter import MULTIGOAL, compile_domain, from_tasks, to_tasks
from rhtn.gtpyhop.api import (
    Domain,
    PlanningFailed,
    declare_actions,
    declare_commands,
    declare_methods,
    declare_multigoal_methods,
    declare_operators,
    declare_task_methods,
    declare_unigoal_methods,
    find_domain_by_name,
    find_plan,
    get_current_domain,
    get_recursive_planning,
    get_type,
    get_verbose_level,
    get_verify_goals,
    is_domain_created,
    print_actions,
    print_commands,
    print_domain,
    print_domain_names,
    print_methods,
    print_operators,
    pyhop,
    set_current_domain,
    set_recursive_planning,
    set_verbose_level,
    set_verify_goals,
)
from rhtn.gtpyhop.commands import execute_command
from rhtn.gtpyhop.goals import GoalNotAchieved, goals_not_achieved, m_split_multigoal
from rhtn.gtpyhop.lazy_lookahead import run_lazy_lookahead
from rhtn.gtpyhop.loader import gtpyhop_alias, import_unchanged
from rhtn.gtpyhop.rebel import (
    LookaheadAgent,
    LookaheadRun,
    declare_directive,
    declare_repairs,
    rebel_agent,
    rebel_lookahead,
)
from rhtn.gtpyhop.states import Multigoal, State, copy_state, print_object

print_state = print_object
print_multigoal = print_object

__all__ = [  # noqa: RUF022 -- grouped as GTPyhop's own API, then rhtn's additions
    # GTPyhop's API
    "Domain", "State", "Multigoal",
    "declare_actions", "declare_operators", "declare_commands",
    "declare_task_methods", "declare_methods", "declare_unigoal_methods",
    "declare_multigoal_methods", "m_split_multigoal",
    "find_plan", "pyhop", "run_lazy_lookahead",
    "current_domain", "get_current_domain", "set_current_domain",
    "find_domain_by_name", "is_domain_created",
    "print_domain", "print_domain_names", "print_actions", "print_operators",
    "print_commands", "print_methods", "print_state", "print_multigoal", "get_type",
    "verbose", "set_verbose_level", "get_verbose_level",
    "set_verify_goals", "get_verify_goals",
    "set_recursive_planning", "get_recursive_planning",
    # rhtn's additions
    "GoalNotAchieved", "PlanningFailed", "MULTIGOAL",
    "compile_domain", "to_tasks", "from_tasks", "copy_state", "goals_not_achieved",
    "execute_command", "import_unchanged", "gtpyhop_alias",
    "declare_directive", "declare_repairs", "rebel_agent", "rebel_lookahead",
    "LookaheadAgent", "LookaheadRun",
]


class _GTPyhopModule(types.ModuleType):
    """Makes ``gtpyhop.current_domain`` and ``gtpyhop.verbose`` live, as GTPyhop code expects.

    GTPyhop's examples both read and assign these module attributes
    (``gtpyhop.current_domain = the_domain``, ``gtpyhop.verbose = 3``); properties on
    the module's class route both to the settings in :mod:`rhtn.gtpyhop.api`.
    """

    @property
    def current_domain(self) -> Domain | None:
        """The current domain of the calling thread."""
        return get_current_domain()

    @current_domain.setter
    def current_domain(self, domain: Domain | None) -> None:
        set_current_domain(domain)

    @property
    def verbose(self) -> int:
        """The verbose level (0-3)."""
        return get_verbose_level()

    @verbose.setter
    def verbose(self, level: int) -> None:
        from rhtn.gtpyhop.api import _settings

        if not isinstance(level, int) or not 0 <= level <= 3:
            raise ValueError(f"the verbose level is 0, 1, 2 or 3, not {level!r}")
        _settings.verbose = level


sys.modules[__name__].__class__ = _GTPyhopModule
