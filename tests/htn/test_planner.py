"""The offline planner: decomposition order, backtracking, budgets, big plans, the tree."""

from __future__ import annotations

import sys

import pytest

import rhtn
from gridworld import make_domain, parse
from rhtn.htn.planner import from_cells, seek_first_action, to_cells


def counter_domain() -> rhtn.Domain:
    d = rhtn.Domain("counter")

    @d.action
    def inc(state: int) -> int:
        return state + 1

    @d.method("count_to")
    def more(state: int, goal: int):
        return [("inc",), ("count_to", goal)] if state < goal else None

    @d.method("count_to")
    def done(state: int, goal: int):
        return [] if state == goal else None

    return d


def test_navigate_distant_then_close_reach_the_goal_vertically_first():
    state = parse(
        """
        A...
        ....
        ...G
        """
    )
    plan = rhtn.find_plan(make_domain(), state, [("reach", 0, state.grid.goal)])
    assert plan == [("down", 0), ("down", 0), ("right", 0), ("right", 0), ("right", 0)]


def test_navigate_distant_does_not_apply_next_to_the_goal_and_close_does():
    state = parse("AG..")
    d = make_domain()
    distant, close = d.methods_for("reach")
    assert distant.fn(state, 0, (1, 0)) is None
    assert close.fn(state, 0, (1, 0)) == [("right", 0)]
    assert close.fn(state, 0, (3, 0)) is None


def test_empty_task_list_is_trivially_solved_with_an_empty_plan():
    assert rhtn.find_plan(counter_domain(), 0, []) == []


def test_unsolvable_problem_returns_none():
    assert rhtn.find_plan(counter_domain(), 5, [("count_to", 3)]) is None


def test_second_method_succeeds_after_first_methods_subtree_fails_after_an_action():
    d = rhtn.Domain("backtrack")
    d.add_action(lambda s: s + "a", name="a")
    d.add_action(lambda s: s + "b", name="b")
    d.add_action(lambda s: s + "c" if s.endswith("b") else None, name="needs_b")
    d.add_method("top", lambda s: [("a",), ("needs_b",)], name="via_a")
    d.add_method("top", lambda s: [("b",), ("needs_b",)], name="via_b")
    assert rhtn.find_plan(d, "", [("top",)]) == [("b",), ("needs_b",)]


def test_backtracking_reaches_into_an_earlier_task_when_a_later_one_fails():
    d = rhtn.Domain("chrono")
    d.add_action(lambda s, x: (*s, x), name="put")
    d.add_method("pick", lambda s: [("put", 1)], name="one")
    d.add_method("pick", lambda s: [("put", 2)], name="two")
    d.add_method("check", lambda s: [] if s[-1] == 2 else None, name="is_two")
    assert rhtn.find_plan(d, (), [("pick",), ("check",)]) == [("put", 2)]


def test_action_that_leaves_the_state_unchanged_stays_in_the_plan():
    d = counter_domain()
    d.add_action(lambda s: s, name="wait")
    d.add_method("idle", lambda s: [("wait",), ("wait",)])
    assert rhtn.find_plan(d, 0, [("idle",)]) == [("wait",), ("wait",)]


def test_methods_are_evaluated_lazily_one_at_a_time():
    calls = []
    d = rhtn.Domain("lazy")
    d.add_action(lambda s: s, name="noop")
    d.add_method("t", lambda s: calls.append("first") or [("noop",)], name="first")
    d.add_method("t", lambda s: calls.append("second") or [("noop",)], name="second")
    rhtn.find_plan(d, 0, [("t",)])
    assert calls == ["first"]


def test_plan_of_100000_actions_under_the_default_recursion_limit():
    assert sys.getrecursionlimit() <= 10_000
    plan = rhtn.find_plan(counter_domain(), 0, [("count_to", 100_000)])
    assert plan is not None and len(plan) == 100_000


def test_expansion_budget_raises_naming_the_budget_and_the_count():
    with pytest.raises(rhtn.BudgetExceeded) as info:
        rhtn.find_plan(counter_domain(), 0, [("count_to", 1000)], max_expansions=50)
    assert info.value.budget == "max_expansions"
    assert info.value.expansions == 50
    assert "max_expansions=50 ran out after 50 expansions" in str(info.value)


