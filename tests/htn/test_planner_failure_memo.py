"""The failure memo: a guarded task whose search failed before, never getting past the task,
is not searched again in an equal state while the ancestors that cut it off are again on
the branch; and never where one of them is gone, where the task got past itself (to the
rest of the task list) before failing, or where ``accept`` refused an action.

The domain is Transport's way of driving, written in Python: ``get_to(place)`` drives
straight there from a neighbour, or gets to a place with a road to it first (left
recursion: the search runs backwards from the goal), or is already there.
"""

from __future__ import annotations

from collections.abc import Iterator

from hypothesis import given, settings
from hypothesis import strategies as st

import rhtn
from rhtn.htn.planner import seek_first_action, to_cells

Roads = list[tuple[str, str]]


def roads_domain(roads: Roads, *, memo: bool = True) -> rhtn.Domain:
    """``get_to(goal)`` over one-way ``roads`` (tried in the order given); the state is
    the truck's place. ``top`` tries its methods ``first`` (then ``fail``, which never
    applies), ``second`` and ``third`` in turn; each is set by the test."""
    d = rhtn.Domain("roads")
    d.add_action(lambda s, a, b: b if s == a and (a, b) in roads else None, name="drive")
    d.add_action(lambda s: None, name="fail")
    d.add_action(lambda s: s, name="honk")

    def drive_to(s: str, goal: str) -> list[tuple[str, ...]] | None:
        return [("drive", s, goal)] if (s, goal) in roads else None

    def drive_via(s: str, goal: str) -> Iterator[list[tuple[str, ...]]]:
        for via, to in roads:
            if to == goal:
                yield [("get_to", via), ("drive", via, goal)]

    d.add_method("get_to", drive_to, name="drive_to")
    d.add_method("get_to", drive_via, name="drive_via")
    d.add_method("get_to", lambda s, goal: [] if s == goal else None, name="there")
    d.revisit_tasks = frozenset({"get_to"})
    d.remember_failures = memo
    return d


def with_top(d: rhtn.Domain, *decompositions: list[tuple[str, ...]]) -> rhtn.Domain:
    """``d`` with a task ``top`` whose methods return ``decompositions`` in turn."""
    for n, subtasks in enumerate(decompositions):
        d.add_method("top", lambda s, subtasks=subtasks: list(subtasks), name=f"way{n}")
    return d


# The truck stands at T, the goal is G; G's roads in come from A (tried first) and X.
# Every road into A and the places K1..K4 comes from A, K1..K4 or G, so seen backwards
# from G, everything searched from A is cut off by G, on the branch: without the memo
# the search walks every simple path among A and K1..K4 before it tries X.
#
#     A, K1, K2, K3, K4: a road both ways between every two of them
#     G ----> K1
#     A ----> G <---- X <---- T
RING = ["A", "K1", "K2", "K3", "K4"]
DEAD_END: Roads = [("A", "G")] + [(a, b) for a in RING for b in RING if a != b] + [
    ("G", "K1"), ("T", "X"), ("X", "G")]


def test_a_dead_end_cut_off_by_an_ancestor_is_searched_once():
    remembered = rhtn.decompose(roads_domain(DEAD_END), "T", [("get_to", "G")])
    plain = rhtn.decompose(roads_domain(DEAD_END, memo=False), "T", [("get_to", "G")])
    assert remembered is not None and plain is not None
    assert remembered.plan == plain.plan == [("drive", "T", "X"), ("drive", "X", "G")]
    assert (remembered.expansions, plain.expansions) == (42, 477)


def test_without_the_flag_nothing_is_remembered():
    d = roads_domain(DEAD_END, memo=False)
    assert rhtn.find_plan(d, "T", [("get_to", "G")]) == [("drive", "T", "X"), ("drive", "X", "G")]
    assert roads_domain(DEAD_END, memo=False).remember_failures is False
    assert rhtn.Domain("plain").remember_failures is False


# T ----> W ----> Y <----> X    (Y's roads in: from X, tried first, then from W)
LOOP: Roads = [("X", "Y"), ("W", "Y"), ("Y", "X"), ("T", "W")]


