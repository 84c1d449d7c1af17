"""An HDDL world with events: the compiled planner sees the facts the world changes."""

from __future__ import annotations

from pathlib import Path

from rhtn.hddl.events import Change
from rhtn.hddl.world import load_world
from rhtn.htn.planner import seek_first_action, to_cells

TRUCKS = Path(__file__).parents[2] / "examples" / "hddl" / "trucks"


def world():
    return load_world(TRUCKS / "domain.hddl", TRUCKS / "problem.hddl",
                      TRUCKS / "directives.hddl", TRUCKS / "events.hddl")


def flood(*towns: str) -> list[Change]:
    return [Change(("flooded", (town,)), True) for town in towns]


def test_a_predicate_only_the_world_changes_stays_in_the_compiled_state():
    # No action changes `flooded`, so the compiler would bake it in as a constant; the
    # events change it, so the method leave-to-a-dry-town must see it change.
    w = world()
    leave = to_cells([w.compiled.ground(("leave", "truck-0", "depot"))])
    state, done = w.change(w.initial_state(), flood("north"))
    assert done == flood("north")
    found = seek_first_action(w.domain, state, leave)
    assert w.domain.format_task(found.action) == "drive(truck-0, depot, south)"
    state, _ = w.change(state, flood("south"))
    assert seek_first_action(w.domain, state, leave) is None


def test_a_change_that_changes_nothing_is_not_reported():
    w = world()
    state, _ = w.change(w.initial_state(), flood("north"))
    assert w.change(state, flood("north")) == (state, [])


def test_the_top_level_tasks_are_the_problem_s_own_one_by_one():
    w = world()
    assert [w.domain.format_task(t) for t in w.top_tasks()] == [
        "deliver(grain, harbour)", "deliver(tools, depot)"]
