"""Generic plan-based repair: backtrack into the agent's own decomposition (Table 1, row 3).

The paper's repairs are written per domain. This one needs no domain code, so any HTN
domain (an HDDL one in particular) gets an Adaptive agent for free:

- **repairTaskListEffect** (Algorithm 1, line 31), on a projected D-discrepancy: the
  offending action is treated as *not applicable at this decision*, and the search
  backtracks into the decomposition that produced it: the next method, or the next
  binding of a method that yields several, whose first ``n`` actions are all safe
  (``n`` is the agent's lookahead). That alternative's task list is the repaired list.
  None left: the agent abandons its task.
- **repairTaskListState** (line 28), on an immediate D-discrepancy (the world changed
  under the agent): if the directive names a recovery task for the violated binding, the
  task is put in front of the task list and planned like any other; otherwise the agent
  abandons the task it is on.

An action is *safe* when the state it leads to violates nothing that the state before it
did not already violate: a recovery may pass through the very violation it leaves, but
never cause a new one.

>>> from rhtn.htn import Domain
>>> d = Domain("road")                         # a state is (position, flooded cells)
>>> d.add_action(lambda s, to: (to, s[1]), name="drive")
>>> d.add_method("go", lambda s, g: [("drive", 3), ("drive", g)], name="via-3")
>>> d.add_method("go", lambda s, g: [("drive", 2), ("drive", g)], name="via-2")
>>> @d.directive("dry", description="never drive into a flooded town")
... def flooded(s, agent):
...     return s[0] in s[1] and s[0]
>>> _ = install_plan_repair(d)
>>> from rhtn.rebel.agent import Agent
>>> decision = Agent(d, tasks=[("go", 4)]).decide((0, frozenset({3})))
>>> decision.action, decision.events[0].note
(('drive', 2), 'the 2nd alternative tried, go(4) by via-2')
"""

from __future__ import annotations

from collections.abc import Callable, Hashable, Iterable, Mapping
from dataclasses import dataclass
from typing import Any

from rhtn.htn.domain import Domain
from rhtn.htn.planner import FirstAction, from_cells, seek_first_action, to_cells
from rhtn.htn.tasks import Task, TaskFormatter
from rhtn.rebel.directives import Directive, Discrepancy
from rhtn.rebel.repairs import Abandon, Repair, Response

RecoverFn = Callable[[Any], "Task | None"]
"""``recover(binding) -> task | None``: the recovery task for one violated binding."""

SAFE = "safe"
"""The verdict on an alternative whose first actions break no directive."""

_SEARCH_SERIAL = -(2**62)
"""Stamps the nodes of repair searches apart from every decision's own (see the planner)."""


@dataclass(frozen=True, slots=True)
class Tried:
    """One alternative the repair examined: its first action and the verdict on it.

    ``verdict`` is :data:`SAFE` or the name of the directive it would break; ``depth`` is
    how many actions ahead it breaks it (1: the action itself).
    """

    action: Task
    verdict: str
    depth: int = 1

    def __iter__(self) -> Any:
        # An (action, verdict) pair, the shape Repair.alternatives documents.
        return iter((self.action, self.verdict))


def bindings(witness: Any) -> frozenset[Hashable]:
    """The violated bindings a directive's witness stands for.

    A witness with a ``bindings`` attribute (an HDDL directive's, say) stands for each of
    them; any other truthy witness stands for itself; a falsy one for nothing.
    """
    if not witness:
        return frozenset()
    many = getattr(witness, "bindings", None)
    if many is not None:
        return frozenset(many)
    try:
        hash(witness)
    except TypeError:
        return frozenset({repr(witness)})
    return frozenset({witness})


def violations(directives: Iterable[Directive], state: Any, agent: Any) -> dict[str, frozenset]:
    """Every directive violated in ``state`` for ``agent``: its name -> violated bindings."""
    out: dict[str, frozenset] = {}
    for directive in directives:
        found = bindings(directive.predicate(state, agent))
        if found:
            out[directive.name] = found
    return out


