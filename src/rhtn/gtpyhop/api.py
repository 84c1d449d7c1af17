"""GTPyhop's domain-writing API over rhtn's planner: domains, declarations, ``find_plan``.

GTPyhop's functions act on a "current domain": ``Domain(name)`` makes a new one current,
``declare_actions(...)`` adds to it, ``find_plan(state, todo_list)`` plans in it. That
current domain, the domain registry behind ``find_domain_by_name`` and the verbosity
level are the only process state in rhtn, and they live here. The current domain is
per thread (falling back to the one last made current anywhere, so single-threaded
GTPyhop code behaves as it always did), and ``find_plan`` resolves it once, then plans
with that domain object only: two threads planning in two domains never interfere.

Every declaration is also a method of :class:`Domain` (``d.declare_actions(...)``,
``d.find_plan(...)``), for code that would rather name its domain than rely on the
current one.
"""

from __future__ import annotations

import threading
import warnings
import weakref
from collections.abc import Callable, Sequence
from typing import Any

from rhtn.errors import DomainError, RhtnError
from rhtn.gtpyhop import search
from rhtn.gtpyhop.adapter import compile_domain, format_item, from_tasks, signature, to_tasks
from rhtn.htn.domain import Domain as RhtnDomain
from rhtn.htn.planner import TreeNode, decompose
from rhtn.htn.planner import find_plan as rhtn_find_plan


class PlanningFailed(RhtnError):
    """``run_lazy_lookahead`` found no plan for its todo list (GTPyhop raises too)."""


class _Settings:
    """GTPyhop's process-wide switches: the verbosity level and goal verification."""

    def __init__(self) -> None:
        self.verbose = 1
        self.verify_goals = True


_settings = _Settings()


class _Current(threading.local):
    """The current domain of one thread; ``chosen`` is False until the thread sets one."""

    domain: Domain | None = None
    chosen = False


_current = _Current()
_last_chosen: list[Domain | None] = [None]
"""The domain last made current in any thread: what threads that chose none see."""
_registry_lock = threading.Lock()
_registry: list[weakref.ref[Domain]] = []
"""Every live domain, in creation order, for ``find_domain_by_name`` (weak references:
a domain nobody holds is forgotten, so the registry does not grow without bound)."""


def get_current_domain() -> Domain | None:
    """The domain that ``find_plan`` and the ``declare_*`` functions use in this thread."""
    return _current.domain if _current.chosen else _last_chosen[0]


def set_current_domain(domain: Domain | None) -> None:
    """Make ``domain`` current in this thread (and for threads that never chose one)."""
    if domain is not None and not isinstance(domain, Domain):
        raise TypeError(f"set_current_domain needs a Domain, not {domain!r}")
    _current.domain = domain
    _current.chosen = True
    _last_chosen[0] = domain


def _require_domain(domain: Domain | None, what: str) -> Domain:
    if domain is None:
        domain = get_current_domain()
    if domain is None:
        raise DomainError(f"{what} needs a domain: create one with Domain(name) first")
    return domain


