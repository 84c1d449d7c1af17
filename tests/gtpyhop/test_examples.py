"""GTPyhop's own example domains (gtpyhop-examples 2.0.2), run unchanged through rhtn.gtpyhop.

Each example module is imported twice: once as it is, planning with GTPyhop 2.0.2
itself (its recursive strategy, the reference), once with its ``import gtpyhop``
resolving to rhtn.gtpyhop (:func:`rhtn.gtpyhop.import_unchanged`). Its ``main`` runs
in both; every ``find_plan`` / ``pyhop`` / ``run_lazy_lookahead`` call and every
``check_result`` the example makes is recorded. rhtn must pass every check the example
makes, and plan what GTPyhop 2.0.2 plans, except where GTPyhop 2.0.2 drops an action
that leaves the state unchanged (GTPyhop 1.0 keeps it, and so does rhtn). Those cases
are listed in ``KEPT_UNCHANGING_ACTIONS`` and checked one by one. Seeded random
blocks-world problems and the IPC-2020 translations' own problems are compared the same
way at the end.
"""

from __future__ import annotations

import contextlib
import copy
import importlib
import io
import random
import sys
from dataclasses import dataclass, field
from typing import Any

import pytest

import rhtn.gtpyhop as rg
from block_towers import random_towers
from reference_gtpyhop import import_reference, recursive_planning

gtpyhop = pytest.importorskip("gtpyhop")
gtpyhop_main = importlib.import_module("gtpyhop.main")

EXAMPLES = {
    # example module: the function that runs its problems without pausing
    "simple_htn": "main",
    "simple_hgn": "main",
    "backtracking_htn": "main",
    "blocks_htn": "main",
    "blocks_hgn": "main",
    "blocks_gtn": "main",
    "blocks_goal_splitting": "main",
    "logistics_hgn": "main",
    "simple_htn_acting_error": "main",
    "pyhop_simple_travel_example": "main_legacy",
}

KEPT_UNCHANGING_ACTIONS = {
    # example: {call index: why GTPyhop 2.0.2's plan is shorter}
    #
    # backtracking_htn's ('getv', v) only tests state.flag == v and returns the state
    # unchanged. GTPyhop 2.0.2 drops such an action from the plan and returns
    # [('putv', 0)]; GTPyhop 1.0 keeps it, and so do the example's own expected plans
    # ([('putv', 0), ('getv', 0), ('getv', 0)]), so GTPyhop 2.0.2 fails the example's
    # checks here and rhtn passes them.
    "backtracking_htn": {
        0: "getv(0) twice after putv(0): the state does not change",
        1: "getv(0) twice after putv(0): the state does not change",
        2: "getv(0) twice after putv(0): the state does not change",
        3: "getv(1) twice after putv(1): the state does not change",
    },
}

SEED = 20240607


@dataclass
class Call:
    """One planning or acting call an example made, and what it returned."""

    function: str
    state: Any
    result: Any
    domain: Any = None


@dataclass
class Record:
    """Everything one run of an example did."""

    calls: list[Call] = field(default_factory=list)
    checks: list[tuple[Any, Any]] = field(default_factory=list)
    error: str | None = None


def _recorder(record: Record, name: str, fn: Any, domain_of: Any) -> Any:
    def recording(state: Any, *args: Any, **kwargs: Any) -> Any:
        before = copy.deepcopy(state)
        domain = domain_of()
        result = fn(state, *args, **kwargs)
        record.calls.append(Call(name, before, copy.deepcopy(result), domain))
        return result

    return recording


def _run(module: Any, entry: str, api: Any, domain_of: Any) -> Record:
    """Run ``module.<entry>`` with ``api`` (the gtpyhop module it sees) recording."""
    record = Record()
    patch = pytest.MonkeyPatch()
    try:
        for name in ("find_plan", "pyhop", "run_lazy_lookahead"):
            patch.setattr(api, name, _recorder(record, name, getattr(api, name), domain_of))
        harness = getattr(module, "th", None)
        if harness is not None:
            patch.setattr(harness, "check_result",
                          lambda actual, expected: record.checks.append((actual, expected)))
        random.seed(SEED)
        try:
            with contextlib.redirect_stdout(io.StringIO()):
                fn = getattr(module, entry)
                fn(False) if entry == "main" else fn()
        except Exception as err:  # the example's own failure is part of what is compared
            record.error = type(err).__name__
    finally:
        patch.undo()
    return record


