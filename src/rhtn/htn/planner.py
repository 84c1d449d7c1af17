"""The SHOP-style, total-order search at the heart of rhtn (the non-underlined part of Algorithm 1).

One loop, no Python recursion: the task list is an immutable linked list of cells
``(task, parent_node, next_cell)``, so a choice point remembers a task list by reference
and backtracking costs nothing to set up. A choice point is pushed only while a compound
task has methods left to try; methods are evaluated lazily, one at a time.

A method returns one decomposition (a list of subtasks) or several, as an iterator of
such lists (a generator, say one decomposition per binding of a free variable). The
iterator is pulled for its first decomposition and kept in the choice point; backtracking
pulls its next one before moving on to the task's next method, so the iterator is never
advanced further than the search needs.

The same loop serves offline planning (:func:`find_plan`, :func:`decompose`: run to the
end) and online planning (:func:`seek_first_action`: stop at the first applicable action,
which the R-HTN agent then checks against its directives).
"""

from __future__ import annotations

import inspect
import sys
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

from rhtn.errors import BudgetExceeded, DomainError
from rhtn.htn import revisits
from rhtn.htn.domain import Domain, Method
from rhtn.htn.revisits import DEPTH, Frame, MarkIndex, drop_marks, find_on_branch, new_mark
from rhtn.htn.tasks import Task, check_task, is_task
from rhtn.limits import check_max_expansions, check_time_limit

Cell = tuple[Task, Any, Any]
"""One cell of the task list: ``(task, parent_node, next_cell)``; ``None`` is the empty list."""

Accept = Callable[[Task, Any, Any], bool]
"""``accept(action, projected state, rest of the task list) -> bool`` (see seek_first_action)."""

Node = tuple[Task, "str | None", Any, int, Any]
"""A decomposition-tree node: ``(task, method name or None for an action, parent, serial,
mark)``; ``mark`` is None unless the domain prunes revisits (see :func:`find_plan`)."""


def to_cells(tasks: Iterable[Task], parent: Any = None, rest: Any = None) -> Any:
    """Build a linked task list holding ``tasks`` in order, followed by ``rest``."""
    cells = rest
    for task in reversed(list(tasks)):
        cells = (task, parent, cells)
    return cells


def from_cells(cells: Any) -> list[Task]:
    """The tasks of a linked task list, in order."""
    out = []
    while cells is not None:
        out.append(cells[0])
        cells = cells[2]
    return out


@dataclass(slots=True)
class TreeNode:
    """One node of a decomposition tree: a task, the method that decomposed it, its children.

    ``method`` is None for an action (a leaf).
    """

    task: Task
    method: str | None
    children: list[TreeNode] = field(default_factory=list)

    def is_action(self) -> bool:
        """True for a leaf: a primitive task that was executed (or projected)."""
        return self.method is None

    def lines(self, indent: int = 0) -> list[str]:
        """The subtree as indented text lines, one node a line.

        Walked with an explicit stack, so a tree deeper than the recursion limit (a plan
        of 100,000 recursive steps) is written too.
        """
        out = []
        todo: list[tuple[TreeNode, int]] = [(self, indent)]
        while todo:
            node, depth = todo.pop()
            head = "  " * depth + repr(node.task)
            if node.method is not None:
                head += f"  [{node.method}]"
            out.append(head)
            todo.extend((child, depth + 1) for child in reversed(node.children))
        return out


@dataclass(frozen=True, slots=True)
class Decomposition:
    """A solved planning problem: the plan and the tree of tasks and methods that produced it."""

    plan: list[Task]
    roots: list[TreeNode]
    state: Any
    expansions: int

    def explain(self) -> str:
        """The tree as indented text: each task with the method that decomposed it."""
        return "\n".join(line for root in self.roots for line in root.lines())


@dataclass(frozen=True, slots=True)
class FirstAction:
    """What online planning found: the first applicable action ``a0`` and what follows it.

    ``action`` is None when the task list decomposed to nothing at all (the tasks are
    already achieved); ``projected`` is then the unchanged state.
    """

    action: Task | None
    projected: Any
    rest: Any
    node: Node
    expansions: int