class Domain:
    """A GTPyhop planning-and-acting domain: actions, commands, methods, and directives.

    ``Domain(name)`` registers the domain and makes it current, as GTPyhop does. The
    attribute names (``_action_dict``, ``_task_method_dict``, ...) are GTPyhop's, so
    code that inspects them keeps working.
    """

    def __init__(self, domain_name: str) -> None:
        self._setup(domain_name)
        set_current_domain(self)

    def _setup(self, domain_name: str) -> None:
        self.__name__ = domain_name
        self._action_dict: dict[str, Callable[..., Any]] = {}
        self._command_dict: dict[str, Callable[..., Any]] = {}
        self._task_method_dict: dict[str, list[Callable[..., Any]]] = {}
        self._unigoal_method_dict: dict[str, list[Callable[..., Any]]] = {}
        self._multigoal_method_list: list[Callable[..., Any]] = []
        self._directives: list[Any] = []
        self._repair_state: Callable[..., Any] | None = None
        self._repair_effect: Callable[..., Any] | None = None
        # (verify, online, echo) -> (signature, compiled rhtn domain)
        self._compiled: dict[tuple[bool, bool, bool], tuple[tuple[Any, ...], RhtnDomain]] = {}
        # verify -> search tables (each knows whether the declarations changed since)
        self._search_tables: dict[bool, search.Tables] = {}
        with _registry_lock:
            _registry[:] = [ref for ref in _registry if ref() is not None]
            _registry.append(weakref.ref(self))

    def __str__(self) -> str:
        return f"<Domain {self.__name__}>"

    def __repr__(self) -> str:
        return (f"Domain({self.__name__!r}: {len(self._action_dict)} actions, "
                f"{len(self._task_method_dict)} tasks, {len(self._unigoal_method_dict)} "
                f"unigoals, {len(self._multigoal_method_list)} multigoal methods)")

    def copy(self, new_name: str | None = None) -> Domain:
        """A new domain with the same declarations; like GTPyhop's copy, it is not made current."""
        other = Domain.__new__(Domain)
        other._setup(new_name or f"{self.__name__}_copy")
        other._action_dict.update(self._action_dict)
        other._command_dict.update(self._command_dict)
        other._task_method_dict.update({k: list(v) for k, v in self._task_method_dict.items()})
        other._unigoal_method_dict.update(
            {k: list(v) for k, v in self._unigoal_method_dict.items()})
        other._multigoal_method_list.extend(self._multigoal_method_list)
        other._directives.extend(self._directives)
        other._repair_state, other._repair_effect = self._repair_state, self._repair_effect
        return other

    def display(self) -> None:
        """Print the domain's actions, commands and methods."""
        print_domain(self)

    # -- declarations ------------------------------------------------------------------

    def declare_actions(self, *actions: Callable[..., Any]) -> dict[str, Callable[..., Any]]:
        """Add actions ``fn(state, *args) -> state | False``, named by their function names."""
        self._action_dict.update({_name_of(a, "action"): a for a in actions})
        return self._action_dict

    def declare_commands(self, *commands: Callable[..., Any]) -> dict[str, Callable[..., Any]]:
        """Add commands ``c_<action>(state, *args)``: what acting executes in the world."""
        self._command_dict.update({_name_of(c, "command"): c for c in commands})
        return self._command_dict

    def declare_task_methods(
        self, task_name: str, *methods: Callable[..., Any]
    ) -> dict[str, list[Callable[..., Any]]]:
        """Add methods ``fn(state, *args) -> list | False`` for ``task_name``, tried in order.

        A method already declared for the task is not added twice.
        """
        _check_name(task_name, "task")
        known = self._task_method_dict.setdefault(task_name, [])
        known.extend(m for m in _unique(methods) if m not in known)
        return self._task_method_dict

    def declare_unigoal_methods(
        self, state_var_name: str, *methods: Callable[..., Any]
    ) -> dict[str, list[Callable[..., Any]]]:
        """Add methods ``fn(state, arg, value) -> list | False`` for goals on ``state_var_name``."""
        _check_name(state_var_name, "state variable")
        known = self._unigoal_method_dict.setdefault(state_var_name, [])
        known.extend(m for m in _unique(methods) if m not in known)
        return self._unigoal_method_dict

    def declare_multigoal_methods(
        self, *methods: Callable[..., Any]
    ) -> list[Callable[..., Any]]:
        """Add methods ``fn(state, multigoal) -> list | False`` for multigoals, tried in order."""
        known = self._multigoal_method_list
        known.extend(m for m in _unique(methods) if m not in known)
        return known

    # -- planning ----------------------------------------------------------------------

    def compiled(self, *, online: bool = False, echo: bool = False) -> RhtnDomain:
        """The rhtn domain this domain plans with (rebuilt only after declarations change)."""
        key = (_settings.verify_goals, online, echo)
        current = signature(self)
        cached = self._compiled.get(key)
        if cached is not None and cached[0] == current:
            return cached[1]
        domain = compile_domain(self, verify_goals=key[0], online=online, echo=echo)
        self._compiled[key] = (current, domain)
        return domain

    def _tables(self) -> search.Tables:
        """The declarations as :mod:`rhtn.gtpyhop.search` reads them (rebuilt after changes)."""
        key = _settings.verify_goals
        cached = self._search_tables.get(key)
        if cached is not None and cached.built_from(self):
            return cached
        self.compiled()  # raises what compiling raises (a reserved name declared)
        tables = search.Tables(self, key)
        self._search_tables[key] = tables
        return tables

    def find_plan(
        self,
        state: Any,
        todo_list: Sequence[Any],
        *,
        max_expansions: int | None = None,
        time_limit: float | None = None,
    ) -> list[tuple[Any, ...]] | bool:
        """Plan for ``todo_list`` from ``state`` in this domain: the actions, or False.

        ``[]`` means there is nothing to do. GTPyhop 1.0's semantics: methods are tried
        in declaration order with full backtracking, and an action that leaves the state
        unchanged stays in the plan. The search is rhtn's loop specialised to GTPyhop
        domains (:mod:`rhtn.gtpyhop.search`), which does not recurse, so a method that
        recurses forever loops instead of overflowing the stack: ``max_expansions`` or
        ``time_limit`` (seconds) bound the search and raise
        :class:`~rhtn.errors.BudgetExceeded` when they run out.
        """
        level = _settings.verbose
        if level == 0 and type(todo_list) is list:
            # The usual call, as directly as it can go: the search checks the todo list
            # itself (a malformed one is Unusual, and to_tasks below names the error).
            try:
                plan = search.plan(self._tables(), state, todo_list, max_expansions, time_limit)
            except search.Unusual:
                plan = rhtn_find_plan(
                    self.compiled(), state, to_tasks(todo_list, _GIVEN),
                    max_expansions=max_expansions, time_limit=time_limit,
                )
            return False if plan is None else plan
        tables = self._tables() if level < 2 else None
        tasks = to_tasks(todo_list, _GIVEN)
        if level >= 1:
            print(f"FP> find_plan, verbose={level}:")
            print(f"    state = {getattr(state, '__name__', state)}")
            print(f"    todo_list = [{', '.join(map(format_item, tasks))}]")
        if tables is None:
            tree = decompose(
                self.compiled(echo=level >= 3), state, tasks,
                max_expansions=max_expansions, time_limit=time_limit,
            )
            plan = None if tree is None else tree.plan
            if tree is not None:
                print("FP> decomposition:")
                for root in tree.roots:
                    _print_tree(root, 1)
        else:
            try:
                plan = search.plan(tables, state, from_tasks(tasks), max_expansions, time_limit)
            except search.Unusual:
                # A malformed item or result: the compiled domain raises its own error.
                plan = rhtn_find_plan(
                    self.compiled(), state, tasks,
                    max_expansions=max_expansions, time_limit=time_limit,
                )
        result: list[tuple[Any, ...]] | bool = False if plan is None else plan
        if level >= 1:
            print(f"FP> result = {result}\n")
        return result


