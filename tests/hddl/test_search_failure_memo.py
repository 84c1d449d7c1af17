"""The failure memo on HDDL: Transport's left-recursive ``get_to`` searched backwards into
a dead end that only the goal, already on the branch, leads into.

The same plan with the memo and without (``failure_memo=False``, ``rhtn plan
--no-failure-memo``), verified; the memo searches each place of the dead end once instead
of walking every simple path through it.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from rhtn.cli import main
from rhtn.hddl import parse_domain, parse_problem
from rhtn.hddl.plan_writer import plan_text
from rhtn.hddl.search import SOLVED, solve
from rhtn.hddl.verify import verify_files

DOMAIN = """
(define (domain roads)
  (:requirements :typing :hierarchy)
  (:types truck place)
  (:predicates (at ?t - truck ?l - place) (road ?a ?b - place))
  (:task get_to :parameters (?t - truck ?l - place))
  (:method m-drive-to
    :parameters (?t - truck ?from ?to - place)
    :task (get_to ?t ?to)
    :ordered-subtasks (drive ?t ?from ?to))
  (:method m-drive-via
    :parameters (?t - truck ?via ?to - place)
    :task (get_to ?t ?to)
    :ordered-subtasks (and (get_to ?t ?via) (drive ?t ?via ?to)))
  (:method m-there
    :parameters (?t - truck ?l - place)
    :task (get_to ?t ?l)
    :ordered-subtasks (noop ?t ?l))
  (:action drive
    :parameters (?t - truck ?a ?b - place)
    :precondition (and (at ?t ?a) (road ?a ?b))
    :effect (and (not (at ?t ?a)) (at ?t ?b)))
  (:action noop
    :parameters (?t - truck ?l - place)
    :precondition (at ?t ?l)))
"""

# The truck stands at t, the goal is g; g's roads in come from a (declared first) and x.
# Every road into a and k1..k4 comes from a, k1..k4 or g, so seen backwards from g,
# everything searched from a is cut off by g, on the branch.
#
#     a, k1, k2, k3, k4: a road both ways between every two of them
#     g ----> k1
#     a ----> g <---- x <---- t
RING = ["a", "k1", "k2", "k3", "k4"]
ROADS = [("a", "g")] + [(p, q) for p in RING for q in RING if p != q] + [
    ("g", "k1"), ("t", "x"), ("x", "g")]
PROBLEM = f"""
(define (problem dead-end) (:domain roads)
  (:objects truck0 - truck {" ".join(RING)} g t x - place)
  (:htn :ordered-subtasks (and (get_to truck0 g)))
  (:init (at truck0 t) {" ".join(f"(road {p} {q})" for p, q in ROADS)}))
"""

PLAN = """\
==>
0 drive truck0 t x
1 drive truck0 x g
root 2
2 get_to truck0 g -> m-drive-via 3 1
3 get_to truck0 x -> m-drive-to 0
<==
"""


def test_the_memo_finds_the_same_verified_plan_with_far_fewer_expansions(tmp_path: Path):
    domain = parse_domain(DOMAIN)
    remembered = solve(parse_problem(PROBLEM, domain))
    plain_problem = parse_problem(PROBLEM, domain, failure_memo=False)
    plain = solve(plain_problem)
    assert remembered.status == plain.status == SOLVED
    assert remembered.decomposition is not None and plain.decomposition is not None
    assert plan_text(plain_problem, plain.decomposition) == PLAN
    assert plan_text(plain_problem, remembered.decomposition) == PLAN
    assert (remembered.expansions, plain.expansions) == (43, 478)
    (tmp_path / "domain.hddl").write_text(DOMAIN)
    (tmp_path / "problem.hddl").write_text(PROBLEM)
    (tmp_path / "plan.txt").write_text(PLAN)
    files = (str(tmp_path / name) for name in ("domain.hddl", "problem.hddl", "plan.txt"))
    assert verify_files(*files).valid


@pytest.mark.parametrize("flags", [[], ["--no-failure-memo"]])
def test_rhtn_plan_turns_the_memo_off_with_a_flag(tmp_path: Path, capsys, flags: list[str]):
    (tmp_path / "domain.hddl").write_text(DOMAIN)
    (tmp_path / "problem.hddl").write_text(PROBLEM)
    files = [str(tmp_path / "domain.hddl"), str(tmp_path / "problem.hddl")]
    assert main(["plan", *files, "--json", *flags]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["plan"] == PLAN
    assert report["expansions"] == (478 if flags else 43)