def caused(before: Mapping[str, frozenset], after: Mapping[str, frozenset]) -> str | None:
    """The first directive violated in ``after`` by a binding ``before`` did not violate."""
    for name, found in after.items():
        if not found <= before.get(name, frozenset()):
            return name
    return None


class PlanRepair:
    """The generic repair procedures of one domain (see the module docstring).

    Args:
        domain: the domain whose directives are checked and whose methods are searched.
        recover: directive name -> ``recover(binding) -> task | None``, the recovery
            task for a binding of that directive violated in the current state. A
            directive with no entry has no recovery: its immediate D-discrepancy abandons.
        max_expansions: a planning budget for each repair search, or None.

    A recovery under way is remembered per agent and violated binding, so the decisions
    that follow carry it out instead of inserting it again; it is forgotten at the first
    repair that finds the binding no longer violated.
    """

    def __init__(
        self,
        domain: Domain,
        recover: Mapping[str, RecoverFn] | None = None,
        *,
        max_expansions: int | None = None,
    ) -> None:
        self.domain = domain
        self.recover = dict(recover or {})
        self.max_expansions = max_expansions
        self._recovering: dict[Any, dict[tuple[str, Hashable], Task]] = {}

    def __repr__(self) -> str:
        return f"PlanRepair({self.domain.name!r}, recover={sorted(self.recover)})"

    # -- Algorithm 1, line 31 ----------------------------------------------------------

    def repair_effect(self, discrepancy: Discrepancy, state: Any, tasks: list[Task]) -> Response:
        """repairTaskListEffect: the next decomposition whose first actions are all safe."""
        before = violations(self.domain.directives, state, discrepancy.agent)
        self._forget_ended(discrepancy.agent, before)
        note = ""
        if discrepancy.depth == 1 and bindings(discrepancy.witness) <= before.get(
            discrepancy.directive.name, frozenset()
        ):
            # The world broke it before this step (a recovery under way, say): the step
            # itself breaks nothing new, so the search keeps it.
            note = "the step breaks nothing that was not broken before it"
        return self._backtrack(discrepancy, state, _pending(discrepancy, tasks), before, note)

    # -- Algorithm 1, line 28 ----------------------------------------------------------

    def repair_state(self, discrepancy: Discrepancy, state: Any, tasks: list[Task]) -> Response:
        """repairTaskListState: plan the directive's recovery task first, or abandon."""
        agent = discrepancy.agent
        before = violations(self.domain.directives, state, agent)
        self._forget_ended(agent, before)
        under_way = self._recovering.setdefault(agent, {})
        pending = _pending(discrepancy, tasks)
        fmt = self.domain.format_task
        for name, found in before.items():
            recover = self.recover.get(name)
            for binding in sorted(found, key=repr):
                if (name, binding) in under_way:
                    continue
                task = recover(binding) if recover is not None else None
                if task is None:
                    return Abandon(
                        f"{name} names no recovery task, so it abandons the task it is on"
                    )
                under_way[(name, binding)] = task
                pending = to_cells([task], rest=pending)
                note = f"recovering with {fmt(task)}"
                return self._backtrack(discrepancy, state, pending, before, note)
        # Every violation here already has its recovery under way: carry on, safely.
        recoveries = ", ".join(fmt(t) for t in under_way.values())
        return self._backtrack(discrepancy, state, pending, before,
                               f"recovering with {recoveries}")

    # -- the search --------------------------------------------------------------------

    def safe_first_action(
        self, state: Any, cells: Any, agent: Any, lookahead: int = 1,
        before: Mapping[str, frozenset] | None = None,
    ) -> tuple[FirstAction | None, list[Tried]]:
        """Search ``cells`` for the first action whose next ``lookahead`` actions are safe.

        Returns the :class:`~rhtn.htn.planner.FirstAction` found (None when every
        decomposition starts unsafely or not at all) and every alternative examined, in
        order. The actions after the first are the ones the agent would take with no
        repair: the first decomposition of what follows (paper Table 1, ``pi'_n``).
        """
        directives = self.domain.directives
        if before is None:
            before = violations(directives, state, agent)
        tried: list[Tried] = []

        def accept(action: Task, projected: Any, rest: Any) -> bool:
            verdict, depth = self._verdict(projected, rest, agent, lookahead, before)
            tried.append(Tried(action, verdict, depth))
            return verdict == SAFE

        found = seek_first_action(self.domain, state, cells, serial=_SEARCH_SERIAL,
                                  max_expansions=self.max_expansions, accept=accept)
        return found, tried

    def _verdict(
        self, projected: Any, rest: Any, agent: Any, lookahead: int,
        before: Mapping[str, frozenset],
    ) -> tuple[str, int]:
        """SAFE, or the directive broken within ``lookahead`` actions and at which depth."""
        directives = self.domain.directives
        after = violations(directives, projected, agent)
        broken = caused(before, after)
        depth = 1
        while broken is None and depth < lookahead and rest is not None:
            ahead = seek_first_action(self.domain, projected, rest, serial=_SEARCH_SERIAL,
                                      max_expansions=self.max_expansions)
            if ahead is None or ahead.action is None:
                break
            depth += 1
            before, after = after, violations(directives, ahead.projected, agent)
            broken = caused(before, after)
            projected, rest = ahead.projected, ahead.rest
        return (SAFE, depth) if broken is None else (broken, depth)

    def _backtrack(
        self, discrepancy: Discrepancy, state: Any, pending: Any,
        before: Mapping[str, frozenset], note: str,
    ) -> Response:
        found, tried = self.safe_first_action(state, pending, discrepancy.agent,
                                              discrepancy.lookahead, before)
        alternatives = tuple(tuple(t) for t in tried)
        if found is None:
            refused = sum(1 for t in tried if t.verdict != SAFE)
            if refused == 1:
                why = "no alternative: the only decomposition breaks a directive"
            elif refused:
                why = f"no alternative: all {refused} decompositions break a directive"
            else:
                why = "no applicable decomposition is left"
            return Abandon(f"{note}; {why}" if note else why, alternatives=alternatives)
        if found.action is None:  # the tasks need no action at all any more
            return Repair((), alternatives=alternatives, note=note)
        if len(tried) == 1 and note:
            where = ""  # the first decomposition is safe: the note says it all
        else:
            where = f"the {_ordinal(len(tried))} alternative tried"
            via = _via(found.node, self.domain.format_task)
            if via:
                where += f", {via}"
        if note and where:
            note = f"{note}; {where}"
        return Repair(
            (found.action, *from_cells(found.rest)),
            replacement=found.action,
            alternatives=alternatives,
            note=note or where,
        )

    def _forget_ended(self, agent: Any, now: Mapping[str, frozenset]) -> None:
        """Drop the recoveries of ``agent`` whose binding is no longer violated."""
        under_way = self._recovering.get(agent)
        if under_way:
            for key in [k for k in under_way if k[1] not in now.get(k[0], frozenset())]:
                del under_way[key]