@pytest.fixture(scope="module")
def runs() -> dict[str, tuple[Record, Record]]:
    """Each example run with GTPyhop 2.0.2 (recursive strategy) and with rhtn.gtpyhop."""
    out: dict[str, tuple[Record, Record]] = {}
    strategy = gtpyhop_main._current_seek_plan
    verbose = gtpyhop_main.verbose
    limit = sys.getrecursionlimit()
    rhtn_verbose = rg.get_verbose_level()
    try:
        # GTPyhop's recursive planner needs a deep stack for blocks_hgn's BW-rand-50.
        sys.setrecursionlimit(max(limit, 20_000))
        with contextlib.redirect_stdout(io.StringIO()):
            gtpyhop.set_recursive_planning(True)
        for name, entry in EXAMPLES.items():
            with contextlib.redirect_stdout(io.StringIO()):
                theirs_module = import_reference(f"gtpyhop.examples.{name}")
                ours_module = rg.import_unchanged(f"gtpyhop.examples.{name}")
            theirs = _run(theirs_module, entry, gtpyhop, gtpyhop.get_current_domain)
            ours = _run(ours_module, entry, rg, rg.get_current_domain)
            out[name] = (theirs, ours)
    finally:
        sys.setrecursionlimit(limit)
        gtpyhop_main._current_seek_plan = strategy
        gtpyhop_main.verbose = verbose
        rg.api._settings.verbose = rhtn_verbose
    return out


def _drop_unchanging(plan: list[tuple[Any, ...]], state: Any, domain: Any) -> list[Any]:
    """``plan`` without the actions that leave the state unchanged (GTPyhop 2.0.2's plan)."""
    kept = []
    for action in plan:
        new_state = domain._action_dict[action[0]](rg.copy_state(state), *action[1:])
        if new_state != state:
            kept.append(action)
        state = new_state
    return kept


def _same_state(ours: Any, theirs: Any) -> bool:
    def bindings(s: Any) -> dict[str, Any]:
        return {k: v for k, v in vars(s).items() if k != "__name__"}

    return bindings(ours) == bindings(theirs)


@pytest.mark.parametrize("example", list(EXAMPLES))
def test_example_passes_its_own_checks_under_rhtn(runs, example):
    _, ours = runs[example]
    failed = [(i, actual, expected) for i, (actual, expected) in enumerate(ours.checks)
              if actual != expected]
    assert failed == []


@pytest.mark.parametrize("example", list(EXAMPLES))
def test_example_plans_what_gtpyhop_2_0_2_plans_or_keeps_unchanging_actions(runs, example):
    theirs, ours = runs[example]
    assert ours.error == theirs.error
    assert [c.function for c in ours.calls] == [c.function for c in theirs.calls]
    assert ours.calls, "the example made no planning call: the comparison would be empty"
    kept = KEPT_UNCHANGING_ACTIONS.get(example, {})
    for index, (mine, reference) in enumerate(zip(ours.calls, theirs.calls, strict=True)):
        if mine.function == "run_lazy_lookahead":
            assert _same_state(mine.result, reference.result), index
        elif index in kept:
            assert mine.result != reference.result, f"call {index} is no longer a 1.0 case"
            assert _drop_unchanging(mine.result, mine.state, mine.domain) == reference.result
        else:
            assert mine.result == reference.result, index


def test_gtpyhop_2_0_2_fails_backtracking_htn_checks_only_by_dropping_unchanging_getv(runs):
    theirs, ours = runs["backtracking_htn"]
    assert len(theirs.checks) == len(ours.checks) == 4
    for (their_plan, expected), call in zip(theirs.checks, ours.calls, strict=True):
        assert their_plan != expected
        assert _drop_unchanging(expected, call.state, call.domain) == their_plan


