"""Pull-up: later subtasks' literals decided in a method's own state, soundly."""

from __future__ import annotations

from pathlib import Path

import rhtn
from rhtn.hddl import load, parse_domain, parse_problem

FILES = Path(__file__).parent / "files"
FLEET = (FILES / "fleet-domain.hddl", FILES / "fleet-problem.hddl")


def run(problem: rhtn.hddl.Problem) -> tuple[list[str], int]:
    found = rhtn.decompose(problem.domain, problem.state, problem.tasks)
    assert found is not None
    return [problem.name_task(a) for a in found.plan], found.expansions


def test_fleet_binds_the_pick_up_place_from_the_parcel_before_driving():
    # (at ?p ?from) two levels down (deliver -> load -> pick) binds ?from = d at once; no
    # drive adds (at parcel ...), trucks and parcels being disjoint types. (empty ?t)
    # binds the truck, from the state: t2 comes first there.
    plan, expansions = run(load(*FLEET))
    assert plan == ["drive t2 e d", "pick t2 d p1", "drive t2 d c", "drive t2 c b",
                    "drop t2 b p1"]
    assert expansions == 33


def test_without_pullup_every_place_is_driven_to_first():
    plan, expansions = run(load(*FLEET, pullup=False))
    assert plan == ["drive t1 a b", "drive t1 b c", "drive t1 c d", "pick t1 d p1",
                    "drive t1 d c", "drive t1 c b", "drop t1 b p1"]
    assert expansions == 138  # 159 without the failure memo


def test_types_that_share_objects_keep_the_literal_out():
    # With the parcel typed as any thing, drive's (at ?t ?b) could make (at ?p ?from)
    # true: only (empty ?t) is pulled up (it picks t2 first), and the pick-up place is
    # enumerated by driving there again.
    text = FLEET[0].read_text().replace(
        ":parameters (?p - parcel ?from ?to - place ?t - truck)",
        ":parameters (?p - thing ?from ?to - place ?t - truck)")
    domain = parse_domain(text)
    problem = parse_problem(FLEET[1].read_text(), domain)
    plan, expansions = run(problem)
    assert plan[-1] == "drop t2 b p1"
    assert expansions == 92  # 102 without the failure memo


MAKE_USE = """
(define (domain MakeUse)
  (:requirements :typing :hierarchy :negative-preconditions)
  (:types part)
  (:predicates (ready ?x - part) (used ?x - part) (broken ?x - part))
  (:task work :parameters ())
  (:task prepare :parameters (?x - part))
  (:method m-work
    :parameters (?x - part)
    :task (work)
    :ordered-subtasks (and (prepare ?x) (use ?x)))
  (:method m-prepare
    :parameters (?x - part)
    :task (prepare ?x)
    :ordered-subtasks (make ?x))
  (:action make
    :parameters (?x - part)
    :precondition (broken ?x)
    :effect (and (ready ?x) (not (broken ?x))))
  (:action use
    :parameters (?x - part)
    :precondition (and (ready ?x) (not (broken ?x)))
    :effect (used ?x)))
"""


def test_a_literal_an_earlier_subtask_can_make_true_is_not_pulled_up():
    # (ready ?x) is false in the initial state and make adds it; (not (broken ?x)) is
    # false too and make deletes it. Checking either in m-work's state would lose the plan.
    domain = parse_domain(MAKE_USE)
    problem = parse_problem("""(define (problem p) (:domain MakeUse)
      (:objects a b - part) (:htn :ordered-subtasks (work)) (:init (broken b)))""", domain)
    assert run(problem)[0] == ["make b", "use b"]


def test_the_first_subtasks_entry_prunes_too():
    # (broken ?x), prepare's entry (through make), holds in m-work's own state: with it
    # ?x is bound to b at once instead of trying a first.
    domain = parse_domain(MAKE_USE)
    text = """(define (problem p) (:domain MakeUse)
      (:objects a b - part) (:htn :ordered-subtasks (work)) (:init (broken b)))"""
    on = run(parse_problem(text, domain))
    off = run(parse_problem(text, domain, pullup=False))
    assert on[0] == off[0] == ["make b", "use b"]
    assert (on[1], off[1]) == (5, 7)


TWO_WAYS = """
(define (domain TwoWays)
  (:requirements :typing :hierarchy)
  (:types part)
  (:predicates (ready ?x - part) (warm) (done ?x - part) (painted ?x - part))
  (:task work :parameters ())
  (:task finish :parameters (?x - part))
  (:method m-work
    :parameters (?x - part)
    :task (work)
    :ordered-subtasks (and (warm_up) (finish ?x)))
  (:method m-finish-paint
    :parameters (?x - part)
    :task (finish ?x)
    :ordered-subtasks (and (paint ?x) (seal ?x)))
  (:method m-finish-seal
    :parameters (?x - part)
    :task (finish ?x)
    :ordered-subtasks (seal ?x))
  (:action warm_up :parameters () :precondition () :effect (warm))
  (:action paint :parameters (?x - part) :precondition (and (ready ?x) (warm))
    :effect (painted ?x))
  (:action seal :parameters (?x - part) :precondition (and (ready ?x) (warm))
    :effect (done ?x)))
"""


