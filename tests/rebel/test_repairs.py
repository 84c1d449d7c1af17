"""What repairs may return, and how it is checked."""

import pytest

import rhtn
from rhtn.rebel.repairs import Abandon, Repair, as_response, replace_first


def test_a_plain_task_list_becomes_a_repair():
    assert as_response([("left", 3)], "r") == Repair((("left", 3),))


def test_none_means_abandon():
    assert as_response(None, "r") == Abandon()


def test_anything_else_is_refused_with_the_repairs_name():
    with pytest.raises(rhtn.DomainError, match="oreschu.repair_effect returned 42"):
        as_response(42, "oreschu.repair_effect")


def test_a_repair_with_a_malformed_task_is_refused():
    with pytest.raises(rhtn.DomainError, match="returned by r holds"):
        as_response(Repair([["left", 3]]), "r")


def test_repair_stores_its_tasks_as_a_tuple():
    assert Repair([("a",)]).tasks == (("a",),)


def test_replace_first_swaps_the_blocked_action():
    assert replace_first([("down", 3), ("reach", 3, "pink")], ("left", 3)) == (
        ("left", 3), ("reach", 3, "pink"),
    )
