"""The HDDL reader: the model it builds from a hand-written domain, and its error messages."""

from __future__ import annotations

from pathlib import Path

import pytest

from rhtn.hddl import HDDLError, parse_domain, read_problem
from rhtn.hddl.model import (
    TRUE,
    And,
    Atom,
    Equal,
    Exists,
    Forall,
    Imply,
    Literal,
    Not,
    Or,
    Parameter,
    Subtask,
)

# A courier walking between places with parcels: hand-written to use every construct the
# reader supports (type hierarchy, either, constants, or/imply/forall/exists, equality,
# method preconditions and constraints, :ordering out of order, :ordered-tasks, an :htn
# with :parameters, a goal).
FILES = Path(__file__).parent / "files"
DOMAIN = (FILES / "courier-domain.hddl").read_text()
PROBLEM = (FILES / "courier-problem.hddl").read_text()


def test_types_form_a_hierarchy_with_object_at_the_root():
    d = parse_domain(DOMAIN)
    assert d.name == "courier"
    assert d.types["depot"] == ("place",)
    assert d.types["parcel"] == ("item",)
    assert d.supertypes("depot") == {"depot", "place", "object"}
    assert d.constants == {"hq": "depot"}


def test_an_either_type_lists_its_alternatives():
    d = parse_domain(DOMAIN)
    assert d.predicates["at"].parameters == (
        Parameter("?x", ("parcel", "tool")), Parameter("?p", ("place",))
    )
    assert d.predicates["free"].parameters == ()


def test_names_are_case_insensitive_and_kept_lower_case():
    d = parse_domain(DOMAIN)
    assert "drop" in d.actions
    assert d.actions["drop"].precondition == And((Atom("here", ("?p",)),
                                                  Atom("holding", ("?x",))))


def test_action_precondition_is_a_formula_tree_and_effects_are_literals():
    pick = parse_domain(DOMAIN).actions["pick"]
    assert pick.parameters == (Parameter("?x", ("parcel",)), Parameter("?p", ("place",)))
    assert pick.precondition == And((
        Atom("here", ("?p",)),
        Atom("at", ("?x", "?p")),
        Or((Atom("free", ()), Atom("holding", ("?x",)))),
        Forall((Parameter("?y", ("parcel",)),),
               Imply(Atom("holding", ("?y",)), Equal("?y", "?x"))),
    ))
    assert pick.effects == (
        Literal(Atom("at", ("?x", "?p")), False),
        Literal(Atom("holding", ("?x",)), True),
        Literal(Atom("free", ()), False),
    )


def test_ordering_pairs_become_the_one_total_order_they_fix():
    (deliver, *_) = parse_domain(DOMAIN).methods
    assert deliver.name == "m-deliver"
    assert deliver.task == Subtask(None, "deliver", ("?x", "?to"))
    assert [(s.id, s.name, s.args) for s in deliver.subtasks] == [
        ("t1", "goto", ("?from",)),
        ("t2", "pick", ("?x", "?from")),
        ("t4", "goto", ("?to",)),
        ("t3", "drop", ("?x", "?to")),
    ]
    assert deliver.precondition == And((Atom("at", ("?x", "?from")), Not(Equal("?from", "?to"))))


def test_methods_keep_declaration_order_preconditions_and_constraints():
    d = parse_domain(DOMAIN)
    assert [m.name for m in d.methods_of("goto")] == ["m-goto-here", "m-goto-step"]
    here, step = d.methods_of("goto")
    assert here.subtasks == () and here.constraints == TRUE
    assert step.constraints == Not(Equal("?to", "?from"))
    assert [s.name for s in step.subtasks] == ["walk", "goto"]
    assert step.subtasks[0].id is None


def test_problem_objects_init_htn_with_parameters_and_goal():
    d = parse_domain(DOMAIN)
    p = read_problem(PROBLEM, d)
    assert p.name == "two-parcels" and p.domain_name == "courier"
    assert p.objects["hq"] == "depot" and p.objects["cart"] == "tool"
    assert Atom("at", ("p1", "b")) in p.init and len(p.init) == 11
    assert p.htn is not None
    assert p.htn.parameters == (Parameter("?where", ("place",)),)
    assert [(s.id, s.name, s.args) for s in p.htn.subtasks] == [
        ("t1", "deliver", ("p1", "c")), ("t2", "deliver", ("p2", "?where"))
    ]
    assert p.goal == And((
        Atom("at", ("p2", "hq")),
        Exists((Parameter("?p", ("parcel",)),), Atom("at", ("?p", "c"))),
    ))


def test_lines_of_constructs_are_recorded():
    d = parse_domain(DOMAIN)
    lines = DOMAIN.splitlines()
    assert "(:action walk" in lines[d.actions["walk"].line - 1]
    assert "(:method m-deliver" in lines[d.methods[0].line - 1]


# -- errors -----------------------------------------------------------------------------


