"""Executing a plan's actions in the world: GTPyhop's commands.

Each action ``a`` is executed by its command ``c_a``, or by the action itself when the
domain declares no command, on a copy of the current state; what the command returns is
the state observed in the world, and anything but a state is a failed command. Both
actors use this: :func:`rhtn.gtpyhop.lazy_lookahead.run_lazy_lookahead` and
:func:`rhtn.gtpyhop.rebel.rebel_lookahead`.
"""

from __future__ import annotations

from typing import Any

from rhtn.errors import DomainError
from rhtn.gtpyhop.api import Domain
from rhtn.gtpyhop.states import State, copy_state
from rhtn.htn.tasks import Task


def command_for(domain: Domain, action: Task) -> Any:
    """The function that executes ``action`` in the world: ``c_<name>``, else the action."""
    command = domain._command_dict.get("c_" + action[0])
    if command is None:
        command = domain._action_dict.get(action[0])
    if command is None:
        raise DomainError(
            f"domain {domain.__name__!r} has neither a command c_{action[0]} nor an action "
            f"{action[0]} to execute {action!r}"
        )
    return command


def execute_command(domain: Domain, state: Any, action: Task) -> Any:
    """Execute ``action``'s command on a copy of ``state``: the new state, or None on failure."""
    new_state = command_for(domain, action)(copy_state(state), *action[1:])
    if isinstance(new_state, State) or (
        new_state is not None and type(new_state) is type(state)
    ):
        return new_state
    return None
