"""The invariant, over random event streams: a heeding agent never causes a violation.

Adaptive and Nonadaptive agents may end an action in a violating state (the world can
flood the town they stand in), but never in one that the action itself caused: every
action they take breaks nothing that was not already broken before it. Compliant ones
do cause violations, which shows the property can fail.
"""

from __future__ import annotations

from pathlib import Path

from hypothesis import given, settings
from hypothesis import strategies as st

import rhtn
from interpreted_hddl import Interpreted
from rhtn.hddl import parse_domain, read_problem
from rhtn.hddl.directives import read_directives
from rhtn.hddl.events import read_events
from rhtn.hddl.online import OnlineEpisode
from rhtn.hddl.world import HDDLWorld

TRUCKS = Path(__file__).parents[2] / "examples" / "hddl" / "trucks"
DOMAIN = parse_domain((TRUCKS / "domain.hddl").read_text(), "domain.hddl")
PROBLEM = read_problem((TRUCKS / "problem.hddl").read_text(), DOMAIN, "problem.hddl")
DIRECTIVES = read_directives((TRUCKS / "directives.hddl").read_text(), DOMAIN,
                             "directives.hddl", problem=PROBLEM)
TOWNS = ("depot", "north", "south", "harbour")

scheduled = st.lists(
    st.tuples(st.integers(0, 12), st.sampled_from(TOWNS), st.booleans()), max_size=6
)
probability = st.sampled_from((0.0, 0.05, 0.1, 0.3, 0.6))


def events_text(at: list[tuple[int, str, bool]], wet: float, dry: float) -> str:
    lines = [f"(at {t} {'(flooded ' + town + ')' if on else '(not (flooded ' + town + '))'})"
             for t, town, on in at]
    lines += [f"(each-tick {wet} (flooded ?l))", f"(each-tick {dry} (not (flooded ?l)))"]
    return "(define (events random) (:domain trucks)\n" + "\n".join(lines) + ")"


def caused_violations(policy: rhtn.Policy, text: str, seed: int, lookahead: int = 1) -> int:
    events = read_events(text, DOMAIN, PROBLEM, "events.hddl")
    world = HDDLWorld(DOMAIN, PROBLEM, Interpreted(DOMAIN, PROBLEM), DIRECTIVES, events)
    episode = OnlineEpisode(world, policy, seed=seed, max_ticks=40, lookahead=lookahead)
    return sum(tick.caused is not None for tick in episode.run())


@settings(max_examples=40, deadline=None)
@given(scheduled, probability, probability, st.integers(0, 2**16), st.integers(1, 2))
def test_heeding_agents_never_cause_a_violation(at, wet, dry, seed, lookahead):
    text = events_text(at, wet, dry)
    assert caused_violations(rhtn.Adaptive(), text, seed, lookahead) == 0
    assert caused_violations(rhtn.Nonadaptive(), text, seed, lookahead) == 0


def test_a_compliant_agent_does_cause_them():
    # North floods before the first move: the truck drives in on its way to the harbour
    # and again on its way back (it first goes the north way both times).
    text = events_text([(0, "north", True)], 0.0, 0.0)
    assert caused_violations(rhtn.Compliant(), text, seed=0) == 2