@pytest.mark.parametrize("example", [e for e in EXAMPLES if e not in KEPT_UNCHANGING_ACTIONS])
def test_gtpyhop_2_0_2_passes_the_same_checks(runs, example):
    theirs, ours = runs[example]
    assert len(theirs.checks) == len(ours.checks)
    assert all(actual == expected for actual, expected in theirs.checks)


def test_the_covered_examples_make_many_checks(runs):
    # The seven examples, each checked against its own expected plans.
    required = ["simple_htn", "simple_hgn", "backtracking_htn", "blocks_htn", "blocks_hgn",
                "blocks_gtn", "blocks_goal_splitting"]
    counts = {name: len(runs[name][1].checks) for name in required}
    assert all(count >= 4 for count in counts.values()), counts


def _blocks_problem(api: Any, n: int, seed: int) -> tuple[Any, Any]:
    rng = random.Random(seed)
    blocks = list(range(1, n + 1))
    pos = random_towers(blocks, rng)
    state = api.State("s", pos=pos, clear={b: b not in pos.values() for b in blocks},
                      holding={"hand": False})
    return state, api.Multigoal("g", pos=random_towers(blocks, rng))


@pytest.mark.parametrize("example,pose", [
    ("blocks_htn", lambda goal: [("achieve", goal)]),
    ("blocks_hgn", lambda goal: [goal]),
    ("blocks_gtn", lambda goal: [goal]),
])
def test_random_blocks_problems_plan_as_gtpyhop_2_0_2_plans_them(example, pose):
    theirs = import_reference(f"gtpyhop.examples.{example}").the_domain
    with contextlib.redirect_stdout(io.StringIO()):
        ours = rg.import_unchanged(f"gtpyhop.examples.{example}").the_domain
    with recursive_planning(theirs):
        for seed in range(8):
            n = 6 + 2 * seed
            their_state, their_goal = _blocks_problem(gtpyhop, n, seed)
            our_state, our_goal = _blocks_problem(rg, n, seed)
            expected = gtpyhop.find_plan(their_state, pose(their_goal))
            assert expected, (example, seed)
            assert rg.find_plan(our_state, pose(our_goal), domain=ours) == expected, seed


# gtpyhop-examples' IPC-2020 total-order translations. Blocksworld-GTOHP puts a ('nop',)
# action in many methods; it changes nothing, so GTPyhop 2.0.2 drops it from every plan,
# and GTPyhop 1.0 and rhtn keep it: their plans are GTPyhop 2.0.2's with the nops in
# place, on every problem below. Childsnack's plans have no nop and are identical; they
# depend on the order in which its methods iterate over sets in the state, which is why
# copy_state rebuilds sets exactly as copy.deepcopy does.
IPC_DOMAINS = {"Blocksworld-GTOHP": ("on", 21), "Childsnack": ("served", 15)}


@pytest.mark.parametrize("name", list(IPC_DOMAINS))
def test_ipc_2020_problems_plan_as_gtpyhop_2_0_2_with_unchanging_nops_kept(name):
    attribute, up_to = IPC_DOMAINS[name]
    package = f"gtpyhop.examples.ipc-2020-total-order.{name}"
    with contextlib.redirect_stdout(io.StringIO()):
        theirs = import_reference(package)
        ours = rg.import_unchanged(package)
    compared = 0
    with recursive_planning(theirs.the_domain):
        their_problems, our_problems = theirs.get_problems(), ours.get_problems()
        for problem in sorted(their_problems):
            if int("".join(c for c in problem if c.isdigit())) > up_to:
                continue
            their_state, their_goal, _ = their_problems[problem]
            our_state, our_goal, _ = our_problems[problem]
            their_mg, our_mg = gtpyhop.Multigoal(problem), rg.Multigoal(problem)
            setattr(their_mg, attribute, their_goal)
            setattr(our_mg, attribute, our_goal)
            reference = gtpyhop.find_plan(their_state, [their_mg])
            plan = rg.find_plan(our_state, [our_mg], domain=ours.the_domain)
            assert reference and plan, problem
            assert _drop_unchanging(plan, our_state, ours.the_domain) == reference, problem
            assert [a for a in plan if a != ("nop",)] == reference, problem
            compared += 1
    assert compared >= 9
