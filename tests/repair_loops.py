"""An agent whose repair never settles, for the tests of RepairLoopError."""

from __future__ import annotations

import rhtn


def flip_agent(max_repairs: int) -> rhtn.Agent:
    """An Adaptive agent in a domain whose every repair returns a new, different task list.

    ``go(1)`` enters the state the directive forbids, and the repair answers with
    ``go(1)`` again followed by a fresh ``pad(n)``: the list changes every time and the
    violation stays, so one decision repairs until ``max_repairs`` runs out.
    """
    d = rhtn.Domain("flip")
    d.add_action(lambda s, x: x, name="go")
    d.directive("never")(lambda s, a: s == 1)
    flips = iter(range(10**6))
    d.repair_effect(lambda disc, s, tasks: [("go", 1), ("pad", next(flips))])
    d.repair_state(lambda disc, s, tasks: None)
    d.add_method("pad", lambda s, n: [])
    return rhtn.Agent(d, rhtn.Adaptive(), tasks=[("go", 1)], max_repairs=max_repairs)
