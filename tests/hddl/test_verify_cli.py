"""``rhtn verify``: one line, exit status 0 (valid), 1 (invalid) or 2 (bad input)."""

from __future__ import annotations

from pathlib import Path

import pytest

from rhtn.cli import main

FILES = Path(__file__).parent / "verify_files"
DOMAIN = str(FILES / "courier-domain.hddl")
PROBLEM = str(FILES / "courier-problem.hddl")
PLAN = FILES / "courier.plan"


def test_a_valid_plan_exits_0(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["verify", DOMAIN, PROBLEM, str(PLAN)]) == 0
    out = capsys.readouterr().out
    assert out == f"valid: {PLAN}: 6 actions, 9 decompositions, goal reached\n"


def test_an_invalid_plan_exits_1_naming_its_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    broken = tmp_path / "broken.plan"
    broken.write_text(PLAN.read_text().replace("m-deliver 13 1 14 3", "m-deliver 13 1 3 14"))
    assert main(["verify", DOMAIN, PROBLEM, str(broken)]) == 1
    out = capsys.readouterr().out.splitlines()
    assert out == [
        f"invalid: {broken} line 9: child 3, 3 (unload van box1 south) (line 5), is not "
        "subtask 3 of method m-deliver, (reach ?t ?p): another task"
    ]


@pytest.mark.parametrize(
    ("plan_text", "message"),
    [
        ("0 drive van depot north\n", ": no '==>' line starts a plan"),
        ("==>\n0 drive van depot north\n", " line 2: the plan has no 'root' line"),
        ("==>\nroot 1\n", " line 2: the plan ends without '<==' (was the output cut short?)"),
    ],
)
def test_a_malformed_plan_is_bad_input(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], plan_text: str, message: str
) -> None:
    plan = tmp_path / "bad.plan"
    plan.write_text(plan_text)
    assert main(["verify", DOMAIN, PROBLEM, str(plan)]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert captured.err.splitlines() == [f"rhtn verify: error: {plan}{message}"]


def test_an_unreadable_domain_is_bad_input(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    domain = tmp_path / "domain.hddl"
    domain.write_text("(define (domain d) (:predicates (p ?x))")
    assert main(["verify", str(domain), PROBLEM, str(PLAN)]) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1
    assert err[0].startswith(f"rhtn verify: error: {domain}:")


def test_a_missing_problem_is_bad_input(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    absent = tmp_path / "absent.hddl"
    assert main(["verify", DOMAIN, str(absent), str(PLAN)]) == 2
    assert capsys.readouterr().err == (
        f"rhtn verify: error: {absent}: cannot read the file: No such file or directory\n"
    )
