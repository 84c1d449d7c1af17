"""Events files: the schedule they read to, the seeded stream, and their error messages."""

from __future__ import annotations

import random
from pathlib import Path

import pytest

from rhtn.hddl import HDDLError, parse_domain, read_problem
from rhtn.hddl.bindings import Objects
from rhtn.hddl.events import Change, EventStream, read_events

TRUCKS = Path(__file__).parents[2] / "examples" / "hddl" / "trucks"
DOMAIN = parse_domain((TRUCKS / "domain.hddl").read_text(), "domain.hddl")
PROBLEM = read_problem((TRUCKS / "problem.hddl").read_text(), DOMAIN, "problem.hddl")
OBJECTS = Objects(DOMAIN, PROBLEM.objects)


def events(body: str) -> str:
    return f"(define (events e) (:domain trucks)\n{body})"


def stream(body: str, seed: int = 0) -> EventStream:
    model = read_events(events(body), DOMAIN, PROBLEM, "e.hddl")
    return EventStream(model, DOMAIN, OBJECTS, random.Random(seed))


def flood(town: str, positive: bool = True) -> Change:
    return Change(("flooded", (town,)), positive)


def test_scheduled_events_come_at_their_tick_in_file_order():
    s = stream("(at 3 (flooded north)) (at 0 (flooded south)) (at 3 (not (flooded south)))")
    assert s.changes(0) == [flood("south")]
    assert s.changes(1) == s.changes(2) == []
    assert s.changes(3) == [flood("north"), flood("south", False)]
    assert str(s.changes(3)[1]) == "(not (flooded south))"


def test_each_tick_flips_one_binding_of_the_predicate_s_type():
    s = stream("(each-tick 1 (flooded ?l))")
    assert s.changes(0) == []                      # random events start at tick 1
    towns = {c.fact[1][0] for t in range(1, 200) for c in s.changes(t)}
    assert towns == set(OBJECTS.of(("town",)))     # only towns, every one of them in time


def test_probability_zero_never_fires_and_one_seed_gives_one_stream():
    assert all(not stream("(each-tick 0 (flooded ?l))").changes(t) for t in range(50))
    rule = "(each-tick 0.3 (flooded ?l)) (each-tick 0.3 (not (flooded ?l)))"
    first = [stream(rule, seed=7).changes(t) for t in range(30)]
    assert first == [stream(rule, seed=7).changes(t) for t in range(30)]
    assert first != [stream(rule, seed=8).changes(t) for t in range(30)]


def test_constants_and_repeated_variables_narrow_the_bindings():
    s = stream("(each-tick 1 (road depot ?l)) (each-tick 1 (toward ?a ?a ?a))")
    seen = {c.fact for t in range(1, 100) for c in s.changes(t)}
    assert {f for f in seen if f[0] == "road"} == {("road", ("depot", t))
                                                   for t in OBJECTS.of(("town",))}
    assert all(f[1][0] == f[1][1] == f[1][2] for f in seen if f[0] == "toward")


def test_the_events_name_the_predicates_they_change():
    model = read_events((TRUCKS / "events.hddl").read_text(), DOMAIN, PROBLEM)
    assert model.predicates == {"flooded"}


@pytest.mark.parametrize(("body", "message"), [
    ("(at 3 (wet north))", "e.hddl:2: (at 3 ...): undeclared predicate 'wet'"),
    ("(at 3 (flooded atlantis))",
     "e.hddl:2: (at 3 ...): 'atlantis' is not a declared constant or object"),
    ("(at 3 (flooded north south))",
     "e.hddl:2: (at 3 ...): (flooded ...) has 2 arguments; predicate 'flooded' takes 1"),
    ("(at 3 (flooded ?l))",
     "e.hddl:2: (at 3 ...): ?l is a variable; a scheduled event changes one ground fact"),
    ("(at -1 (flooded north))",
     "e.hddl:2:5: expected a tick (a whole number >= 0), found '-1'"),
    ("(at soon (flooded north))",
     "e.hddl:2:5: expected a tick (a whole number >= 0), found 'soon'"),
    ("(each-tick 1.5 (flooded ?l))",
     "e.hddl:2:12: expected a probability between 0 and 1, found '1.5'"),
    ("(each-tick 0.1 (flooded ?l ?m))",
     "e.hddl:2: (each-tick 0.1 ...): (flooded ...) has 2 arguments; predicate 'flooded' "
     "takes 1"),
    ("(every 2 (flooded north))",
     "e.hddl:2:2: expected an event: (at TICK literal) or (each-tick PROBABILITY literal), "
     "or (:domain NAME), found 'every'"),
    ("(at 2 (flooded north) (flooded south))",
     "e.hddl:2:23: expected ')' closing the event, found '('"),
])
def test_bad_events_get_one_message_naming_the_place(body: str, message: str):
    with pytest.raises(HDDLError) as caught:
        read_events(events(body), DOMAIN, PROBLEM, "e.hddl")
    assert str(caught.value) == message


def test_events_for_another_domain_are_refused():
    with pytest.raises(HDDLError, match="events 'e' are for domain 'rover', not 'trucks'"):
        read_events("(define (events e) (:domain rover))", DOMAIN, PROBLEM, "e.hddl")