def install_plan_repair(
    domain: Domain,
    recover: Mapping[str, RecoverFn] | None = None,
    *,
    max_expansions: int | None = None,
) -> PlanRepair:
    """Make a :class:`PlanRepair` the repair procedures of ``domain``, and return it."""
    repair = PlanRepair(domain, recover, max_expansions=max_expansions)
    domain.repair_state(repair.repair_state)
    domain.repair_effect(repair.repair_effect)
    return repair


def _pending(discrepancy: Discrepancy, tasks: list[Task]) -> Any:
    """The undecomposed task list to backtrack into (the decomposed one, if none given)."""
    if discrepancy.pending is not None:
        return discrepancy.pending
    return to_cells(tasks)


def _via(node: Any, fmt: TaskFormatter) -> str:
    """``"go(4) by via-2"``: the methods of the search that led to the alternative."""
    steps = []
    parent = node[2] if node is not None else None
    while parent is not None and parent[3] == _SEARCH_SERIAL:
        steps.append(f"{fmt(parent[0])} by {parent[1]}")
        parent = parent[2]
    return ", ".join(reversed(steps))


def _ordinal(n: int) -> str:
    suffix = "th" if 10 <= n % 100 <= 20 else {1: "st", 2: "nd", 3: "rd"}.get(n % 10, "th")
    return f"{n}{suffix}"
