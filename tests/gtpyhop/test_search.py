"""rhtn.gtpyhop's own search loop: the compiled domain's plans, budgets and errors, faster.

``find_plan`` plans with :mod:`rhtn.gtpyhop.search`; the reference is rhtn's general loop
on the compiled domain (:func:`rhtn.htn.planner.find_plan`), which GTPyhop 2.0.2's plans
are checked against in ``test_examples.py``. Every action is given a copy of the state
(GTPyhop's contract), so a state anyone saw, kept or will backtrack to never changes.
"""

from __future__ import annotations

import contextlib
import io
import random
from typing import Any

import pytest

import rhtn.gtpyhop as gtpyhop
from block_towers import random_towers
from reference_gtpyhop import recursive_planning
from rhtn.errors import BudgetExceeded, DomainError
from rhtn.gtpyhop import search
from rhtn.gtpyhop.adapter import to_tasks
from rhtn.gtpyhop.states import State
from rhtn.htn.planner import find_plan as general_find_plan


def _general(domain: gtpyhop.Domain, state: Any, todo: list[Any], **budget: Any) -> Any:
    return general_find_plan(domain.compiled(), state, to_tasks(todo, "test"), **budget)


def move(s, who, to):
    if s.loc[who] != to:
        s.loc[who] = to
        return s
    return False


# -- every action is given a copy ------------------------------------------------------


def test_an_action_gets_a_copy_of_any_state_that_a_method_or_action_kept(domain):
    seen: list[State] = []

    def step(s, who, to):
        seen.append(s)  # keeps every state it is given: each must stay as it was
        s.loc[who] = to
        return s

    def m_walk(s, who, *path):
        return [("step", who, cell) for cell in path]

    domain.declare_actions(step)
    domain.declare_task_methods("walk", m_walk)
    start = State("s", loc={"a": 0})
    plan = gtpyhop.find_plan(start, [("walk", "a", 1, 2, 3)], domain=domain)
    assert plan == [("step", "a", 1), ("step", "a", 2), ("step", "a", 3)]
    assert [s.loc["a"] for s in seen] == [1, 2, 3]  # three distinct states
    assert len({id(s) for s in seen}) == 3
    assert start.loc == {"a": 0}


def test_a_state_a_choice_point_keeps_is_copied_so_backtracking_sees_it_unchanged(domain):
    def put(s, what):
        s.items[what] = True
        return s

    def check_two(s):
        return [] if len([k for k, v in s.items.items() if v]) == 2 else False

    domain.declare_actions(put)
    domain.declare_task_methods("fill", lambda s: [("put", "x"), ("put", "y"), ("check3",)],
                                lambda s: [("put", "z"), ("check2",)])
    domain.declare_task_methods("check3", lambda s: False)  # backtrack
    domain.declare_task_methods("check2", check_two)
    state = State("s", items={"w": True})
    assert gtpyhop.find_plan(state, [("fill",)], domain=domain) == [("put", "z")]
    assert state.items == {"w": True}


# -- the same plans, budgets and errors as the compiled domain ---------------------------


@pytest.mark.parametrize("example,pose", [
    ("blocks_htn", lambda goal: [("achieve", goal)]),
    ("blocks_hgn", lambda goal: [goal]),
    ("blocks_gtn", lambda goal: [goal]),
])
@pytest.mark.parametrize("verify", [True, False])
def test_blocks_examples_plan_as_the_compiled_domain_does(example, pose, verify):
    pytest.importorskip("gtpyhop")
    with contextlib.redirect_stdout(io.StringIO()):
        domain = gtpyhop.import_unchanged(f"gtpyhop.examples.{example}").the_domain
    gtpyhop.set_verify_goals(verify)
    for seed in range(6):
        rng = random.Random(seed)
        blocks = list(range(1, 5 + 3 * seed))
        pos = random_towers(blocks, rng)
        state = State("s", pos=pos, clear={b: b not in pos.values() for b in blocks},
                      holding={"hand": False})
        goal = gtpyhop.Multigoal("g", pos=random_towers(blocks, rng))
        expected = _general(domain, state, pose(goal))
        assert gtpyhop.find_plan(state, pose(goal), domain=domain) == expected, seed
        assert state.pos == pos  # the caller's state is never changed