_GIVEN = "the todo list given to find_plan"
"""Where a malformed todo list was found, for the error that names it."""


def _print_tree(node: TreeNode, depth: int) -> None:
    suffix = "" if node.method is None else f"  [{node.method}]"
    print(f"{'  ' * depth}{format_item(node.task)}{suffix}")
    for child in node.children:
        _print_tree(child, depth + 1)


def _name_of(fn: Callable[..., Any], what: str) -> str:
    name = getattr(fn, "__name__", None)
    if not callable(fn) or not isinstance(name, str) or not name:
        raise DomainError(f"a GTPyhop {what} is a named function, not {fn!r}")
    return name


def _check_name(name: object, what: str) -> None:
    if not isinstance(name, str) or not name:
        raise DomainError(f"a {what}'s name must be a non-empty string, not {name!r}")


def _unique(methods: Sequence[Callable[..., Any]]) -> list[Callable[..., Any]]:
    out: list[Callable[..., Any]] = []
    for m in methods:
        if not callable(m):
            raise DomainError(f"a GTPyhop method is a function, not {m!r}")
        if m not in out:
            out.append(m)
    return out


# -- the module-level API, on the current domain ----------------------------------------


def declare_actions(*actions: Callable[..., Any]) -> dict[str, Callable[..., Any]]:
    """Add actions to the current domain (see :meth:`Domain.declare_actions`)."""
    return _require_domain(None, "declare_actions").declare_actions(*actions)