def test_what_every_method_of_a_later_task_needs_is_pulled_up():
    # finish has two methods; both start with an action needing (ready ?x), which
    # warm_up cannot add: m-work binds ?x from (ready ?x) instead of trying a, b, c.
    # (warm) is needed too, but warm_up adds it: it stays where it is.
    domain = parse_domain(TWO_WAYS)
    text = """(define (problem p) (:domain TwoWays)
      (:objects a b c - part) (:htn :ordered-subtasks (work)) (:init (ready c)))"""
    on = run(parse_problem(text, domain))
    off = run(parse_problem(text, domain, pullup=False))
    assert on[0] == off[0] == ["warm_up", "paint c", "seal c"]
    assert (on[1], off[1]) == (6, 14)


HANDS = """
(define (domain Hands)
  (:requirements :typing :hierarchy)
  (:types thing hand)
  (:predicates (near ?h - hand ?x - thing) (held ?x - thing))
  (:task pair :parameters (?a ?b - thing))
  (:task take :parameters (?x - thing))
  (:method m-pair
    :parameters (?a ?b - thing)
    :task (pair ?a ?b)
    :ordered-subtasks (and (take ?a) (take ?b)))
  (:method m-take
    :parameters (?x - thing ?h - hand)
    :task (take ?x)
    :ordered-subtasks (grab ?h ?x))
  (:action grab :parameters (?h - hand ?x - thing) :precondition (near ?h ?x)
    :effect (held ?x)))
"""


def test_each_subtasks_own_variables_stay_apart():
    # pair's entry needs a hand near a and a hand near b: two existential variables,
    # not one hand near both (here no hand is near both, and the plan exists).
    domain = parse_domain(HANDS)
    problem = parse_problem("""(define (problem p) (:domain Hands)
      (:objects a b - thing left right - hand) (:htn :ordered-subtasks (pair a b))
      (:init (near left a) (near right b)))""", domain)
    assert run(problem)[0] == ["grab left a", "grab right b"]


COLOURS = """
(define (domain Colours)
  (:requirements :typing :hierarchy :negative-preconditions)
  (:types node)
  (:predicates (red ?x - node) (blue ?x - node) (linked ?x ?y - node) (warm))
  (:task work :parameters ())
  (:task link :parameters (?a ?b - node))
  (:method m-work
    :parameters (?a ?b - node)
    :task (work)
    :ordered-subtasks (and (warm_up) (link ?a ?b)))
  (:method m-link-red
    :parameters (?a ?b - node)
    :task (link ?a ?b)
    :ordered-subtasks (link_red ?a ?b))
  (:method m-link-blue
    :parameters (?a ?b - node)
    :task (link ?a ?b)
    :ordered-subtasks (link_blue ?a ?b))
  (:action warm_up :parameters () :precondition () :effect (warm))
  (:action link_red :parameters (?a ?b - node)
    :precondition (and (red ?a) (red ?b) (not (= ?a ?b)) (warm)) :effect (linked ?a ?b))
  (:action link_blue :parameters (?a ?b - node)
    :precondition (and (blue ?a) (blue ?b) (not (= ?a ?b)) (warm)) :effect (linked ?a ?b)))
"""


def test_a_static_disjunction_becomes_a_relation_that_binds():
    # link needs two red nodes or two blue ones: a static disjunction over ?a ?b, which
    # m-work matches as a derived relation (its pairs computed once) instead of trying
    # all nine pairs of nodes; (not (= ?a ?b)), needed by both, is checked on its own.
    domain = parse_domain(COLOURS)
    text = """(define (problem p) (:domain Colours) (:objects n1 n2 n3 - node)
      (:htn :ordered-subtasks (work)) (:init (red n1) (blue n2) (blue n3)))"""
    problem = parse_problem(text, domain)
    pairs = {(0, 0), (1, 1), (1, 2), (2, 1), (2, 2)}  # n1 n1, n2 n2, n2 n3, ...
    assert problem.layout.derived["__derived__0"] == pairs
    on = run(problem)
    off = run(parse_problem(text, domain, pullup=False))
    assert on[0] == off[0] == ["warm_up", "link_blue n2 n3"]
    assert (on[1], off[1]) == (6, 26)