def _looping_domain(domain: gtpyhop.Domain) -> None:
    # A unigoal that holds is followed by backtracking into it: the compiled domain
    # tries its methods again (each an expansion), and so must the search.
    domain.declare_actions(move)
    domain.declare_unigoal_methods("loc", lambda s, who, to: [("move", who, to)],
                                   lambda s, who, to: False)
    domain.declare_task_methods("tour", lambda s: [("loc", "a", 1), ("loc", "a", 1),
                                                   ("loc", "a", 2), ("never",)])
    domain.declare_task_methods("never", lambda s: False)


def test_the_expansion_budget_runs_out_exactly_where_the_compiled_domains_does(domain):
    _looping_domain(domain)
    state = State("s", loc={"a": 0})
    outcomes = []
    for limit in range(1, 25):
        def run(planner: Any, limit: int = limit) -> Any:
            try:
                return planner(limit)
            except BudgetExceeded:
                return "budget"
        ours = run(lambda n: gtpyhop.find_plan(state, [("tour",)], domain=domain,
                                               max_expansions=n))
        theirs = run(lambda n: _general(domain, state, [("tour",)], max_expansions=n))
        assert ours == (False if theirs is None else theirs), limit
        outcomes.append(ours)
    assert "budget" in outcomes and False in outcomes


@pytest.mark.parametrize("result,match", [
    ([("move", "a", 1), []], "not an action, task, unigoal or multigoal"),
    ([(3, "a")], "not a task"),
    ([("nowhere",)], "neither an action nor a compound task"),
])
def test_a_malformed_method_result_raises_the_compiled_domains_error(domain, result, match):
    domain.declare_actions(move)
    domain.declare_task_methods("go", lambda s: result)
    with pytest.raises(DomainError, match=match):
        gtpyhop.find_plan(State("s", loc={"a": 0}), [("go",)], domain=domain)


def test_a_method_result_with_lists_is_normalised_and_planned(domain):
    domain.declare_actions(move)
    domain.declare_task_methods("go", lambda s: [["move", "a", 1], ("move", "a", 2)])
    state = State("s", loc={"a": 0})
    tables = search.Tables(domain, True)
    assert search.plan(tables, state, [("go",)]) == [("move", "a", 1), ("move", "a", 2)]


def test_the_benchmarks_grid_walks_plan_as_gtpyhop_2_0_2_and_rhtns_own_api(monkeypatch):
    gtpyhop_202 = pytest.importorskip("gtpyhop")
    import importlib
    from pathlib import Path

    import rhtn

    monkeypatch.setenv("GTPYHOP_QUIET", "true")
    monkeypatch.syspath_prepend(str(Path(__file__).parents[2] / "benchmarks"))
    with contextlib.redirect_stdout(io.StringIO()):
        bench = importlib.import_module("bench_gtpyhop")
        theirs = importlib.import_module("gtpyhop_gridwalk")
        ours = gtpyhop.import_unchanged("gtpyhop_gridwalk")
    native = bench.native_walk_domain()
    with recursive_planning(theirs.the_domain):
        for agents, steps in bench.WALKS:
            for seed in range(2):
                starts, goals = bench.walk_problem(agents, steps, seed)
                todo = [("walk", i, goal) for i, goal in enumerate(goals)]
                expected = gtpyhop_202.find_plan(
                    gtpyhop_202.State("w", loc=dict(enumerate(starts))), todo)
                assert len(expected) == agents * steps
                state = State("w", loc=dict(enumerate(starts)))
                assert gtpyhop.find_plan(state, todo, domain=ours.the_domain) == expected
                assert rhtn.find_plan(native, tuple(starts), todo) == expected
                assert state.loc == dict(enumerate(starts))


