"""``first_action``, the online agent's direct descent, finds what the general search finds.

It falls back on the general search at the first step that would need backtracking, a
lazily yielded decomposition, revisit pruning or the budget; each case here is compared
with the general search (``_search`` with ``first_action_only``) on the same input.
"""

import sys

import pytest

from rhtn.errors import BudgetExceeded, DomainError
from rhtn.htn.domain import Domain
from rhtn.htn.planner import _search, first_action, to_cells


def general(domain, state, tasks, limit=sys.maxsize, serial=7):
    return _search(domain, state, to_cells(tasks), True, limit, None, serial=serial)


def line_domain() -> Domain:
    """A counter walked up to a goal; ``hop`` is applicable only from even states."""
    d = Domain("line")
    d.add_action(lambda s: s + 2 if s % 2 == 0 else None, name="hop")
    d.add_action(lambda s: s + 1, name="step")
    d.add_method("go", lambda s, g: [("hop",), ("go", g)] if g - s >= 2 else None,
                 name="far")
    d.add_method("go", lambda s, g: [("step",), ("go", g)] if s < g else None, name="near")
    d.add_method("go", lambda s, g: [] if s >= g else None, name="done")
    return d


@pytest.mark.parametrize("state", [0, 1, 4, 5, 9, 10])
def test_the_descent_and_its_fallback_agree_with_the_general_search(state):
    d = line_domain()
    found = first_action(d, state, to_cells([("go", 10)]), 7, sys.maxsize)
    assert found == general(d, state, [("go", 10)])


def test_an_inapplicable_action_backtracks_to_the_next_method():
    d = line_domain()
    action, projected, rest, node, expansions = first_action(
        d, 3, to_cells([("go", 10)]), 7, sys.maxsize)
    # "far" proposes hop, which is not applicable from 3: "near" steps instead.
    assert (action, projected, node[:2]) == (("step",), 4, (("step",), None))
    assert rest[0] == ("go", 10) and rest[2] is None
    assert node[2][:2] == (("go", 10), "near")
    assert expansions == 4  # far, hop (refused), near, step


def test_nothing_to_do_gives_no_action_and_the_same_state():
    d = line_domain()
    found = first_action(d, 12, to_cells([("go", 10)]), 7, sys.maxsize)
    assert found == general(d, 12, [("go", 10)]) == (None, 12, None, None, 3)
    assert first_action(d, 12, None, 7, sys.maxsize) == (None, 12, None, None, 0)


def test_no_applicable_decomposition_gives_none():
    d = Domain("stuck")
    d.add_action(lambda s: None, name="never")
    d.add_method("t", lambda s: [("never",)])
    assert first_action(d, 0, to_cells([("t",)]), 1, sys.maxsize) is None
    assert general(d, 0, [("t",)]) is None


def test_a_method_yielding_decompositions_is_searched_lazily():
    d = Domain("choices")
    d.add_action(lambda s, k: s + k if k == 3 else None, name="add")
    d.add_method("t", lambda s: iter([[("add", 1)], [("add", 3)], [("add", 5)]]))
    found = first_action(d, 0, to_cells([("t",)]), 1, sys.maxsize)
    assert found == general(d, 0, [("t",)], serial=1)
    assert found[:2] == (("add", 3), 3)


def test_the_budget_runs_out_where_the_general_search_runs_out():
    d = line_domain()
    with pytest.raises(BudgetExceeded) as direct:
        first_action(d, 3, to_cells([("go", 10)]), 7, 2)
    with pytest.raises(BudgetExceeded) as searched:
        general(d, 3, [("go", 10)], limit=2)
    d_err, s_err = direct.value, searched.value
    assert (d_err.budget, d_err.limit, d_err.expansions) == (
        s_err.budget, s_err.limit, s_err.expansions) == ("max_expansions", 2, 2)


def test_a_bad_action_result_is_reported_by_the_general_search():
    d = Domain("bad")
    d.add_action(lambda s: "not a state", name="oops")
    with pytest.raises(DomainError, match="action 'oops' returned 'not a state'"):
        first_action(d, 0, to_cells([("oops",)]), 1, sys.maxsize)


def test_revisit_pruning_domains_take_the_general_search():
    d = line_domain()
    d.revisit_tasks = frozenset({"go"})
    found = first_action(d, 1, to_cells([("go", 10)]), 7, sys.maxsize)
    assert found == general(d, 1, [("go", 10)])
    assert found[3][2][4] is not None  # the mark of the guarded ancestor
