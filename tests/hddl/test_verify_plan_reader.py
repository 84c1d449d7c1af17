"""The IPC 2020 plan-format reader: what it keeps, and one clear message per malformed line."""

from __future__ import annotations

from pathlib import Path

import pytest

from rhtn.hddl.plan_reader import (
    IPCPlan,
    PlanAction,
    PlanDecomposition,
    PlanFormatError,
    parse_plan,
    read_plan,
)

DELIVERY = """\
planner chatter before the plan is ignored
==>
0 Drive Truck-0 loc-2 loc-1
1 pick-up truck-0 loc-1 package-0

root 3
; a comment line
2 get-to truck-0 loc-1 -> m-drive-to 0
3 deliver package-0 loc-1 -> m-deliver 2 1
4 noop -> m-nothing
<==
statistics after the plan are ignored too
"""


def test_reads_actions_root_and_decompositions_with_their_lines() -> None:
    plan = parse_plan(DELIVERY, source="p.plan")
    assert plan == IPCPlan(
        actions=(
            PlanAction(0, "drive", ("truck-0", "loc-2", "loc-1"), 3),
            PlanAction(1, "pick-up", ("truck-0", "loc-1", "package-0"), 4),
        ),
        root=(3,),
        root_line=6,
        decompositions=(
            PlanDecomposition(2, "get-to", ("truck-0", "loc-1"), "m-drive-to", (0,), 8),
            PlanDecomposition(3, "deliver", ("package-0", "loc-1"), "m-deliver", (2, 1), 9),
            PlanDecomposition(4, "noop", (), "m-nothing", (), 10),
        ),
        source="p.plan",
    )


def test_describe_writes_ground_tasks() -> None:
    plan = parse_plan(DELIVERY)
    assert plan.actions[0].describe() == "(drive truck-0 loc-2 loc-1)"
    assert plan.decompositions[2].describe() == "(noop)"
    assert plan.where(4) == "<plan> line 4"


def test_empty_root_is_a_plan_with_nothing_to_do() -> None:
    plan = parse_plan("==>\nroot\n<==\n")
    assert (plan.actions, plan.root, plan.decompositions) == ((), (), ())


def test_read_plan_names_the_file(tmp_path: Path) -> None:
    path = tmp_path / "x.plan"
    path.write_text("==>\n0 a\nroot 1\n1 t -> m 0 2\n")
    with pytest.raises(PlanFormatError, match=r"x\.plan line 4: the plan ends without '<=='"):
        read_plan(path)


def test_a_missing_file_is_a_format_error(tmp_path: Path) -> None:
    with pytest.raises(PlanFormatError, match=r"absent\.plan: cannot read the plan"):
        read_plan(tmp_path / "absent.plan")


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("0 a\nroot\n<==\n", r"<plan>: no '==>' line starts a plan"),
        ("==> 0 a\nroot\n<==\n", r"line 1: nothing may follow '==>'"),
        ("==>\nx a\nroot\n<==\n", r"line 2: expected an action id \(a non-negative integer\), got"),
        ("==>\n-1 a\nroot\n<==\n", r"line 2: expected an action id .*got '-1'"),
        ("==>\n0\nroot\n<==\n", r"line 2: expected 'id action-name arguments...'"),
        ("==>\n0 t -> m\nroot\n<==\n", r"line 2: a decomposition \('->'\) before the 'root' line"),
        ("==>\n0 a\n0 b\nroot 0\n<==\n", r"line 3: id 0 is already used on line 2"),
        ("==>\n0 a\nroot 1\n1 t -> m 0\n0 u -> m\n<==\n", r"line 5: id 0 is already used on"),
        ("==>\nroot x\n<==\n", r"line 2: expected a root id .*got 'x'"),
        ("==>\nroot\nroot\n<==\n", r"line 3: a second 'root' line \(the first is line 2\)"),
        ("==>\nroot 1\n1 t m 0\n<==\n", r"line 3: expected 'id task arguments... -> method"),
        ("==>\nroot 1\n1 t -> m -> n\n<==\n", r"line 3: expected 'id task arguments... -> method"),
        ("==>\nroot 1\n1 -> m\n<==\n", r"line 3: expected 'id task-name arguments...' before '->'"),
        ("==>\nroot 1\n1 t ->\n<==\n", r"line 3: expected a method name after '->'"),
        ("==>\nroot 1\n1 t -> m a\n<==\n", r"line 3: expected a child id .*got 'a'"),
        ("==>\n0 a\n<==\n", r"line 3: '<==' before the 'root' line"),
        ("==>\nroot\n<== x\n", r"line 3: nothing may follow '<=='"),
        ("==>\n0 a\n", r"line 2: the plan has no 'root' line"),
    ],
)
def test_malformed_plans_are_refused_naming_the_line(text: str, message: str) -> None:
    with pytest.raises(PlanFormatError, match=message):
        parse_plan(text)