def test_a_goal_on_a_missing_variable_fails_as_in_the_compiled_domain(domain):
    from rhtn.errors import RhtnError

    domain.declare_unigoal_methods("loc", lambda s, who, to: [])
    domain.declare_unigoal_methods("cash", lambda s, who, amount: [])
    state = State("s", loc={"a": 0})  # no cash variable
    for limit in (1, 2, None):
        with pytest.raises((RhtnError, BudgetExceeded)) as ours:
            gtpyhop.find_plan(state, [("loc", "a", 0), ("cash", "a", 5)], domain=domain,
                              max_expansions=limit)
        with pytest.raises((RhtnError, BudgetExceeded)) as theirs:
            _general(domain, state, [("loc", "a", 0), ("cash", "a", 5)], max_expansions=limit)
        assert type(ours.value) is type(theirs.value), limit
        assert isinstance(ours.value, BudgetExceeded) == (limit == 1)
        if limit != 1:
            assert "'cash', which does not exist" in str(ours.value)
            assert str(ours.value) == str(theirs.value)


def test_a_goal_method_recursing_through_a_list_item_is_verified_as_in_the_compiled_domain(
    domain,
):
    def inc(s):
        s.count["n"] += 1
        return s

    domain.declare_actions(inc)
    # The recursion written as a list: normalised to ('count', key, n), the goal itself,
    # so no verification follows it (the same expansions as the compiled domain's).
    domain.declare_unigoal_methods("count", lambda s, key, n: [("inc",), ["count", key, n]])
    state = State("s", count={"n": 0})
    for limit in range(1, 20):
        try:
            ours: Any = gtpyhop.find_plan(state, [("count", "n", 4)], domain=domain,
                                          max_expansions=limit)
        except BudgetExceeded:
            ours = "budget"
        try:
            theirs: Any = _general(domain, state, [("count", "n", 4)], max_expansions=limit)
        except BudgetExceeded:
            theirs = "budget"
        assert ours == theirs, limit
    assert ours == [("inc",)] * 4


def test_a_state_a_method_kept_never_changes_though_no_choice_point_holds_it(domain):
    # One method per task: no choice point ever holds a state, so only the copy given to
    # every action keeps what the method kept (a visited list, as loop checks keep) intact.
    kept: list[tuple[State, dict[str, Any]]] = []

    def m_walk(s, who, *path):
        kept.append((s, s.loc))
        if not path:
            return []
        return [("move", who, path[0]), ("walk", who, *path[1:])]

    domain.declare_actions(move)
    domain.declare_task_methods("walk", m_walk)
    plan = gtpyhop.find_plan(State("s", loc={"a": 0}), [("walk", "a", 1, 2, 3)], domain=domain)
    assert plan == [("move", "a", 1), ("move", "a", 2), ("move", "a", 3)]
    assert [s.loc["a"] for s, _ in kept] == [0, 1, 2, 3]
    assert [loc["a"] for _, loc in kept] == [0, 1, 2, 3]
    assert all(loc is s.loc for s, loc in kept)


def test_find_plan_sees_every_change_to_the_declarations_since_the_last_plan(domain):
    def jump(s, who, to):
        s.loc[who] = ("jumped", to)
        return s

    domain.declare_actions(move)
    domain.declare_task_methods("go", lambda s, who, to: [("move", who, to)])
    state, todo = State("s", loc={"a": 0}), [("go", "a", 1)]
    assert gtpyhop.find_plan(state, todo, domain=domain) == [("move", "a", 1)]
    domain.declare_task_methods("go", lambda s, who, to: False)  # appended: tried second
    assert gtpyhop.find_plan(state, todo, domain=domain) == [("move", "a", 1)]
    domain._task_method_dict["go"].reverse()  # edited in place, as GTPyhop code may
    assert gtpyhop.find_plan(state, todo, domain=domain) == [("move", "a", 1)]
    domain._task_method_dict["go"][:] = [lambda s, who, to: [("jump", who, to)]]
    domain._action_dict["jump"] = jump  # a new action, put straight into the dict
    assert gtpyhop.find_plan(state, todo, domain=domain) == [("jump", "a", 1)]
    del domain._action_dict["jump"]
    with pytest.raises(DomainError, match="'jump'.* is neither an action nor"):
        gtpyhop.find_plan(state, todo, domain=domain)