def find_plan(
    domain: Domain,
    state: Any,
    tasks: Sequence[Task],
    *,
    max_expansions: int | None = None,
    time_limit: float | None = None,
) -> list[Task] | None:
    """Plan offline: the list of ground actions achieving ``tasks`` from ``state``.

    Returns ``[]`` when there is nothing to do and ``None`` when no plan exists. Methods
    are tried in registration order with full chronological backtracking; a method that
    returns an iterator of subtask lists has its decompositions tried one at a time, in
    the order it yields them, before the task's next method. A compound task named in
    ``domain.revisit_tasks`` is not decomposed when the same task (same arguments) is
    already being decomposed in an equal state higher on the same branch: that branch
    loops without progress (HyperTensioN's "dejavu"; states must be hashable). With
    ``domain.remember_visits`` such a task is also not decomposed where the search has
    already decomposed the very same task-list cell in an equal state (on any branch):
    that subsearch is exhausted, or still open above. With ``domain.remember_failures``
    the search also remembers each such task whose whole subtree failed without ever
    getting past the task (to the rest of the task list), with the marks of the guarded
    ancestors that pruned something in it; the same task met again in an equal state
    while those ancestors (equal tasks in equal states) are again on the branch is not
    decomposed: its search would fail the same way, whatever the rest of the list is.
    Raises
    :class:`~rhtn.errors.BudgetExceeded` when ``max_expansions`` (task expansions) or
    ``time_limit`` (seconds) runs out, and :class:`~rhtn.errors.DomainError` on a
    malformed domain.

    >>> d = Domain("counter")
    >>> d.add_action(lambda s, by: s + by, name="inc")
    >>> d.add_method("count_to", lambda s, g: [("inc", 1), ("count_to", g)] if s < g else None)
    >>> d.add_method("count_to", lambda s, g: [] if s == g else None)
    >>> find_plan(d, 0, [("count_to", 3)])
    [('inc', 1), ('inc', 1), ('inc', 1)]
    """
    result = _search(domain, state, _initial_cells(tasks), False, max_expansions, time_limit)
    return None if result is None else result[0]


def decompose(
    domain: Domain,
    state: Any,
    tasks: Sequence[Task],
    *,
    max_expansions: int | None = None,
    time_limit: float | None = None,
) -> Decomposition | None:
    """Plan offline like :func:`find_plan`, and also return the decomposition tree."""
    result = _search(
        domain, state, _initial_cells(tasks), False, max_expansions, time_limit, track_tree=True
    )
    if result is None:
        return None
    plan, final_state, expansions, nodes = result
    return Decomposition(plan, _build_tree(nodes), final_state, expansions)


def seek_first_action(
    domain: Domain,
    state: Any,
    cells: Any,
    *,
    serial: int = 0,
    max_expansions: int | None = None,
    time_limit: float | None = None,
    accept: Accept | None = None,
) -> FirstAction | None:
    """Decompose the linked task list ``cells`` until its first applicable action.

    This is RSeekPlan up to line 10 of Algorithm 1, with backtracking among the methods
    tried on the way. Returns None when no method sequence yields an applicable action,
    and a :class:`FirstAction` whose ``action`` is None when the tasks decompose to
    nothing (already achieved).
    ``serial`` stamps the tree nodes this call creates, so a caller can tell them apart
    from nodes made by earlier calls.
    ``accept(action, projected, rest)``, if given, is asked about every applicable first
    action with the state it leads to and the task list after it; False treats the
    action as not applicable here, so the search backtracks (the next binding, the next
    method) as it would for an inapplicable one. The generic plan repair
    (:mod:`rhtn.rebel.plan_repair`) refuses unsafe actions this way.
    """
    if accept is None and time_limit is None:
        result = first_action(domain, state, cells, serial,
                              _expansion_limit(max_expansions))
    else:
        result = _search(domain, state, cells, True, max_expansions, time_limit,
                         serial=serial, accept=accept)
    if result is None:
        return None
    action, projected, rest, node, expansions = result
    return FirstAction(action, projected, rest, node, expansions)


