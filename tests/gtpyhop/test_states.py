"""States, multigoals, and the fast deep copy actions are given."""

from __future__ import annotations

import copy

from rhtn.gtpyhop.states import Multigoal, State, copy_state


def blocks_state() -> State:
    return State("s0", pos={"a": "b", "b": "table"}, clear={"a": True, "b": False},
                 holding={"hand": False})


def test_copy_state_keeps_the_name_and_the_bindings():
    s = blocks_state()
    t = copy_state(s)
    assert t is not s and t.__name__ == "s0" and t == s
    assert type(t) is State


def test_mutating_a_copied_state_variable_leaves_the_original_alone():
    s = blocks_state()
    t = copy_state(s)
    t.pos["a"] = "hand"
    t.clear["b"] = True
    t.holding = {"hand": "a"}
    assert s.pos == {"a": "b", "b": "table"} and s.clear["b"] is False
    assert s.holding == {"hand": False}


def test_nested_containers_are_copied_all_the_way_down():
    s = State("s", stacks={"left": ["a", "b"], "right": []}, seen={"x": {1, 2}},
              route=(["p", "q"], "r"))
    t = copy_state(s)
    t.stacks["left"].append("c")
    t.seen["x"].add(3)
    t.route[0].append("z")
    assert s.stacks == {"left": ["a", "b"], "right": []}
    assert s.seen == {"x": {1, 2}}
    assert s.route == (["p", "q"], "r")


def test_a_tuple_of_atoms_is_shared_not_copied():
    key = ("a", 1)
    s = State("s", at={key: (3, 4)})
    t = copy_state(s)
    assert t.at[key] is s.at[key]


def test_aliasing_between_state_variables_survives_the_copy_like_deepcopy():
    shared = {"a": 1}
    s = State("s", first=shared, second=shared, box=[shared])
    t = copy_state(s)
    assert t.first is t.second is t.box[0]
    assert t.first is not shared
    reference = copy.deepcopy(s)
    assert reference.first is reference.second is reference.box[0]


def test_a_cyclic_structure_is_copied_without_looping():
    loop: list = ["head"]
    loop.append(loop)
    s = State("s", loop=loop)
    t = copy_state(s)
    assert t.loop[1] is t.loop and t.loop is not loop


class Robot:
    def __init__(self, at):
        self.at = at


def test_other_objects_in_a_state_go_through_deepcopy():
    s = State("s", robots={"r1": Robot([0, 0])})
    t = copy_state(s)
    t.robots["r1"].at[0] = 9
    assert s.robots["r1"].at == [0, 0]


def test_states_compare_by_bindings_not_by_name():
    assert State("x", loc={"a": 1}) == State("y", loc={"a": 1})
    assert State("x", loc={"a": 1}) != State("x", loc={"a": 2})
    assert State("x", loc={"a": 1}) != State("x", loc={"a": 1}, extra={})
    assert State("x") != Multigoal("x")


def test_state_copy_renames_unless_given_a_name():
    s = blocks_state()
    assert s.copy().__name__ == "s0_copy"
    assert s.copy().copy().__name__ == "s0_copy"
    assert s.copy("s1").__name__ == "s1"


def test_repr_and_str_read_like_gtpyhop():
    g = Multigoal("goal1", loc={"alice": "park"})
    assert str(g) == "<Multigoal goal1>"
    assert repr(g) == "Multigoal('goal1', loc={'alice': 'park'})"
    assert g.state_vars() == ["loc"]


def test_display_prints_each_state_variable(capsys):
    State("s", loc={"alice": "park"}).display("Now")
    out = capsys.readouterr().out
    assert "Now s:" in out and "- loc = {'alice': 'park'}" in out
