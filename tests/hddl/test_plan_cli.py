"""``rhtn plan``: the IPC 2020 plan text, the exit statuses, --out and --json."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from rhtn.cli import main

FILES = Path(__file__).parent / "files"
DOMAIN = str(FILES / "courier-domain.hddl")
PROBLEM = str(FILES / "courier-problem.hddl")

COURIER_PLAN = """\
==>
0 walk hq a
1 walk a b
2 pick p1 b
3 walk b c
4 drop p1 c
5 walk c b
6 walk b a
7 pick p2 a
8 walk a hq
9 drop p2 hq
root 10 16
10 deliver p1 c -> m-deliver 11 2 14 4
11 goto b -> m-goto-step 0 12
12 goto b -> m-goto-step 1 13
13 goto b -> m-goto-here
14 goto c -> m-goto-step 3 15
15 goto c -> m-goto-here
16 deliver p2 hq -> m-deliver 17 7 20 9
17 goto a -> m-goto-step 5 18
18 goto a -> m-goto-step 6 19
19 goto a -> m-goto-here
20 goto hq -> m-goto-step 8 21
21 goto hq -> m-goto-here
<==
"""


def test_plan_prints_actions_root_and_decompositions(capsys: pytest.CaptureFixture[str]):
    assert main(["plan", DOMAIN, PROBLEM]) == 0
    assert capsys.readouterr().out == COURIER_PLAN


def test_plan_out_writes_the_file_and_verify_accepts_it(tmp_path: Path, capsys):
    out = tmp_path / "courier.plan"
    assert main(["plan", DOMAIN, PROBLEM, "--out", str(out)]) == 0
    assert out.read_text() == COURIER_PLAN
    assert capsys.readouterr().out.startswith("solved: 10 actions in ")
    assert main(["verify", DOMAIN, PROBLEM, str(out)]) == 0


def test_plan_json_reports_status_actions_and_the_plan(capsys):
    assert main(["plan", DOMAIN, PROBLEM, "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["status"] == "solved"
    assert report["actions"][:2] == ["walk hq a", "walk a b"]
    assert report["plan"] == COURIER_PLAN
    assert report["expansions"] > 0


def test_an_exhausted_search_exits_1(tmp_path: Path, capsys):
    problem = tmp_path / "stuck.hddl"
    problem.write_text(Path(PROBLEM).read_text().replace("(at p2 hq)", "(at cart c)"))
    assert main(["plan", DOMAIN, str(problem)]) == 1
    assert "the search space is exhausted" in capsys.readouterr().err


def test_the_time_limit_exits_3(capsys):
    # Without dejavu the courier walks back and forth for ever.
    assert main(["plan", DOMAIN, PROBLEM, "--no-dejavu", "--time-limit", "0.3"]) == 3
    assert "no plan within the time limit of 0.3 s" in capsys.readouterr().err


def test_bad_input_exits_2_with_one_line_naming_file_and_line(tmp_path: Path, capsys):
    bad = tmp_path / "bad.hddl"
    bad.write_text(Path(PROBLEM).read_text().replace("(at p1 b)", "(at p1 b c)"))
    assert main(["plan", DOMAIN, str(bad)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert f"{bad}:" in err and "has 3 arguments; predicate 'at' takes 2" in err


def test_a_missing_file_exits_2(tmp_path: Path, capsys):
    assert main(["plan", DOMAIN, str(tmp_path / "nope.hddl")]) == 2
    assert "cannot read the file" in capsys.readouterr().err


def test_a_non_positive_time_limit_exits_2(capsys):
    assert main(["plan", DOMAIN, PROBLEM, "--time-limit", "0"]) == 2
    assert "--time-limit must be a positive number" in capsys.readouterr().err


def test_a_free_parameter_of_a_later_action_is_bound_when_it_is_reached(capsys):
    # ?s of (take ?b ?s) is bound by take's precondition after wake ran; the binder task
    # the compiler uses for that never shows in the plan.
    files = [str(FILES / "shelf-domain.hddl"), str(FILES / "shelf-problem.hddl")]
    assert main(["plan", *files]) == 0
    assert capsys.readouterr().out == (
        "==>\n0 wake\n1 take b1 right\nroot 2\n2 fetch b1 -> m-fetch 0 1\n<==\n"
    )
