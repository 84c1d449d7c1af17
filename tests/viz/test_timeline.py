"""The timeline page of an online HDDL trace: what it shows, and that it escapes everything."""

from __future__ import annotations

import base64
import hashlib
import re

import pytest

from rhtn.rebel.trace import TraceError
from rhtn.viz.timeline import timeline_html

EPISODE = {"type": "episode", "version": 1, "world": "hddl", "domain": "trucks",
           "problem": "two-parcels", "agent": "adaptive", "seed": 1, "lookahead": 1,
           "directives": ["avoid-flooded"], "tasks": ["deliver(grain, harbour)"]}
REFUSAL = {
    "type": "decision", "tick": 1, "agent": "adaptive", "status": "acted",
    "action": ["drive", "t", "depot", "south"],
    "chain": [[["get-to", "t", "harbour"], "step-toward"], [["drive", "t", "depot", "south"],
                                                            None]],
    "events": [{"kind": "projected", "directive": "avoid-flooded",
                "witness": "t at north, which is flooded", "action": ["drive", "t", "depot",
                                                                      "north"],
                "response": "repaired", "replacement": ["drive", "t", "depot", "south"],
                "alternatives": [[["drive", "t", "depot", "north"], "avoid-flooded"],
                                 [["drive", "t", "depot", "south"], "safe"]],
                "note": "the 2nd alternative tried"}],
    "sentence": "agent adaptive refused drive(t, depot, north) <b>",
}


def test_a_refusal_shows_its_why_and_the_facts_the_events_changed():
    page = timeline_html([
        EPISODE,
        {"type": "tick", "tick": 0, "changed": [], "action": ["load", "t", "grain"]},
        {"type": "tick", "tick": 1, "changed": ["(flooded north)", "(not (flooded south))"],
         "action": ["drive", "t", "depot", "south"], "violating": False},
        REFUSAL,
        {"type": "measures", "achieved": 1},
    ])
    assert '<span class="fact">(flooded north)</span>' in page
    assert '<span class="fact off">(not (flooded south))</span>' in page
    assert "<summary>agent adaptive refused drive(t, depot, north) &lt;b&gt;</summary>" in page
    assert "<dt>alternatives tried</dt><dd>drive(t, depot, north): avoid-flooded; " \
           "drive(t, depot, south): safe</dd>" in page
    assert "<dt>by way of</dt><dd>get-to(t, harbour) [step-toward] &gt; " \
           "drive(t, depot, south)</dd>" in page
    assert "<td>achieved</td><td>1</td>" in page
    assert "<script" not in page


def test_the_page_allows_only_its_own_style():
    page = timeline_html([EPISODE, {"type": "tick", "tick": 0, "changed": []}])
    style = re.search(r"<style>(.*?)</style>", page, re.S).group(1)
    digest = base64.b64encode(hashlib.sha256(style.encode()).digest()).decode()
    assert f"default-src 'none'; style-src 'sha256-{digest}'" in page


def test_a_grid_world_s_trace_is_refused():
    with pytest.raises(TraceError, match="needs an online HDDL trace"):
        timeline_html([{"type": "episode", "domain": "oreschu"}])
