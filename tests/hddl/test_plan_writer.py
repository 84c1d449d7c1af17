"""The plan writer: a tree deeper than Python's recursion limit is written and verified."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

from rhtn.cli import main

DEPTH = sys.getrecursionlimit() + 500

DOMAIN = """\
(define (domain ladder)
  (:requirements :typing :hierarchy :method-preconditions)
  (:types rung)
  (:predicates (at ?r - rung) (above ?low ?high - rung) (top ?r - rung))
  (:task climb :parameters ())
  (:method m-climb-step
    :parameters (?low ?high - rung)
    :task (climb)
    :precondition (and (at ?low) (above ?low ?high))
    :ordered-subtasks (and (step ?low ?high) (climb)))
  (:method m-climb-done
    :parameters (?r - rung)
    :task (climb)
    :precondition (and (at ?r) (top ?r))
    :ordered-subtasks ())
  (:action step
    :parameters (?low ?high - rung)
    :precondition (and (at ?low) (above ?low ?high))
    :effect (and (not (at ?low)) (at ?high))))
"""


def problem(depth: int) -> str:
    """A ladder of ``depth`` steps: ``climb`` decomposes ``depth`` levels deep."""
    rungs = " ".join(f"r{i}" for i in range(depth + 1))
    above = " ".join(f"(above r{i} r{i + 1})" for i in range(depth))
    return (
        f"(define (problem tall) (:domain ladder)\n  (:objects {rungs} - rung)\n"
        f"  (:htn :parameters () :ordered-subtasks (and (climb)))\n"
        f"  (:init (at r0) {above} (top r{depth})))\n"
    )


def test_a_tree_deeper_than_the_recursion_limit_is_written_and_verifies(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
):
    domain, prob, plan = tmp_path / "d.hddl", tmp_path / "p.hddl", tmp_path / "p.plan"
    domain.write_text(DOMAIN)
    prob.write_text(problem(DEPTH))
    assert main(["plan", str(domain), str(prob), "--out", str(plan)]) == 0
    lines = plan.read_text().splitlines()
    assert lines[0] == "==>" and lines[-1] == "<=="
    assert lines[1] == "0 step r0 r1"
    assert lines[DEPTH] == f"{DEPTH - 1} step r{DEPTH - 1} r{DEPTH}"
    assert lines[DEPTH + 1] == f"root {DEPTH}"
    assert lines[DEPTH + 2] == f"{DEPTH} climb -> m-climb-step 0 {DEPTH + 1}"
    assert lines[-2] == f"{2 * DEPTH} climb -> m-climb-done"
    capsys.readouterr()
    assert main(["verify", str(domain), str(prob), str(plan)]) == 0