def test_time_budget_raises_naming_the_time_limit():
    with pytest.raises(rhtn.BudgetExceeded) as info:
        rhtn.find_plan(counter_domain(), 0, [("count_to", 10**7)], time_limit=0.01)
    assert info.value.budget == "time_limit"
    assert info.value.expansions > 0
    assert "time_limit=0.01 ran out after" in str(info.value)


def test_decompose_returns_the_tree_of_tasks_and_methods():
    result = rhtn.decompose(counter_domain(), 0, [("count_to", 2)])
    assert result is not None
    (root,) = result.roots
    assert (root.task, root.method) == (("count_to", 2), "more")
    assert [c.task for c in root.children] == [("inc",), ("count_to", 2)]
    inner = root.children[1]
    assert inner.method == "more"
    assert inner.children[1].method == "done" and inner.children[1].children == []
    assert result.plan == [("inc",), ("inc",)]
    assert result.state == 2
    assert "[more]" in result.explain()


def test_tree_drops_the_branches_that_were_backtracked_over():
    d = rhtn.Domain("backtrack")
    d.add_action(lambda s: s + "a", name="a")
    d.add_action(lambda s: s + "c" if s.endswith("b") else None, name="needs_b")
    d.add_action(lambda s: s + "b", name="b")
    d.add_method("top", lambda s: [("a",), ("needs_b",)], name="via_a")
    d.add_method("top", lambda s: [("b",), ("needs_b",)], name="via_b")
    result = rhtn.decompose(d, "", [("top",)])
    assert [(r.task, r.method) for r in result.roots] == [(("top",), "via_b")]
    assert [c.task for c in result.roots[0].children] == [("b",), ("needs_b",)]


def test_seek_first_action_stops_at_the_first_applicable_action():
    found = seek_first_action(counter_domain(), 0, to_cells([("count_to", 3)]))
    assert found.action == ("inc",)
    assert found.projected == 1
    assert from_cells(found.rest) == [("count_to", 3)]


def test_planner_never_copies_the_state_it_is_given():
    state = parse("A..G")
    plan = rhtn.find_plan(make_domain(), state, [("reach", 0, (3, 0))])
    assert plan == [("right", 0)] * 3
    assert state.pos == ((0, 0),)


def test_seek_first_action_reports_tasks_that_decompose_to_nothing():
    found = seek_first_action(counter_domain(), 3, to_cells([("count_to", 3)]))
    assert found.action is None and found.projected == 3 and found.rest is None


# -- methods that yield several decompositions ----------------------------------------


def picking_domain(log: list[str]) -> rhtn.Domain:
    """``pick`` yields one decomposition per item in order; ``check`` wants an even last item.

    The log records every decomposition the generator hands out, and its end.
    """
    d = rhtn.Domain("picking")
    d.add_action(lambda s, x: (*s, x), name="take")

    @d.method("pick")
    def each_item(state: tuple[int, ...], items: tuple[int, ...]):
        for x in items:
            log.append(f"yield {x}")
            yield [("take", x)]
        log.append("exhausted")

    @d.method("pick")
    def fallback(state: tuple[int, ...], items: tuple[int, ...]):
        log.append("fallback")
        return [("take", 0)]

    d.add_method("check", lambda s: [] if s[-1] % 2 == 0 else None, name="last_is_even")
    return d


def test_generator_method_first_decomposition_that_leads_to_a_plan_wins():
    log: list[str] = []
    plan = rhtn.find_plan(picking_domain(log), (), [("pick", (1, 3, 4, 6)), ("check",)])
    assert plan == [("take", 4)]


def test_generator_method_is_not_advanced_past_the_decomposition_that_succeeds():
    log: list[str] = []
    rhtn.find_plan(picking_domain(log), (), [("pick", (1, 3, 4, 6)), ("check",)])
    assert log == ["yield 1", "yield 3", "yield 4"]


