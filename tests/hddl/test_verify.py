"""``rhtn.hddl.verify``: valid plans accepted, each kind of broken plan refused by its line.

The courier domain and problem in ``verify_files/`` are small and hand-written: a van
at the depot takes box1 from north to south (box2 is already at north), then parks::

    depot --> north --> south
      ^         |         |
      +---------+---------+        roads: depot->north, north->south, south->depot,
                                          north->depot

The valid plan ``courier.plan`` uses every construct the verifier checks: a method
parameter bound only by its subtasks (m-deliver's ?src), one bound only by the
precondition (m-park's ?p), methods that decompose into nothing (m-here,
m-delivered), a constraint (m-drive), a ``forall`` precondition (check-empty), a
constant (depot), an :htn parameter (?v) and a goal.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from rhtn.hddl.model import DomainModel, ProblemModel
from rhtn.hddl.plan_reader import parse_plan
from rhtn.hddl.reader import read_domain, read_problem
from rhtn.hddl.verify import Verdict, verify, verify_files

FILES = Path(__file__).parent / "verify_files"
DOMAIN = FILES / "courier-domain.hddl"
PROBLEM = FILES / "courier-problem.hddl"
PLAN = FILES / "courier.plan"


@pytest.fixture(scope="module")
def domain() -> DomainModel:
    return read_domain(DOMAIN.read_text(), filename=DOMAIN.name)


def check(domain: DomainModel, plan: str, problem: str | None = None) -> Verdict:
    """The verdict on ``plan`` (text) for the courier problem, or a variant of its text."""
    model: ProblemModel = read_problem(problem or PROBLEM.read_text(), domain, PROBLEM.name)
    return verify(domain, model, parse_plan(plan, source="courier.plan"))


def edit(old: str, new: str, text: str | None = None) -> str:
    """The plan (or ``text``) with ``old`` replaced by ``new``, which must be there once."""
    text = PLAN.read_text() if text is None else text
    assert text.count(old) == 1, old
    return text.replace(old, new)


def test_the_valid_plan_is_accepted() -> None:
    verdict = verify_files(DOMAIN, PROBLEM, PLAN)
    assert verdict == Verdict(True, f"{PLAN}: 6 actions, 9 decompositions, goal reached")


def test_a_top_root_standing_for_the_problem_tasks_is_accepted(domain: DomainModel) -> None:
    plan = edit("root 10 11 12", "root 19\n19 __top -> __top_method 10 11 12")
    assert check(domain, plan).valid


def test_names_are_case_insensitive(domain: DomainModel) -> None:
    assert check(domain, PLAN.read_text().upper().replace("ROOT", "root")).valid


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        pytest.param(
            "5 check-empty van\n",
            "",
            "line 14: id 5 is neither an action nor a decomposed task",
            id="missing-action",
        ),
        pytest.param(
            "m-park 17 5",
            "m-park 17",
            "line 7: action 5 (check-empty van) is in no decomposition (every action must be "
            "used exactly once)",
            id="missing-child",
        ),
        pytest.param(
            "15 reach van north -> m-here",
            "15 reach van north -> m-delivered",
            "line 11: method m-delivered decomposes deliver, not reach",
            id="wrong-method",
        ),
        pytest.param(
            "-> m-here\n11",
            "-> m-fly\n11",
            "line 13: the domain has no method m-fly",
            id="unknown-method",
        ),
        pytest.param(
            "m-deliver 13 1 14 3",
            "m-deliver 1 13 14 3",
            "line 9: child 1, 1 (load van box1 north) (line 3), is not subtask 1 of method "
            "m-deliver, (reach ?t ?src): another task",
            id="reordered-subtasks",
        ),
        pytest.param(
            "0 drive van depot north",
            "0 drive van depot north depot",
            "line 10: child 1, 0 (drive van depot north depot) (line 2), is not subtask 1 of "
            "method m-drive, (drive ?t ?from ?via): 4 arguments, not 3",
            id="wrong-arity",
        ),
        pytest.param(
            "m-drive 0 15",
            "m-drive 0 16",
            "line 12: id 16 is used twice in the tree (already on line 10)",
            id="child-twice",
        ),
        pytest.param(
            "m-drive 0 15",
            "m-drive 0 13",
            "line 10: id 13 is used twice in the tree (already on line 9)",
            id="cycle",
        ),
        pytest.param(
            "root 10 11 12",
            "root 11 10 12",
            "line 8: root task 1, 11 (deliver box2 north) (line 14), is not the problem's "
            "task 1, (deliver box1 south): the constant box1 is given box2",
            id="wrong-root",
        ),
        pytest.param(
            "root 10 11 12",
            "root 10 11",
            "line 8: the root has 2 tasks, the problem's :htn has 3: (deliver box1 south) "
            "(deliver box2 north) (park ?v)",
            id="missing-root",
        ),
        pytest.param(
            "12 park van -> m-park 17 5",
            "12 park box1 -> m-park 17 5",
            "line 8: the problem's :htn: ?v - truck is box1, a parcel, not a truck",
            id="root-parameter-of-wrong-type",
        ),
        pytest.param(
            "1 load van box1 north\n2 drive van north south",
            "2 drive van north south\n1 load van box1 north",
            "line 3: the plan runs action 2 (drive van north south) here, but the tree's next "
            "action is 1 (load van box1 north) (line 4, a child on line 9)",
            id="actions-out-of-tree-order",
        ),
        pytest.param(
            "5 check-empty van",
            "5 check-empty van\n6 check-empty van",
            "line 8: action 6 (check-empty van) is in no decomposition (every action must be "
            "used exactly once)",
            id="action-in-no-decomposition",
        ),
        pytest.param(
            "<==",
            "20 park van -> m-park 17 5\n<==",
            "line 18: task 20 (park van) is not reachable from the root",
            id="unreachable-decomposition",
        ),
    ],
)
def test_broken_plans_are_refused_naming_the_first_line_at_fault(
    domain: DomainModel, old: str, new: str, message: str
) -> None:
    verdict = check(domain, edit(old, new))
    assert not verdict.valid
    assert verdict.message == f"courier.plan {message}"


def test_an_action_missing_from_plan_and_tree_leaves_its_method_short(
    domain: DomainModel,
) -> None:
    plan = edit("m-park 17 5", "m-park 17", edit("5 check-empty van\n", ""))
    assert check(domain, plan).message == (
        "courier.plan line 14: method m-park has 2 subtasks ((reach ?t depot) (check-empty "
        "?t)), the line gives 1"
    )


def test_an_inapplicable_action_is_refused(domain: DomainModel) -> None:
    problem = edit("(road depot north)", "(road depot north) (closed south)", PROBLEM.read_text())
    verdict = check(domain, PLAN.read_text(), problem)
    assert verdict == Verdict(
        False,
        "courier.plan line 4: action 2 (drive van north south) is not applicable: "
        "(not (closed south)) is false",
        4,
    )


def test_an_unmet_goal_is_refused(domain: DomainModel) -> None:
    problem = edit("(at box2 north)))", "(at box2 north) (at van north)))", PROBLEM.read_text())
    verdict = check(domain, PLAN.read_text(), problem)
    assert verdict == Verdict(
        False, "courier.plan: the problem's goal is false after the last action: (at van north)"
    )


def test_a_method_precondition_is_read_where_its_first_action_runs(
    domain: DomainModel,
) -> None:
    # box2 starts at south, so "already delivered to north" is false where m-delivered
    # sits in the plan: after box1's unload, before the van drives back (action 4).
    problem = edit("(at box2 north)\n", "(at box2 south)\n", PROBLEM.read_text())
    verdict = check(domain, PLAN.read_text(), problem)
    assert verdict.message == (
        "courier.plan line 14: method m-delivered's precondition is false before action 4 "
        "(line 6): (at box2 north)"
    )


def test_a_precondition_with_an_open_parameter_names_it(domain: DomainModel) -> None:
    # m-park's ?p is bound by nothing but its precondition (at ?t ?p): when the van is
    # nowhere, no value of ?p makes it true.
    problem = edit("(at van depot) ", "", PROBLEM.read_text())
    problem = edit("(deliver box1 south)", "(deliver box1 north)", problem)
    problem = edit("(:goal (and (at box1 south) (at box2 north)))", "", problem)
    plan = (
        "==>\n0 check-empty van\nroot 1 2 3\n1 deliver box1 north -> m-delivered\n"
        "2 deliver box2 north -> m-delivered\n3 park van -> m-park 4 0\n"
        "4 reach van depot -> m-here\n<==\n"
    )
    assert check(domain, plan, problem).message == (
        "courier.plan line 6: method m-park's precondition (at van ?p) is false before "
        "action 0 (line 2) for any value of ?p"
    )
    at_depot = edit("(at box1 north)", "(at box1 north) (at van depot)", problem)
    assert check(domain, plan, at_depot).valid
