"""GTPyhop's actor, ``run_lazy_lookahead``: plan, execute the plan's commands, re-plan on failure.

Each action ``a`` of a plan is executed by its command ``c_a`` (or by the action
itself when no command is declared) on a copy of the current state; what the command
returns is the state observed in the world. A command that returns something other
than a state has failed, and the actor plans again from where it is.

With ``policy=`` the actor is an R-HTN agent instead (see :mod:`rhtn.gtpyhop.rebel`):
it plans only up to its next action, checks the domain's directives on the current
and the projected state before executing it (Algorithm 1), and refuses or repairs as
its policy says.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from rhtn.gtpyhop.api import Domain, PlanningFailed, _require_domain, _settings
from rhtn.gtpyhop.commands import execute_command
from rhtn.gtpyhop.rebel import FAILED, rebel_lookahead
from rhtn.rebel.policies import Policy


def run_lazy_lookahead(
    state: Any,
    todo_list: Sequence[Any],
    max_tries: int = 10,
    *,
    policy: Policy | None = None,
    domain: Domain | None = None,
    **rebel_options: Any,
) -> Any:
    """Plan and act until ``todo_list`` needs nothing more; return the final state.

    Without ``policy`` this is GTPyhop's ``run_lazy_lookahead``: up to ``max_tries``
    times, plan with :func:`~rhtn.gtpyhop.api.find_plan`, return the state if the plan is
    empty, else execute its commands one by one, re-planning after a failed one. It
    raises :class:`~rhtn.gtpyhop.api.PlanningFailed` when no plan exists.

    With ``policy`` (:class:`~rhtn.Compliant`, :class:`~rhtn.Nonadaptive`,
    :class:`~rhtn.Adaptive`) an R-HTN agent acts instead, through the same commands, with
    the domain's directives checked before every action; ``rebel_options`` go to
    :func:`rhtn.gtpyhop.rebel.rebel_lookahead`, which also returns the decisions.
    """
    domain = _require_domain(domain, "run_lazy_lookahead")
    if policy is not None:
        run = rebel_lookahead(state, todo_list, policy=policy, max_tries=max_tries,
                              domain=domain, **rebel_options)
        if run.status == FAILED:
            raise PlanningFailed(f"run_lazy_lookahead: no plan for {todo_list!r}")
        return run.state
    if rebel_options:
        raise TypeError(f"options {sorted(rebel_options)} need a policy=")
    talk = _settings.verbose >= 1
    for tries in range(1, max_tries + 1):
        if talk:
            print(f"RLL> call {tries} to find_plan")
        plan = domain.find_plan(state, todo_list)
        if plan is False:
            raise PlanningFailed("run_lazy_lookahead: find_plan has failed")
        if plan == []:
            if talk:
                print(f"RLL> empty plan: done after {tries} calls to find_plan")
            return state
        for action in plan:  # type: ignore[union-attr]
            if talk:
                print("RLL> command:", ("c_" + action[0], *action[1:]))
            new_state = execute_command(domain, state, action)
            if new_state is None:
                if talk:
                    print(f"RLL> command c_{action[0]} failed; planning again")
                break
            state = new_state
    if talk:
        print("RLL> too many tries, giving up")
    return state