def first_action(domain: Domain, state: Any, cells: Any, serial: int, limit: int) -> Any:
    """:func:`seek_first_action` without a time limit or ``accept``, as a plain tuple.

    Returns ``(action, projected, rest, node, expansions)`` (what :class:`FirstAction`
    holds) or None; ``limit`` is a checked expansion budget (``sys.maxsize`` for none).
    The online agent takes one decision per agent per tick, so this is its hot path:
    most decisions decompose straight down to an applicable action, trying methods in
    order with nothing to undo, and that descent runs here without the bookkeeping of
    backtracking. At the first step that would need it (an inapplicable action, a task
    no method applies to, a method yielding its decompositions lazily, the budget
    running out, revisit pruning), the general search runs from the start instead;
    methods and actions are functions of the state, so it finds exactly what it would
    have found alone, with the same expansion count.
    """
    if domain.revisit_tasks or domain.remember_visits:
        return _search(domain, state, cells, True, limit, None, serial=serial)
    start = cells
    actions = domain.actions
    methods = domain.methods
    state_type = type(state)
    # A result of the state's own type is a new state at once, unless None, False or True
    # could be one (a state that is a bool or None): then every result takes the full test.
    same_type = None if state_type is bool or state is None else state_type
    expansions = 0
    while cells is not None:
        task, parent, rest = cells
        name = task[0]
        fn = actions.get(name)
        if fn is not None:
            expansions += 1
            try:
                # A one-argument action (each move of the grid worlds) is called without
                # slicing its task: the slice and the star-call cost as much as a move.
                new_state = fn(state, task[1]) if len(task) == 2 else fn(state, *task[1:])
            except TypeError:
                _check_arity(domain, "action", name, fn, state, task, parent)
                raise
            if type(new_state) is same_type or not (
                new_state is None or new_state is False or new_state is True
                or not isinstance(new_state, state_type)
            ):
                return task, new_state, rest, (task, None, parent, serial, None), expansions
            break  # not applicable (backtrack), or a bad result the search reports
        task_methods = methods.get(name)
        if task_methods is None:
            raise _undeclared(domain, task, parent)
        # A two-argument task (reach(agent, goal)) is passed on without the slice.
        args = None if len(task) == 3 else task[1:]
        for method in task_methods:
            expansions += 1
            if expansions > limit:
                break
            try:
                subtasks = (method.fn(state, task[1], task[2]) if args is None
                            else method.fn(state, *args))
            except TypeError:
                _check_arity(domain, f"method {method.name!r} of", name, method.fn, state,
                             task, parent)
                raise
            if subtasks is None or subtasks is False:
                continue
            if type(subtasks) is not list:
                expansions = limit + 1  # an iterator of decompositions: the general search
                break
            node = (task, method.name, parent if parent is None or parent[3] == serial else None,
                    serial, None)
            if len(subtasks) == 2:  # a step and the rest of the way: most decompositions
                first, second = subtasks
                if type(first) is not tuple or not first or type(first[0]) is not str:
                    check_task(first, f"the result of method {method.name!r} for {task!r}")
                if type(second) is not tuple or not second or type(second[0]) is not str:
                    check_task(second, f"the result of method {method.name!r} for {task!r}")
                cells = (first, node, (second, node, rest))
                break
            cells = rest
            for sub in reversed(subtasks):
                if type(sub) is not tuple or not sub or type(sub[0]) is not str:
                    check_task(sub, f"the result of method {method.name!r} for {task!r}")
                cells = (sub, node, cells)
            break
        else:
            break  # no method applies: backtrack
        if expansions > limit:
            break
    else:
        return None, state, None, None, expansions
    return _search(domain, state, start, True, limit, None, serial=serial)


def _expansion_limit(max_expansions: int | None) -> int:
    """A checked ``max_expansions`` as a bound on expansions (``sys.maxsize`` for none)."""
    max_expansions = check_max_expansions(max_expansions)
    return sys.maxsize if max_expansions is None else max_expansions


def _initial_cells(tasks: Sequence[Task]) -> Any:
    if isinstance(tasks, str | bytes) or not isinstance(tasks, Sequence):
        raise DomainError(f"the task list must be a list of tasks, not {tasks!r}")
    for task in tasks:
        check_task(task, "the initial task list")
    return to_cells(tasks)