def declare_operators(*actions: Callable[..., Any]) -> dict[str, Callable[..., Any]]:
    """Pyhop's name for :func:`declare_actions`."""
    return declare_actions(*actions)


def declare_commands(*commands: Callable[..., Any]) -> dict[str, Callable[..., Any]]:
    """Add commands to the current domain (see :meth:`Domain.declare_commands`)."""
    return _require_domain(None, "declare_commands").declare_commands(*commands)


def declare_task_methods(
    task_name: str, *methods: Callable[..., Any]
) -> dict[str, list[Callable[..., Any]]]:
    """Add task methods to the current domain (see :meth:`Domain.declare_task_methods`)."""
    return _require_domain(None, "declare_task_methods").declare_task_methods(
        task_name, *methods)


def declare_methods(task: str, *methods: Callable[..., Any]) -> dict[str, list[Callable[..., Any]]]:
    """Pyhop's name for :func:`declare_task_methods`."""
    return declare_task_methods(task, *methods)


def declare_unigoal_methods(
    state_var_name: str, *methods: Callable[..., Any]
) -> dict[str, list[Callable[..., Any]]]:
    """Add unigoal methods to the current domain (see :meth:`Domain.declare_unigoal_methods`)."""
    return _require_domain(None, "declare_unigoal_methods").declare_unigoal_methods(
        state_var_name, *methods)


def declare_multigoal_methods(*methods: Callable[..., Any]) -> list[Callable[..., Any]]:
    """Add multigoal methods to the current domain."""
    return _require_domain(None, "declare_multigoal_methods").declare_multigoal_methods(*methods)


def find_plan(
    state: Any,
    todo_list: Sequence[Any],
    *,
    domain: Domain | None = None,
    max_expansions: int | None = None,
    time_limit: float | None = None,
) -> list[tuple[Any, ...]] | bool:
    """Plan for ``todo_list`` (tasks, actions, unigoals, multigoals) from ``state``.

    Returns the list of actions, ``[]`` when there is nothing to do, or False when no
    plan exists. Plans in ``domain``, by default the current domain; see
    :meth:`Domain.find_plan` for the semantics and the budgets.
    """
    return _require_domain(domain, "find_plan").find_plan(
        state, todo_list, max_expansions=max_expansions, time_limit=time_limit)


def pyhop(state: Any, todo_list: Sequence[Any]) -> list[tuple[Any, ...]] | bool:
    """Pyhop's name for :func:`find_plan`."""
    return find_plan(state, todo_list)


def find_domain_by_name(domain_name: str) -> Domain | None:
    """The first live domain created with this name, or None."""
    with _registry_lock:
        domains = [ref() for ref in _registry]
    return next((d for d in domains if d is not None and d.__name__ == domain_name), None)


def is_domain_created(domain_name: str) -> bool:
    """True when a live domain of this name exists."""
    return find_domain_by_name(domain_name) is not None


