"""The matcher enumerates first the atom expected to match the fewest facts.

A static atom with nothing bound (every pair of ``smaller``) must not come before a
dynamic one whose bound argument leaves one fact (the ring on top of a given peg): the
estimate is facts per distinct value of the bound positions, exact for static
predicates, from the initial state for dynamic ones.
"""

from __future__ import annotations

from rhtn.hddl import parse_domain, parse_problem
from rhtn.hddl.conditions import _best_atom
from rhtn.hddl.model import Atom
from rhtn.htn import find_plan

DOMAIN = """
(define (domain pegs)
  (:types ring peg)
  (:predicates (top ?r - ring ?p - peg) (smaller ?a - ring ?b - ring))
  (:task lift :parameters (?p - peg))
  (:method m-lift
    :parameters (?p - peg ?r - ring ?s - ring)
    :task (lift ?p)
    :precondition (and (smaller ?r ?s) (top ?r ?p))
    :ordered-subtasks (take ?r ?p))
  (:action take
    :parameters (?r - ring ?p - peg)
    :precondition (top ?r ?p)
    :effect (not (top ?r ?p))))
"""

PROBLEM = """
(define (problem three) (:domain pegs)
  (:objects r1 r2 r3 r4 - ring a b - peg)
  (:htn :ordered-subtasks (and (lift b)))
  (:init (top r1 a) (top r3 b)
         (smaller r1 r2) (smaller r1 r3) (smaller r1 r4) (smaller r2 r3) (smaller r2 r4)
         (smaller r3 r4)))
"""


def test_fanout_is_facts_per_value_of_the_bound_positions():
    problem = parse_problem(PROBLEM, parse_domain(DOMAIN))
    layout = problem.layout
    assert layout.fanout("smaller", ()) == 6
    assert layout.fanout("smaller", (0,)) == 2  # r1: 3, r2: 2, r3: 1
    assert layout.fanout("top", (1,)) == 1
    assert layout.fanout("top", ()) == 2


def test_the_bound_dynamic_atom_is_matched_before_the_unbound_static_one():
    problem = parse_problem(PROBLEM, parse_domain(DOMAIN))
    smaller = Atom("smaller", ("?r", "?s"), 0)
    top = Atom("top", ("?r", "?p"), 0)
    assert _best_atom([smaller, top], {"?p": 0}, problem.layout) == top
    assert _best_atom([smaller], {"?p": 0}, problem.layout) == smaller


def test_the_plan_takes_the_ring_on_top_of_the_peg():
    problem = parse_problem(PROBLEM, parse_domain(DOMAIN))
    plan = find_plan(problem.domain, problem.state, problem.tasks)
    assert plan is not None
    assert [problem.name_task(a) for a in plan] == ["take r3 b"]