def _search(
    domain: Domain,
    state: Any,
    cells: Any,
    first_action_only: bool,
    max_expansions: int | None,
    time_limit: float | None,
    *,
    track_tree: bool = False,
    serial: int = 0,
    accept: Accept | None = None,
) -> Any:
    actions = domain.actions
    methods = domain.methods
    # Recursive tasks not to decompose again on their own branch in the same state.
    revisit = domain.revisit_tasks
    visited: set[tuple[int, Any]] | None = set() if domain.remember_visits else None
    # Every live mark by (task, state hash), and the keys in the order the marks were
    # made, so that backtracking to a choice point drops the marks made after it. A
    # revisit is then found among the few marks of the same task and state, not by
    # walking the whole branch (as long as the plan, in a tail-recursive domain).
    marks_by_key: MarkIndex = {}
    mark_log: list[tuple[Task, int]] = []
    kept: list[Any] = []
    # The failure memo (see find_plan). Off with ``accept``: a refusal depends on the rest
    # of the task list, so a failure under it is not the task's own.
    remember = bool(revisit) and domain.remember_failures and accept is None
    failed: revisits.Failures = {}
    frames: list[Frame] = []
    open_frames: list[Frame] = []  # the frames whose rest the search has not reached
    watch: Any = revisits.NO_CELL  # the rest of the innermost open frame
    state_type = type(state)
    max_expansions = check_max_expansions(max_expansions)
    time_limit = check_time_limit(time_limit)
    limit = max_expansions if max_expansions is not None else sys.maxsize
    started = time.perf_counter()
    deadline = started + time_limit if time_limit is not None else None
    plan: list[Task] = []
    nodes: list[Node] = []
    # Choice point: (task, parent, rest, state, plan length, node count, next method index,
    # None or the (method, iterator) whose further decompositions come first, and the
    # number of marks made before the task's own).
    choices: list[tuple[Any, ...]] = []
    expansions = 0
    # (task, parent, rest, method index, pending) of a compound task to resume after
    # backtracking.
    resume: tuple[Any, ...] | None = None

    while True:
        if resume is None:
            if cells is None:
                if first_action_only:
                    # Every remaining task decomposed to nothing: done, with no action.
                    return None, state, None, None, expansions
                return plan, state, expansions, nodes
            if cells is watch:
                # Past a guarded task: a later failure may be the rest's doing.
                watch = revisits.reach_rest(open_frames, cells)
            task, parent, rest = cells
            name = task[0]
            fn = actions.get(name)
            if fn is not None:
                expansions += 1
                try:
                    new_state = fn(state, *task[1:])
                except TypeError:
                    _check_arity(domain, "action", name, fn, state, task, parent)
                    raise
                if deadline is not None and time.perf_counter() > deadline:
                    raise _out_of_time(time_limit, expansions, started)
                if new_state is not None and new_state is not False:
                    if new_state is True or (
                        type(new_state) is not state_type and not isinstance(new_state, state_type)
                    ):
                        raise DomainError(
                            f"domain {domain.name!r}: action {name!r} returned {new_state!r} "
                            f"for {task!r}; an action returns a new state (like the "
                            f"{state_type.__name__} it was given) or None when not applicable"
                        )
                    if not first_action_only:
                        plan.append(task)
                        if track_tree:
                            nodes.append((task, None, parent, serial, None))
                        state = new_state
                        cells = rest
                        continue
                    if accept is None or accept(task, new_state, rest):
                        return (task, new_state, rest, (task, None, parent, serial, None),
                                expansions)
                    # Refused by ``accept``: backtrack as if the action were not applicable.
                resume = _backtrack(choices)
                if resume is None:
                    return None
                cells, state, plan_len, node_len, resume = resume
                del plan[plan_len:]
                del nodes[node_len:]
                if len(mark_log) > resume[5]:
                    drop_marks(marks_by_key, mark_log, resume[5])
                if frames and frames[-1][0] > len(choices):
                    watch = revisits.close_frames(frames, open_frames, failed, len(choices),
                                                  watch)
                continue
            task_methods = methods.get(name)
            if task_methods is None:
                raise _undeclared(domain, task, parent)
            index = 0
            mark = None
            marks_before = len(mark_log)
            if revisit:
                # The mark chain links the guarded ancestors on this branch (see Mark).
                # Seeing this task in this state there again means a loop that made no
                # progress: no method is tried (HyperTensioN's dejavu). The marks of the
                # same task and state hash are looked up, then checked to be on the chain.
                mark = parent[4] if parent is not None and parent[3] == serial else None
                if name in revisit:
                    if visited is not None:
                        # The same cell (this task, its parent, the rest of the list) in an
                        # equal state was decomposed before: that search is done (it failed)
                        # or still open above this point, so it need not run again.
                        seen_key = (id(cells), state)
                        if seen_key in visited:
                            index = len(task_methods)
                        else:
                            visited.add(seen_key)
                            kept.append(cells)  # keeps id(cells) from being reused
                    key = (task, hash(state))
                    same = marks_by_key.get(key)
                    ancestor = None if same is None else find_on_branch(same, mark, state)
                    if ancestor is not None:
                        index = len(task_methods)
                        if frames:
                            revisits.depend(frames[-1], (ancestor,))
                    elif remember and index == 0:
                        entries = failed.get(key) if failed else None
                        causes = None if entries is None else revisits.known_failure(
                            entries, state, mark, marks_by_key)
                        if causes is not None:
                            # This task failed in an equal state before, under ancestors
                            # that are all on this branch again: it would fail again.
                            index = len(task_methods)
                            if frames and causes:
                                revisits.depend(frames[-1], causes)
                        else:
                            frame = [len(choices), key, state, 0, None, rest, True, None]
                            mark = new_mark(key, state, mark, marks_by_key, mark_log, frame)
                            frame[DEPTH] = mark[4]
                            frames.append(frame)
                            open_frames.append(frame)
                            watch = rest
                    else:
                        mark = new_mark(key, state, mark, marks_by_key, mark_log)
        else:
            task, parent, rest, index, pending, marks_before = resume
            resume = None
            task_methods = methods[task[0]]
            mark = None
            if revisit:
                mark = parent[4] if parent is not None and parent[3] == serial else None
                if task[0] in revisit:
                    # A resumed guarded task's frame is the innermost: the ones begun
                    # below it were closed when the search backtracked to it.
                    mark = new_mark((task, hash(state)), state, mark, marks_by_key, mark_log,
                                    frames[-1] if remember else None)
            if pending is not None:
                # A method that yields its decompositions lazily: its next one comes before
                # the task's next method.
                expansions += 1
                if expansions > limit:
                    raise BudgetExceeded(
                        "max_expansions", limit, limit, time.perf_counter() - started
                    )
                method, alternatives = pending
                subtasks = _pull(domain, method, task, alternatives)
                if deadline is not None and time.perf_counter() > deadline:
                    raise _out_of_time(time_limit, expansions, started)
                if subtasks is not None:
                    choices.append((task, parent, rest, state, len(plan), len(nodes), index,
                                    pending, marks_before))
                    node = (task, method.name,
                            parent if parent is None or parent[3] == serial else None, serial,
                            mark)
                    if track_tree:
                        nodes.append(node)
                    cells = _push_subtasks(subtasks, node, rest, method, task)
                    continue

        # Try the methods of a compound task, lazily, from ``index`` on.
        args = task[1:]
        count = len(task_methods)
        while index < count:
            expansions += 1
            if expansions > limit:
                raise BudgetExceeded(
                    "max_expansions", limit, limit, time.perf_counter() - started
                )
            method = task_methods[index]
            index += 1
            try:
                subtasks = method.fn(state, *args)
            except TypeError:
                _check_arity(domain, f"method {method.name!r} of", task[0], method.fn, state,
                             task, parent)
                raise
            # After every call, not every n expansions: one slow method is enough to overrun.
            if deadline is not None and time.perf_counter() > deadline:
                raise _out_of_time(time_limit, expansions, started)
            if subtasks is None or subtasks is False:
                continue
            if type(subtasks) is not list:
                if not hasattr(subtasks, "__next__"):
                    raise DomainError(
                        f"domain {domain.name!r}: method {method.name!r} of {task[0]!r} "
                        f"returned {subtasks!r} for {task!r}; a method returns a list of "
                        f"tasks, an iterator of such lists, or None when it does not apply"
                    )
                alternatives = subtasks
                subtasks = _pull(domain, method, task, alternatives)
                if subtasks is None:
                    continue
                choices.append((task, parent, rest, state, len(plan), len(nodes), index,
                                (method, alternatives), marks_before))
            elif index < count:
                choices.append((task, parent, rest, state, len(plan), len(nodes), index, None,
                                marks_before))
            # Online, a node never points at an earlier decision's nodes: memory stays bounded
            # however long the agent runs.
            node = (task, method.name, parent if parent is None or parent[3] == serial else None,
                    serial, mark)
            if track_tree:
                nodes.append(node)
            new_cells = rest
            for sub in reversed(subtasks):
                # is_task, inline: every subtask of every decomposition passes here.
                if type(sub) is not tuple or not sub or type(sub[0]) is not str:
                    check_task(sub, f"the result of method {method.name!r} for {task!r}")
                new_cells = (sub, node, new_cells)
            cells = new_cells
            break
        else:
            resume = _backtrack(choices)
            if resume is None:
                return None
            cells, state, plan_len, node_len, resume = resume
            del plan[plan_len:]
            del nodes[node_len:]
            if len(mark_log) > resume[5]:
                drop_marks(marks_by_key, mark_log, resume[5])
            if frames and frames[-1][0] > len(choices):
                watch = revisits.close_frames(frames, open_frames, failed, len(choices), watch)


