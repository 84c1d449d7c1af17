"""Directive conflicts: the least-violating choice, hard against soft, by priority."""

from rhtn.rebel.conflicts import Candidate, hard_blockers, least_violating
from rhtn.rebel.directives import Directive

RED = Directive("avoid-red-zones", lambda s, a: False, hard=False, priority=1)
NOISE = Directive("avoid-noise", lambda s, a: False, hard=False, priority=3)
ENERGY = Directive("keep-energy", lambda s, a: False, hard=True, priority=9)


def test_a_clean_candidate_wins_on_score_ties_keep_order():
    choice = least_violating([
        Candidate(("up", 3), (RED,), 1),
        Candidate(("down", 3), (), 4),
        Candidate(("left", 3), (), 4),
    ])
    assert choice.candidate.action == ("down", 3) and choice.justification == ""


def test_when_every_move_breaks_something_the_lowest_priority_soft_one_is_broken():
    choice = least_violating([
        Candidate(("up", 3), (ENERGY,), 0),
        Candidate(("down", 3), (NOISE,), 1),
        Candidate(("left", 3), (RED,), 5),
    ])
    assert choice.candidate.action == ("left", 3)
    assert choice.justification == (
        "every alternative breaks a directive; left(3) breaks only soft avoid-red-zones "
        "(priority 1) and spares avoid-noise, keep-energy"
    )


def test_only_hard_violations_left_means_stop():
    candidates = [Candidate(("up", 3), (ENERGY,), 0), Candidate(("down", 3), (ENERGY, RED), 1)]
    assert least_violating(candidates) is None
    assert hard_blockers(candidates) == ["keep-energy"]