def test_generator_method_is_exhausted_before_the_tasks_next_method():
    log: list[str] = []
    plan = rhtn.find_plan(picking_domain(log), (), [("pick", (1, 3)), ("check",)])
    assert plan == [("take", 0)]
    assert log == ["yield 1", "yield 3", "exhausted", "fallback"]


def test_generator_that_yields_nothing_does_not_apply():
    log: list[str] = []
    assert rhtn.find_plan(picking_domain(log), (), [("pick", ()), ("check",)]) == [("take", 0)]
    assert log == ["exhausted", "fallback"]


def test_generator_choice_points_backtrack_chronologically_newest_first():
    # Two picks: the second pick's alternatives are all tried before the first pick's next.
    log: list[str] = []
    d = picking_domain(log)
    d.add_method("sum_is", lambda s, n: [] if sum(s) == n else None, name="sum_matches")
    plan = rhtn.find_plan(d, (), [("pick", (1, 2)), ("pick", (10, 20)), ("sum_is", 22)])
    assert plan == [("take", 2), ("take", 20)]
    assert log == [
        "yield 1", "yield 10", "yield 20", "exhausted", "fallback",
        "yield 2", "yield 10", "yield 20",
    ]


def test_any_iterator_of_task_lists_is_a_method_result():
    d = rhtn.Domain("iter")
    d.add_action(lambda s, x: s + x, name="add")
    d.add_method("reach", lambda s, n: iter([[("add", 1)], [("add", 2)]]), name="one_or_two")
    d.add_method("is", lambda s, n: [] if s == n else None, name="equals")
    assert rhtn.find_plan(d, 0, [("reach", 2), ("is", 2)]) == [("add", 2)]


def test_decompose_records_the_decomposition_the_generator_yielded_last():
    log: list[str] = []
    result = rhtn.decompose(picking_domain(log), (), [("pick", (1, 3, 4)), ("check",)])
    assert result is not None
    assert [(r.task, r.method) for r in result.roots] == [
        (("pick", (1, 3, 4)), "each_item"), (("check",), "last_is_even")
    ]
    assert [c.task for c in result.roots[0].children] == [("take", 4)]


def test_seek_first_action_pulls_only_the_first_decomposition():
    log: list[str] = []
    found = seek_first_action(picking_domain(log), (), to_cells([("pick", (1, 3, 4))]))
    assert found.action == ("take", 1)
    assert log == ["yield 1"]


def test_seek_first_action_backtracks_into_the_generator_when_an_action_fails():
    d = rhtn.Domain("online")
    d.add_action(lambda s, x: s + x if x > 1 else None, name="big_step")

    def steps(state: int):
        yield [("big_step", 1)]
        yield [("big_step", 5)]
        raise AssertionError("pulled past the decomposition that applies")

    d.add_method("move", steps)
    found = seek_first_action(d, 0, to_cells([("move",)]))
    assert found.action == ("big_step", 5) and found.projected == 5


def test_agent_acts_on_a_generator_methods_decomposition():
    log: list[str] = []
    agent = rhtn.Agent(picking_domain(log), rhtn.Compliant(), name=0,
                       tasks=[("pick", (2, 4))])
    decision = agent.decide(())
    assert decision.action == ("take", 2)


def test_generator_yielding_a_non_list_names_the_method():
    d = rhtn.Domain("bad")
    d.add_action(lambda s: s, name="noop")
    d.add_method("t", lambda s: iter([("noop",)]), name="yields_a_task")
    with pytest.raises(rhtn.DomainError, match="'yields_a_task' of 't' yielded"):
        rhtn.find_plan(d, 0, [("t",)])


def test_method_returning_a_tuple_is_still_refused():
    d = rhtn.Domain("bad")
    d.add_action(lambda s: s, name="noop")
    d.add_method("t", lambda s: (("noop",),), name="tuple_result")
    with pytest.raises(rhtn.DomainError, match="a method returns a list of tasks"):
        rhtn.find_plan(d, 0, [("t",)])