def _pull(domain: Domain, method: Method, task: Task, alternatives: Any) -> list[Task] | None:
    """The next decomposition of a method that yields them one at a time, or None at the end."""
    for subtasks in alternatives:
        if type(subtasks) is not list:
            raise DomainError(
                f"domain {domain.name!r}: method {method.name!r} of {task[0]!r} yielded "
                f"{subtasks!r} for {task!r}; each decomposition it yields is a list of tasks"
            )
        return subtasks
    return None


def _push_subtasks(subtasks: list[Task], node: Node, rest: Any, method: Method, task: Task) -> Any:
    """The task list ``subtasks`` then ``rest``, each subtask checked and tied to ``node``."""
    cells = rest
    for sub in reversed(subtasks):
        if not is_task(sub):
            check_task(sub, f"the result of method {method.name!r} for {task!r}")
        cells = (sub, node, cells)
    return cells


def _backtrack(choices: list[tuple[Any, ...]]) -> tuple[Any, ...] | None:
    """Pop the newest choice point: (cells, state, plan length, node count, resume tuple)."""
    if not choices:
        return None
    task, parent, rest, state, plan_len, node_len, index, pending, marks = choices.pop()
    return None, state, plan_len, node_len, (task, parent, rest, index, pending, marks)


def _out_of_time(time_limit: float | None, expansions: int, started: float) -> BudgetExceeded:
    assert time_limit is not None  # a deadline is set only from a time_limit
    return BudgetExceeded("time_limit", time_limit, expansions, time.perf_counter() - started)