def test_a_failure_that_depended_on_an_ancestor_no_longer_on_the_branch_is_searched_again():
    # Under ``first``, get_to(Y) tries X first: X's only road in is from Y, on the branch,
    # so get_to(X) fails, cut off by Y; Y is then reached from W, and ``fail`` undoes it
    # all. Under ``second``, get_to(X) in the same state has no Y above it: it must be
    # searched (through Y, then W), not taken for the failure remembered under Y.
    d = with_top(roads_domain(LOOP), [("get_to", "Y"), ("fail",)], [("get_to", "X")])
    result = rhtn.decompose(d, "T", [("top",)])
    assert result is not None
    assert result.roots[0].method == "way1"
    assert result.plan == [("drive", "T", "W"), ("drive", "W", "Y"), ("drive", "Y", "X")]


# Y <----> X        T (no road at all)
ISLAND: Roads = [("X", "Y"), ("Y", "X")]


def test_a_failure_whose_cause_failed_too_holds_without_it():
    # Under ``first``, get_to(X) fails cut off by get_to(Y) above it, and then get_to(Y)
    # fails without any ancestor's help: so get_to(X) fails from T wherever it is met,
    # and under ``second`` it is not searched again (no expansion of it at all).
    ways = ([("get_to", "Y")], [("get_to", "X")], [("honk",)])
    remembered = rhtn.decompose(with_top(roads_domain(ISLAND), *ways), "T", [("top",)])
    plain = rhtn.decompose(with_top(roads_domain(ISLAND, memo=False), *ways), "T", [("top",)])
    alone = rhtn.decompose(roads_domain(ISLAND, memo=False), "T", [("get_to", "X")])
    assert alone is None
    assert remembered is not None and plain is not None
    assert remembered.plan == plain.plan == [("honk",)]
    assert remembered.roots[0].method == "way2"
    # get_to(X) from T costs 8 expansions (its 3 methods, the end of drive_via's
    # bindings, and as many for get_to(Y) inside it): the memo saves exactly those.
    assert (remembered.expansions, plain.expansions) == (12, 20)


def test_a_task_that_got_past_itself_before_the_failure_is_not_remembered():
    # get_to(Y) succeeds under ``first``; the failure is ``fail``'s, after it.
    d = with_top(roads_domain([("T", "Y")]), [("get_to", "Y"), ("fail",)],
                 [("get_to", "Y"), ("honk",)])
    result = rhtn.decompose(d, "T", [("top",)])
    assert result is not None
    assert result.plan == [("drive", "T", "Y"), ("honk",)]


def test_a_refusal_by_accept_is_not_remembered():
    # ``accept`` refuses every action followed by ``fail``: under ``first`` get_to(Y)
    # fails without getting past itself, but only because of what follows it.
    d = with_top(roads_domain([("T", "Y")]), [("get_to", "Y"), ("fail",)],
                 [("get_to", "Y"), ("honk",)])

    def accept(action: tuple[str, ...], projected: str, rest: object) -> bool:
        return ("fail",) not in rhtn.htn.planner.from_cells(rest)

    found = seek_first_action(d, "T", to_cells([("top",)]), accept=accept)
    assert found is not None
    assert found.action == ("drive", "T", "Y")
    assert rhtn.htn.planner.from_cells(found.rest) == [("honk",)]


PLACES = ["p0", "p1", "p2", "p3", "p4", "p5"]


@settings(max_examples=200, deadline=None)
@given(
    roads=st.lists(st.tuples(st.sampled_from(PLACES), st.sampled_from(PLACES)),
                   max_size=14, unique=True),
    start=st.sampled_from(PLACES),
    ways=st.lists(st.lists(st.one_of(st.sampled_from(PLACES).map(lambda p: ("get_to", p)),
                                     st.just(("fail",)), st.just(("honk",))),
                           max_size=3),
                  min_size=1, max_size=4),
    visits=st.booleans(),
)
def test_the_memo_never_changes_the_plan_found(roads: Roads, start: str,
                                               ways: list[list[tuple[str, ...]]], visits: bool):
    # The memo prunes only searches that would fail: depth first, the search meets the
    # same first plan with it and without it, after no more expansions; with the pruning
    # of task-list cells met again (remember_visits, as HDDL has it) too.
    found = []
    for memo in (True, False):
        d = with_top(roads_domain(roads, memo=memo), *ways)
        d.remember_visits = visits
        found.append(rhtn.decompose(d, start, [("top",), ("top",)], max_expansions=200_000))
    remembered, plain = found
    assert (remembered is None) == (plain is None)
    if remembered is not None and plain is not None:
        assert remembered.plan == plain.plan
        assert remembered.expansions <= plain.expansions