def bad_domain(old: str, new: str) -> str:
    assert old in DOMAIN
    return DOMAIN.replace(old, new, 1)


def error_of(text: str, problem: str | None = None) -> HDDLError:
    with pytest.raises(HDDLError) as info:
        d = parse_domain(text, "courier.hddl")
        if problem is not None:
            read_problem(problem, d, "p.hddl")
    return info.value


def test_syntax_error_names_file_line_column_and_what_was_expected():
    text = bad_domain("(:task goto :parameters (?to - place))", "(:task goto :params (?to))")
    err = error_of(text)
    line = next(i for i, s in enumerate(text.splitlines(), 1) if ":params" in s)
    col = text.splitlines()[line - 1].index(":params") + 1
    assert (err.filename, err.line, err.column) == ("courier.hddl", line, col)
    assert str(err) == (f"courier.hddl:{line}:{col}: expected ':parameters' in task 'goto', "
                        f"found ':params'")


def test_unclosed_domain_says_the_end_of_the_file_was_found():
    err = error_of(DOMAIN.rstrip()[:-1].rstrip()[:-1])
    assert "found the end of the file" in str(err)


def test_undeclared_predicate_names_the_construct_and_line():
    text = bad_domain("(holding ?x) (not (free))", "(carrying ?x) (not (free))")
    err = error_of(text)
    line = next(i for i, s in enumerate(text.splitlines(), 1) if "carrying" in s)
    assert str(err) == (f"courier.hddl:{line}: action 'pick', effect: undeclared predicate "
                        f"'carrying'")


def test_undeclared_type_is_refused():
    err = error_of(bad_domain("(:task goto :parameters (?to - place))",
                              "(:task goto :parameters (?to - city))"))
    assert "task 'goto': parameter ?to has the undeclared type 'city'" in str(err)


def test_undeclared_constant_in_a_precondition_is_refused():
    err = error_of(bad_domain("(here ?to)", "(here home)"))
    assert "method 'm-goto-here', precondition: 'home' is not a declared constant" in str(err)


def test_undeclared_task_in_a_method_is_refused():
    err = error_of(bad_domain("(and (walk ?from ?via) (goto ?to))",
                              "(and (hop ?from ?via) (goto ?to))"))
    assert "method 'm-goto-step', subtask: undeclared task 'hop'" in str(err)


def test_a_method_for_an_undeclared_task_is_refused():
    err = error_of(bad_domain(":task (goto ?to)\n    :precondition (here ?to)",
                              ":task (go ?to)\n    :precondition (here ?to)"))
    assert "method 'm-goto-here': its :task 'go' is undeclared" in str(err)


def test_wrong_number_of_arguments_is_refused():
    err = error_of(bad_domain("(road ?from ?to))\n    :effect", "(road ?from))\n    :effect"))
    assert "action 'walk', precondition: (road ...) has 1 arguments; predicate 'road' takes 2" \
        in str(err)


def test_unbound_variable_in_an_effect_names_the_action():
    err = error_of(bad_domain("(and (not (here ?from)) (here ?to))",
                              "(and (not (here ?from)) (here ?elsewhere))"))
    assert "action 'walk', effect: variable ?elsewhere is not bound" in str(err)


def test_partial_order_is_refused_naming_the_method():
    err = error_of(bad_domain("(and (< t4 t3) (< t1 t2) (< t2 t4))", "(and (< t4 t3) (< t1 t2))"))
    assert "method 'm-deliver': its :ordering is a partial order" in str(err)
    assert "only totally ordered HDDL is supported" in str(err)


def test_conditional_effects_are_refused():
    err = error_of(bad_domain("(and (at ?x ?p) (not (holding ?x)) (free))",
                              "(and (at ?x ?p) (when (free) (not (holding ?x))))"))
    assert "conditional effects (when ...) are not supported" in str(err)


def test_numeric_effects_are_refused():
    err = error_of(bad_domain("(and (at ?x ?p) (not (holding ?x)) (free))",
                              "(and (at ?x ?p) (increase (total-cost) 1))"))
    assert "numeric effects (increase ...) are not supported" in str(err)


def test_undeclared_object_in_the_problem_is_refused():
    err = error_of(DOMAIN, PROBLEM.replace("(at p1 b)", "(at p9 b)"))
    assert err.filename == "p.hddl"
    assert ":init: 'p9' is not a declared constant or object" in str(err)


def test_undeclared_task_in_the_problem_htn_is_refused():
    err = error_of(DOMAIN, PROBLEM.replace("(deliver p1 c)", "(send p1 c)"))
    assert ":htn, subtask: undeclared task 'send'" in str(err)


def test_undeclared_object_type_in_the_problem_is_refused():
    err = error_of(DOMAIN, PROBLEM.replace("cart - tool", "cart - wagon"))
    assert "object 'cart' has the undeclared type 'wagon'" in str(err)