def _check_arity(
    domain: Domain, what: str, name: str, fn: Any, state: Any, task: Task, parent: Any
) -> None:
    """Raise a DomainError naming ``task`` when ``fn`` cannot take its arguments at all.

    Called only after ``fn`` raised a TypeError, which may come from inside its body
    instead: then this returns and the caller re-raises the original error.
    """
    try:
        inspect.signature(fn).bind(state, *task[1:])
    except TypeError as err:
        origin = "the initial task list" if parent is None else (
            f"method {parent[1]!r} for {parent[0]!r}")
        raise DomainError(
            f"domain {domain.name!r}: {what} {name!r} cannot take the {len(task) - 1} "
            f"argument{'s' if len(task) != 2 else ''} of {task!r} (from {origin}): {err}"
        ) from None
    except ValueError:
        return  # no signature to inspect (a builtin): keep the original error


def _undeclared(domain: Domain, task: Task, parent: Any) -> DomainError:
    origin = "the initial task list"
    if parent is not None:
        origin = f"method {parent[1]!r} for {parent[0]!r}"
    return DomainError(
        f"domain {domain.name!r}: task {task[0]!r} (in {task!r}, from {origin}) is neither an "
        f"action nor a compound task with methods"
    )


def _build_tree(nodes: list[Node]) -> list[TreeNode]:
    roots: list[TreeNode] = []
    made: dict[int, TreeNode] = {}
    for node in nodes:
        task, method, parent = node[0], node[1], node[2]
        tree_node = TreeNode(task, method)
        made[id(node)] = tree_node
        if parent is None:
            roots.append(tree_node)
        else:
            made[id(parent)].children.append(tree_node)
    return roots
