"""Directives files: what they read to, the witnesses they find, and their error messages."""

from __future__ import annotations

from pathlib import Path

import pytest

from rhtn.hddl import HDDLError, parse_domain, read_problem
from rhtn.hddl.bindings import Objects
from rhtn.hddl.directives import compile_directives, read_directives

TRUCKS = Path(__file__).parents[2] / "examples" / "hddl" / "trucks"
DOMAIN = parse_domain((TRUCKS / "domain.hddl").read_text(), "domain.hddl")
PROBLEM = read_problem((TRUCKS / "problem.hddl").read_text(), DOMAIN, "problem.hddl")


class Atoms:
    """A state as a set of ground atoms, for these tests."""

    def __init__(self, *atoms: str) -> None:
        self.atoms = {(a.split()[0], tuple(a.split()[1:])) for a in atoms}

    def holds(self, predicate: str, args: tuple[str, ...]) -> bool:
        return (predicate, args) in self.atoms

    def matching(self, predicate: str) -> list[tuple[str, ...]]:
        return sorted(args for p, args in self.atoms if p == predicate)


def directives(body: str) -> str:
    return f"(define (directives d) (:domain trucks)\n{body})"


def error(body: str) -> str:
    with pytest.raises(HDDLError) as caught:
        read_directives(directives(body), DOMAIN, "d.hddl")
    return str(caught.value)


def test_the_example_reads_with_its_description_witness_and_recovery():
    model = read_directives((TRUCKS / "directives.hddl").read_text(), DOMAIN)
    (spec,) = model.directives
    assert (model.name, model.domain_name, spec.name) == ("flood-safety", "trucks",
                                                          "avoid-flooded")
    assert spec.description == "never drive a truck into a flooded town"
    assert spec.recovery(("truck-0", "north")) == ("leave", "truck-0", "north")
    assert spec.phrase(("truck-0", "north")) == "truck-0 at north, which is flooded"


def test_a_violated_directive_names_every_binding_and_reads_as_the_first():
    model = read_directives((TRUCKS / "directives.hddl").read_text(), DOMAIN)
    (directive,), recover = compile_directives(model, Objects(DOMAIN, PROBLEM.objects),
                                               lambda s: s)
    dry = Atoms("at truck-0 north", "flooded south")
    assert directive.predicate(dry, None) is None
    wet = Atoms("at truck-0 north", "flooded north")
    witness = directive.predicate(wet, None)
    assert witness.bindings == (("truck-0", "north"),)
    assert directive.violation(witness, True) == (
        "it would violate avoid-flooded (never drive a truck into a flooded town): "
        "truck-0 at north, which is flooded"
    )
    assert recover["avoid-flooded"](witness.bindings[0]) == ("leave", "truck-0", "north")


def test_without_a_witness_phrase_the_ground_atoms_are_listed():
    model = read_directives(directives(
        "(:directive no-wet-cargo :parameters (?p - package ?l - town)"
        " :condition (and (pkg-at ?p ?l) (flooded ?l)) :priority 3)"), DOMAIN)
    (spec,) = model.directives
    assert spec.priority == 3
    assert spec.phrase(("grain", "south")) == "(pkg-at grain south) and (flooded south)"


def test_higher_priority_is_checked_first():
    model = read_directives(directives(
        "(:directive low :condition (flooded depot))"
        "(:directive high :condition (flooded south) :priority 2)"), DOMAIN, problem=PROBLEM)
    compiled, _ = compile_directives(model, Objects(DOMAIN, PROBLEM.objects), lambda s: s)
    import rhtn

    d = rhtn.Domain("x")
    for directive in compiled:
        d.add_directive(directive)
    assert [x.name for x in d.directives] == ["high", "low"]


def test_names_are_case_insensitive_but_strings_keep_their_case():
    model = read_directives(directives(
        '(:Directive Dry :Parameters (?L - Town) :Condition (FLOODED ?l)'
        ' :description "Never  stand in (a) flood")'), DOMAIN)
    (spec,) = model.directives
    assert spec.name == "dry" and spec.description == "Never stand in (a) flood"


@pytest.mark.parametrize(("body", "message"), [
    ("(:directive x :condition (wet ?l))",
     "d.hddl:2: directive 'x', :condition: undeclared predicate 'wet'"),
    ("(:directive x :condition (flooded depot south))",
     "d.hddl:2: directive 'x', :condition: (flooded ...) has 2 arguments; predicate "
     "'flooded' takes 1"),
    ("(:directive x :condition (flooded ?l))",
     "d.hddl:2: directive 'x', :condition: variable ?l is not bound (not a parameter nor "
     "quantified)"),
    ("(:directive x :condition (flooded depot))",
     "d.hddl:2: directive 'x', :condition: 'depot' is not a declared constant or object"),
    ("(:directive x :parameters (?l - river) :condition (flooded ?l))",
     "d.hddl:2: directive 'x': parameter ?l has the undeclared type 'river'"),
    ("(:directive x :parameters (?l - town) :condition (flooded ?l) :recover (flee ?l))",
     "d.hddl:2: directive 'x', :recover: undeclared task 'flee' (neither a :task nor an "
     ":action)"),
    ("(:directive x :parameters (?l - town) :condition (flooded ?l) :recover (leave ?l))",
     "d.hddl:2: directive 'x', :recover: (leave ...) has 1 arguments; task 'leave' takes 2"),
    ("(:directive x :parameters (?l - town))", "d.hddl:2:2: directive 'x' has no :condition"),
    ("(:directive x :condition (flooded ?l) :priority high)",
     "d.hddl:2:49: expected a whole number for directive 'x': :priority, found 'high'"),
    ('(:directive x :description "never)',
     "d.hddl:2:28: directive 'x': :description: the string is not closed by a '\"'"),
    ("(:directive x :colour red)",
     "d.hddl:2:15: expected one of :parameters, :condition, :description, :witness, "
     ":priority, :recover in directive 'x', found ':colour'"),
    ("(:directive x :parameters (?l - town) :condition (flooded ?l) :witness \"?t is wet\")",
     "d.hddl:2: directive 'x', :witness: ?t is not one of its parameters"),
    ("(:rule x)", "d.hddl:2:2: expected a section of a directives file (:domain, "
     ":directive), found ':rule'"),
])
def test_bad_directives_get_one_message_naming_the_place(body: str, message: str):
    assert error(body) == message


def test_a_directive_declared_twice_is_refused():
    assert error("(:directive x :parameters (?l - town) :condition (flooded ?l))\n"
                 "(:directive x :parameters (?l - town) :condition (flooded ?l))"
                 ) == "d.hddl:3: directive 'x' is declared twice"


def test_a_problem_s_objects_may_be_named_when_the_problem_is_given():
    body = directives("(:directive keep-out :condition (at truck-0 south))")
    with pytest.raises(HDDLError, match="'truck-0' is not a declared constant or object"):
        read_directives(body, DOMAIN, "d.hddl")
    (spec,) = read_directives(body, DOMAIN, "d.hddl", problem=PROBLEM).directives
    assert spec.phrase(()) == "(at truck-0 south)"


def test_directives_for_another_domain_are_refused():
    with pytest.raises(HDDLError, match="directives 'd' are for domain 'rover', not 'trucks'"):
        read_directives("(define (directives d) (:domain rover))", DOMAIN, "d.hddl")
