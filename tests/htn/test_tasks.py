"""Tasks: the tuple contract and how tasks print."""

import pytest

from rhtn.errors import DomainError
from rhtn.htn.tasks import check_task, format_task, is_task


def test_a_task_is_a_tuple_with_a_string_name():
    assert is_task(("reach", 3, (1, 2)))
    assert not is_task(["reach", 3])
    assert not is_task(("",)[1:])


def test_check_task_says_where_a_bad_task_came_from():
    with pytest.raises(DomainError, match="the initial task list holds 'up'"):
        check_task("up", "the initial task list")


def test_tasks_print_the_way_the_paper_writes_them():
    assert format_task(("down", 3)) == "down(3)"
    assert format_task(("reach", 3, "pink")) == "reach(3, pink)"