def print_domain_names() -> None:
    """Print the names of the live domains."""
    with _registry_lock:
        names = [d.__name__ for d in (ref() for ref in _registry) if d is not None]
    print("-- Domain names:", ", ".join(names) if names else "(none)")


# -- settings ---------------------------------------------------------------------------


def set_verbose_level(level: int) -> None:
    """How much planning prints: 0 nothing, 1 problem and result, 2 the decomposition, 3 each step.

    Level 2 prints the decomposition tree of the plan found (rhtn does not recurse, so
    there are no recursive calls to report); level 3 also prints every action
    application and method attempt as the search makes it.
    """
    if not isinstance(level, int) or not 0 <= level <= 3:
        raise ValueError(f"the verbose level is 0, 1, 2 or 3, not {level!r}")
    _settings.verbose = level
    print(f"Verbose level set to {level}.")


def get_verbose_level() -> int:
    """The current verbose level."""
    return _settings.verbose


def set_verify_goals(value: bool) -> bool:
    """Turn goal verification on or off (process-wide); return the previous setting."""
    previous = _settings.verify_goals
    _settings.verify_goals = bool(value)
    return previous


def get_verify_goals() -> bool:
    """Whether goal methods are followed by GTPyhop's verification tasks."""
    return _settings.verify_goals


def set_recursive_planning(strategy: bool | str, verbose_output: bool = False) -> None:
    """Accepted for GTPyhop compatibility: rhtn always plans with full backtracking.

    GTPyhop 2's non-backtracking strategies (``False``, ``"iterative_greedy"``) are not
    available; asking for one warns and changes nothing.
    """
    if strategy is False or strategy in ("iterative_greedy", "iterative_irrevocable_commitment"):
        warnings.warn(
            "rhtn.gtpyhop always plans with full backtracking (GTPyhop 1.0's semantics); "
            f"strategy {strategy!r} is ignored", stacklevel=2)
    elif strategy not in (True, "recursive_dfs", "iterative_dfs_backtracking"):
        raise ValueError(f"unknown planning strategy {strategy!r}")
    if verbose_output:
        print("rhtn.gtpyhop plans with rhtn's iterative search with full backtracking.")


def get_recursive_planning() -> bool:
    """True: rhtn's planner backtracks like GTPyhop's recursive one (without recursing)."""
    return True


# -- printing ---------------------------------------------------------------------------


def print_domain(domain: Domain | None = None) -> None:
    """Print a domain's (default: the current one's) actions, commands and methods."""
    domain = _require_domain(domain, "print_domain")
    print(f"\nDomain name: {domain.__name__}")
    print_actions(domain)
    print_commands(domain)
    print_methods(domain)


def print_actions(domain: Domain | None = None) -> None:
    """Print the names of a domain's actions."""
    domain = _require_domain(domain, "print_actions")
    print("-- Actions:", ", ".join(domain._action_dict) or "(none)")


def print_operators() -> None:
    """Pyhop's name for :func:`print_actions`."""
    print_actions()


def print_commands(domain: Domain | None = None) -> None:
    """Print the names of a domain's commands."""
    domain = _require_domain(domain, "print_commands")
    print("-- Commands:", ", ".join(domain._command_dict) or "(none)")


def print_methods(domain: Domain | None = None) -> None:
    """Print a domain's task, unigoal and multigoal methods."""
    domain = _require_domain(domain, "print_methods")
    for title, table in (("Task name", domain._task_method_dict),
                         ("State var name", domain._unigoal_method_dict)):
        if table:
            print(f"\n{title + ':':<19}Relevant methods:")
            for name, methods in table.items():
                print(f"{name:<19}" + ", ".join(m.__name__ for m in methods))
    print("-- Multigoal methods:",
          ", ".join(m.__name__ for m in domain._multigoal_method_list) or "(none)")
    print("")


def get_type(obj: object) -> str:
    """The name of ``obj``'s type, as GTPyhop reports it."""
    return type(obj).__name__