def test_generator_alternatives_count_against_the_expansion_budget():
    d = rhtn.Domain("budget")
    d.add_action(lambda s: None, name="never")
    d.add_method("t", lambda s: ([("never",)] for _ in range(10**9)), name="endless")
    with pytest.raises(rhtn.BudgetExceeded) as info:
        rhtn.find_plan(d, 0, [("t",)], max_expansions=100)
    assert info.value.budget == "max_expansions"


def test_seek_first_action_backtracks_past_an_action_accept_refuses():
    # Two ways to reach 2 from 0: "up" twice or "jump"; refusing "up" leaves the jump.
    d = rhtn.Domain("hops")
    d.add_action(lambda s: s + 1, name="up")
    d.add_action(lambda s: s + 2, name="jump")
    d.add_method("reach", lambda s, g: [("up",), ("up",)] if s < g else None, name="walk")
    d.add_method("reach", lambda s, g: [("jump",)] if s < g else None, name="leap")
    asked = []

    def accept(action, projected, rest):
        asked.append((action, projected, from_cells(rest)))
        return action != ("up",)

    found = seek_first_action(d, 0, to_cells([("reach", 2)]), accept=accept)
    assert found is not None and found.action == ("jump",) and found.projected == 2
    assert asked == [(("up",), 1, [("up",)]), (("jump",), 2, [])]
    assert seek_first_action(d, 0, to_cells([("reach", 2)]), accept=lambda *a: False) is None


# -- revisit pruning ------------------------------------------------------------------


def collecting_domain(calls: list[frozenset[int]], remember: bool) -> rhtn.Domain:
    """``collect`` puts 1 and 2 in any order (or stops); ``finish`` never applies.

    Both orders end in the state {1, 2} before the same ``finish`` cell.
    """
    d = rhtn.Domain("collect")
    d.add_action(lambda s, x: s | {x}, name="put")
    d.add_method("collect", lambda s: [], name="done")

    def more(state: frozenset[int]):
        for x in (1, 2):
            if x not in state:
                yield [("put", x), ("collect",)]

    d.add_method("collect", more, name="more")
    d.add_method("finish", lambda s: calls.append(s), name="never")
    d.revisit_tasks = frozenset({"collect", "finish"})
    d.remember_visits = remember
    return d


def test_without_remembering_every_order_reaches_the_same_dead_end_again():
    calls: list[frozenset[int]] = []
    assert rhtn.find_plan(collecting_domain(calls, False), frozenset(),
                          [("collect",), ("finish",)]) is None
    assert calls == [frozenset(), {1}, {1, 2}, {2}, {1, 2}]


def test_remembered_visits_skip_a_cell_already_searched_in_an_equal_state():
    calls: list[frozenset[int]] = []
    assert rhtn.find_plan(collecting_domain(calls, True), frozenset(),
                          [("collect",), ("finish",)]) is None
    assert calls == [frozenset(), {1}, {1, 2}, {2}]


def test_a_task_met_again_on_its_own_branch_in_an_equal_state_is_pruned():
    # ``loop`` may wait (changing nothing) and try again: without pruning, for ever.
    d = rhtn.Domain("loop")
    d.add_action(lambda s: s, name="wait")
    d.add_action(lambda s: None, name="never")
    d.add_method("loop", lambda s: [("wait",), ("loop",)], name="again")
    d.add_method("loop", lambda s: [("never",)], name="give_up")
    d.revisit_tasks = frozenset({"loop"})
    assert rhtn.find_plan(d, 0, [("loop",)]) is None


def test_explain_writes_a_tree_deeper_than_the_recursion_limit():
    depth = sys.getrecursionlimit() + 500
    d = rhtn.Domain("deep")
    d.add_action(lambda s: s + 1, name="inc")
    d.add_method("count", lambda s: [("inc",), ("count",)] if s < depth else [], name="step")
    result = rhtn.decompose(d, 0, [("count",)])
    assert result is not None
    lines = result.explain().splitlines()
    assert len(lines) == 2 * depth + 1
    assert lines[0] == "('count',)  [step]" and lines[1] == "  ('inc',)"
    assert lines[-1] == "  " * depth + "('count',)  [step]"
