"""Decisions and their events: sentences and JSON."""

import json

from rhtn.rebel.decision import Decision, DirectiveEvent


def red_event(**changes):
    fields = dict(
        kind="projected", directive="avoid-red-zones", witness=7,
        violation="it would enter red zone 7", action=("down", 3), response="repaired",
        replacement=("left", 3), alternatives=((("left", 3), 9), (("up", 3), 11)),
        note="9 steps from pink instead of 11",
    )
    fields.update(changes)
    return DirectiveEvent(**fields)


def test_repaired_decision_reads_like_the_paper():
    decision = Decision(3, "acted", ("left", 3), (), (red_event(),))
    assert decision.sentence() == (
        "agent 3 refused down(3): it would enter red zone 7 (projected D-discrepancy); "
        "took left(3) instead, 9 steps from pink instead of 11"
    )


def test_abandoned_decision_says_why():
    event = red_event(response="abandoned", replacement=None, note="no safe move: boxed in")
    decision = Decision(3, "abandoned", None, (), (event,))
    assert decision.sentence().endswith("; abandoned its task: no safe move: boxed in")
    assert decision.refused and not decision.overridden


def test_plain_action_names_the_task_it_serves():
    chain = ((("reach", 3, "pink"), "navigate_distant"), (("down", 3), None))
    decision = Decision(3, "acted", ("down", 3), chain)
    assert decision.sentence() == "agent 3 did down(3) for reach(3, pink)"


def test_custom_task_formatter_is_used_in_sentences():
    decision = Decision(3, "acted", ("left", 3), (), (red_event(),))
    text = decision.sentence(lambda t: t[0].upper())
    assert "refused DOWN" in text and "took LEFT instead" in text


def test_decision_to_dict_is_json_with_its_sentence():
    decision = Decision(3, "acted", ("left", 3), (), (red_event(),), tick=4, task=("reach", 3))
    record = json.loads(json.dumps(decision.to_dict()))
    assert record["type"] == "decision" and record["tick"] == 4
    assert record["action"] == ["left", 3]
    assert record["events"][0]["replacement"] == ["left", 3]
    assert record["events"][0]["alternatives"][0] == [["left", 3], 9]
    assert record["sentence"].startswith("agent 3 refused down(3)")


def test_idle_and_failed_decisions_have_sentences():
    assert Decision(1, "idle", None).sentence() == "agent 1 has nothing to do"
    failed = Decision(None, "failed", None, task=("reach", 1))
    assert failed.sentence() == (
        "the agent found no applicable decomposition for reach(1) and dropped it"
    )
