"""Revisit pruning ("dejavu") on long branches: the guarded ancestors are indexed.

A task met again on its own branch in an equal state is not decomposed; the ancestor may
be hundreds of levels up (a tail-recursive task: one level a step), and a mark left on a
branch that was backtracked over, or on a finished sibling, must prune nothing.
"""

from __future__ import annotations

import rhtn

WALL = 300  # the line's right end: the search walks all the way there first


def line_domain() -> rhtn.Domain:
    """``wander(g)``: step right or left on a line of integers until standing on ``g``."""
    d = rhtn.Domain("line")
    d.add_action(lambda s: s + 1 if s < WALL else None, name="right")
    d.add_action(lambda s: s - 1, name="left")
    d.add_method("wander", lambda s, g: [] if s == g else None, name="arrived")
    d.add_method("wander", lambda s, g: [("right",), ("wander", g)], name="go_right")
    d.add_method("wander", lambda s, g: [("left",), ("wander", g)], name="go_left")
    d.revisit_tasks = frozenset({"wander"})
    return d


def test_a_state_met_hundreds_of_levels_up_the_branch_is_pruned():
    # Right first: up to the wall, then every step left lands on a state an ancestor is
    # still decomposing (pruned, or the walk would bounce for ever), back to 0; then left.
    plan = rhtn.find_plan(line_domain(), 0, [("wander", -3)], max_expansions=100_000)
    assert plan == [("left",)] * 3


def test_without_pruning_the_same_walk_never_ends():
    d = line_domain()
    d.revisit_tasks = frozenset()
    try:
        rhtn.find_plan(d, 0, [("wander", -3)], max_expansions=100_000)
    except rhtn.BudgetExceeded:
        return
    raise AssertionError("the walk ended without revisit pruning")


def counting_domain() -> rhtn.Domain:
    """``visit`` counts up to 2; ``fail`` never applies; ``reset`` goes back to 0."""
    d = rhtn.Domain("count")
    d.add_action(lambda s: s + 1, name="inc")
    d.add_action(lambda s: 0, name="reset")
    d.add_method("visit", lambda s: [("inc",), ("visit",)] if s < 2 else [], name="step")
    d.add_method("fail", lambda s: None, name="never")
    d.add_method("top", lambda s: [("visit",), ("fail",)], name="first_then_fail")
    d.add_method("top", lambda s: [("visit",), ("reset",), ("visit",)], name="twice")
    d.revisit_tasks = frozenset({"visit", "top"})
    return d


def test_marks_of_a_backtracked_branch_and_of_a_finished_sibling_prune_nothing():
    # ``visit`` in state 0 is decomposed under ``first_then_fail`` (backtracked over), then
    # under ``twice`` twice: once, and again after ``reset`` (its sibling, finished).
    result = rhtn.decompose(counting_domain(), 0, [("top",)])
    assert result is not None
    assert result.plan == [("inc",), ("inc",), ("reset",), ("inc",), ("inc",)]
    assert result.roots[0].method == "twice"


class Collides:
    """A state whose every value has the same hash: only equality tells two apart."""

    def __init__(self, value: int) -> None:
        self.value = value

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Collides) and other.value == self.value

    def __hash__(self) -> int:
        return 7


def test_a_state_with_the_same_hash_but_not_equal_is_not_a_revisit():
    d = rhtn.Domain("collide")
    d.add_action(lambda s: Collides(s.value + 1), name="inc")
    d.add_method("up", lambda s: [("inc",), ("up",)] if s.value < 5 else [], name="step")
    d.revisit_tasks = frozenset({"up"})
    assert rhtn.find_plan(d, Collides(0), [("up",)]) == [("inc",)] * 5
