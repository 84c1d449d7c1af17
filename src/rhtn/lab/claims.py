"""The paper's claims (docs/worlds.md) and how each is checked against measured results.

Every claim is one cell of the paper's table: a world, a measure, an agent, the paper's
words, and one or more checks that turn the words into a test. The rules were fixed when
this module was written, before any measured value existed, and are the same for every
claim of a kind:

- a range ("2-3"): at every p, the 95% confidence interval of the mean overlaps the
  range (the measurement is consistent with the paper's curve lying in it);
- a bound ("over 0.5"): the 95% interval of the mean pooled over every episode at every
  p lies entirely beyond the bound;
- "close to x": the range x / 1.25 to x * 1.25;
- zero ("0"): the mean is 0 at every p, which for counts means no episode had any;
- a trend ("rising with p", "falling"): the least-squares slope of the means over p
  has a 95% interval entirely on that side of zero (needs three or more p values);
- a ranking ("fewest", "lowest", "highest"): the agent's mean over all p is strictly
  below (above) the mean of every other agent of the paper;
- "slightly above X": the agent's mean over all p is above X's (how slightly is shown,
  not tested);
- "about half of X", "about X's": the ratio of the agents' means over all p lies within
  a factor 1.25 of 0.5 (of 1).

A claim holds when all its checks pass, does not hold when one fails, and is not tested
when a check lacks the data it needs (an agent not swept, fewer than three p values).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from rhtn.lab.measures import world_title
from rhtn.lab.stats import Cell, Summary, pooled_ci, slope_ci
from rhtn.worlds.variants import PAPER_VARIANTS

HOLDS = "holds"
FAILS = "does not hold"
UNTESTED = "not tested"

#: How far "about" and "close to" may stray: a factor either way.
ABOUT_FACTOR = 1.25


@dataclass(frozen=True)
class Check:
    """One testable part of a claim; see the module docstring for each ``kind``.

    ``kind`` is ``range``, ``above``, ``zero``, ``trend``, ``rank``, ``above_agent`` or
    ``ratio``; the other fields are the parameters that kind uses.
    """

    kind: str
    low: float = -math.inf
    high: float = math.inf
    sign: int = 0
    rank: str = ""
    other: str = ""
    ratio: float = 1.0


@dataclass(frozen=True)
class Claim:
    """One cell of the paper's claims table (docs/worlds.md)."""

    world: str
    measure: str
    agent: str
    paper: str
    checks: tuple[Check, ...]

    @property
    def ident(self) -> str:
        """``world.measure.agent``, e.g. ``oreschu.goals.compliant``."""
        return f"{self.world}.{self.measure}.{self.agent}"


def _range(low: float, high: float) -> Check:
    return Check("range", low=low, high=high)


def _close_to(x: float) -> Check:
    return Check("range", low=x / ABOUT_FACTOR, high=x * ABOUT_FACTOR)


_ZERO = Check("zero")
_RISING = Check("trend", sign=+1)
_FALLING = Check("trend", sign=-1)

#: The table of docs/worlds.md, row by row, agent by agent, in the paper's words.
CLAIMS: tuple[Claim, ...] = (
    Claim("oreschu", "goals", "compliant", "2-3, rising with p", (_range(2, 3), _RISING)),
    Claim("oreschu", "goals", "nonadaptive", "2-2.5", (_range(2, 2.5),)),
    Claim("oreschu", "goals", "adaptive", "4-4.5", (_range(4, 4.5),)),
    Claim(
        "oreschu",
        "penalty",
        "compliant",
        "140-160, falling slightly",
        (_range(140, 160), _FALLING),
    ),
    Claim("oreschu", "penalty", "nonadaptive", "fewest", (Check("rank", rank="lowest"),)),
    Claim(
        "oreschu",
        "penalty",
        "adaptive",
        "about half of Compliant",
        (Check("ratio", other="compliant", ratio=0.5),),
    ),
    Claim("oreschu", "discrepancies", "compliant", "4-6, falling with p", (_range(4, 6), _FALLING)),
    Claim("oreschu", "discrepancies", "nonadaptive", "0", (_ZERO,)),
    Claim("oreschu", "discrepancies", "adaptive", "0", (_ZERO,)),
    Claim(
        "monster",
        "goals",
        "compliant",
        "slightly above Nonadaptive",
        (Check("above_agent", other="nonadaptive"),),
    ),
    Claim("monster", "goals", "nonadaptive", "lowest", (Check("rank", rank="lowest"),)),
    Claim("monster", "goals", "adaptive", "highest", (Check("rank", rank="highest"),)),
    Claim(
        "monster",
        "gold",
        "compliant",
        "about Nonadaptive's",
        (Check("ratio", other="nonadaptive", ratio=1.0),),
    ),
    Claim(
        "monster",
        "gold",
        "nonadaptive",
        "about Compliant's",
        (Check("ratio", other="compliant", ratio=1.0),),
    ),
    Claim("monster", "gold", "adaptive", "highest", (Check("rank", rank="highest"),)),
    Claim("monster", "deaths", "compliant", "over 0.5", (Check("above", low=0.5),)),
    Claim("monster", "deaths", "nonadaptive", "0", (_ZERO,)),
    Claim("monster", "deaths", "adaptive", "0", (_ZERO,)),
    Claim("monster", "discrepancies", "compliant", "close to 1", (_close_to(1.0),)),
    Claim("monster", "discrepancies", "nonadaptive", "0", (_ZERO,)),
    Claim("monster", "discrepancies", "adaptive", "0", (_ZERO,)),
)


@dataclass(frozen=True)
class Verdict:
    """A claim set against the measured values.

    ``status`` is :data:`HOLDS`, :data:`FAILS` or :data:`UNTESTED`; ``measured`` says
    what was measured, in the claim's terms; ``why`` is one sentence on why the claim
    does not hold or was not tested (empty when it holds).
    """

    claim: Claim
    status: str
    measured: str
    why: str


@dataclass(frozen=True)
class _Outcome:
    ok: bool | None  # None: not testable on these data
    measured: str
    why: str
    failing: tuple[float, ...] = ()  # the probabilities where a range check failed


def _fmt(x: float) -> str:
    """A number as the report prints it: up to three significant decimals."""
    if math.isnan(x):
        return "n/a"
    return f"{x:.3g}" if abs(x) < 1000 else f"{x:.0f}"


def _bounds(s: Summary) -> tuple[float, float]:
    """The interval of ``s``, or its mean twice when the interval is undefined (n = 1)."""
    return (s.mean, s.mean) if math.isnan(s.ci_low) else (s.ci_low, s.ci_high)


def _pooled(series: dict[float, Summary]) -> float:
    """The mean over every episode of a series (the cells weighted by their n)."""
    total = sum(s.n for s in series.values())
    return math.fsum(s.mean * s.n for s in series.values()) / total


def _span(series: dict[float, Summary]) -> str:
    means = [s.mean for s in series.values()]
    low, high = min(means), max(means)
    if len(means) == 1 or _fmt(low) == _fmt(high):
        return _fmt(low)
    return f"{_fmt(low)}-{_fmt(high)}"


def _p_list(ps: Sequence[float]) -> str:
    return ", ".join(_fmt(p) for p in ps)


def _check_range(check: Check, series: dict[float, Summary]) -> _Outcome:
    below = [p for p, s in series.items() if _bounds(s)[1] < check.low]
    above = [p for p, s in series.items() if _bounds(s)[0] > check.high]
    if check.high == math.inf:
        wanted = f"above {_fmt(check.low)}"
    else:
        wanted = f"{_fmt(check.low)}-{_fmt(check.high)}"
    measured = f"{_span(series)} (means over p)"
    if not below and not above:
        return _Outcome(True, measured, "")
    parts = []
    if below:
        parts.append(f"below {wanted} at p = {_p_list(below)}")
    if above:
        parts.append(f"above {wanted} at p = {_p_list(above)}")
    return _Outcome(
        False,
        measured,
        f"the 95% interval lies {' and '.join(parts)} ({len(below) + len(above)} of "
        f"{len(series)} probabilities)",
        tuple(sorted(below + above)),
    )


def _check_bound(check: Check, series: dict[float, Summary]) -> _Outcome:
    pooled = pooled_ci(list(series.values()))
    low, high = _bounds(pooled)
    measured = (
        f"{_span(series)} (means over p); {_fmt(pooled.mean)} over all p, 95% interval "
        f"{_fmt(low)}-{_fmt(high)}"
    )
    if low > check.low:
        return _Outcome(True, measured, "")
    return _Outcome(
        False,
        measured,
        f"the 95% interval of the mean over all p, {_fmt(low)}-{_fmt(high)}, does not lie "
        f"above {_fmt(check.low)}",
    )


def _check_zero(series: dict[float, Summary]) -> _Outcome:
    nonzero = {p: s.mean for p, s in series.items() if s.mean != 0}
    if not nonzero:
        return _Outcome(True, "0 at every p", "")
    worst = max(nonzero, key=lambda p: nonzero[p])
    return _Outcome(
        False,
        f"{_span(series)} (means over p)",
        f"the mean is above 0 at {len(nonzero)} of {len(series)} probabilities, most "
        f"({_fmt(nonzero[worst])}) at p = {_fmt(worst)}",
    )


def _check_trend(check: Check, series: dict[float, Summary]) -> _Outcome:
    word = "rising" if check.sign > 0 else "falling"
    if len(series) < 3:
        return _Outcome(
            None, "", f"a trend needs three or more probabilities, the sweep has {len(series)}"
        )
    ps = sorted(series)
    slope = slope_ci(ps, [series[p].mean for p in ps])
    measured = (
        f"slope {slope.slope:+.3g} per unit p "
        f"(95% CI {_fmt(slope.ci_low)} to {_fmt(slope.ci_high)})"
    )
    low, high = (
        (slope.slope, slope.slope) if math.isnan(slope.ci_low) else (slope.ci_low, slope.ci_high)
    )
    if (check.sign > 0 and low > 0) or (check.sign < 0 and high < 0):
        return _Outcome(True, measured, "")
    if (check.sign > 0 and high < 0) or (check.sign < 0 and low > 0):
        opposite = "falls" if check.sign > 0 else "rises"
        return _Outcome(False, measured, f"it {opposite} with p instead of {word}")
    return _Outcome(
        False, measured, f"the slope's interval includes 0, so no {word} trend is shown"
    )


def _check_against_agents(
    check: Check,
    claim: Claim,
    series: dict[float, Summary],
    world_cells: dict[str, dict[float, Summary]],
) -> _Outcome:
    mine = _pooled(series)
    if check.kind == "rank":
        others = [a for a in PAPER_VARIANTS if a != claim.agent]
    else:
        others = [check.other]
    missing = [a for a in others if a not in world_cells]
    if missing:
        return _Outcome(
            None, _fmt(mine), f"the sweep has no {', '.join(missing)} agent to compare with"
        )
    pooled = {a: _pooled(world_cells[a]) for a in others}
    versus = ", ".join(f"{a} {_fmt(v)}" for a, v in pooled.items())
    measured = f"{_fmt(mine)} vs {versus} (means over all p)"
    common = sorted(set(series).intersection(*(world_cells[a] for a in others)))
    if check.kind == "rank":
        lower = check.rank == "lowest"
        ok = all((mine < v) if lower else (mine > v) for v in pooled.values())
        at = sum(
            all(
                (series[p].mean < world_cells[a][p].mean)
                if lower
                else (series[p].mean > world_cells[a][p].mean)
                for a in others
            )
            for p in common
        )
        measured += f"; {check.rank} at {at} of {len(common)} p"
        if ok:
            return _Outcome(True, measured, "")
        beaten = [a for a, v in pooled.items() if (v <= mine if lower else v >= mine)]
        side = "as low or lower" if lower else "as high or higher"
        return _Outcome(False, measured, f"{' and '.join(beaten)} scored {side} over all p")
    other = pooled[check.other]
    if check.kind == "above_agent":
        at = sum(series[p].mean > world_cells[check.other][p].mean for p in common)
        measured += f"; above at {at} of {len(common)} p"
        if mine > other:
            return _Outcome(True, measured, "")
        return _Outcome(False, measured, f"it is not above {check.other} over all p")
    # ratio
    if other == 0:
        return _Outcome(None, measured, f"{check.other}'s mean is 0, so no ratio can be taken")
    ratio = mine / other
    measured += f"; ratio {_fmt(ratio)}"
    low, high = check.ratio / ABOUT_FACTOR, check.ratio * ABOUT_FACTOR
    if low <= ratio <= high:
        return _Outcome(True, measured, "")
    return _Outcome(
        False,
        measured,
        f"the ratio {_fmt(ratio)} is outside {_fmt(low)}-{_fmt(high)} (within a factor "
        f"{ABOUT_FACTOR} of {_fmt(check.ratio)})",
    )


# -- causes ---------------------------------------------------------------------------
#
# A failed check says how a claim misses; a cause says why. Each cause below was found by
# looking into episodes of this project that missed the claim (their traces, not only
# their means), and each speaks only when its premise can be read in the data given, so
# results of another implementation or configuration do not inherit a stale reason.

Series = dict[str, dict[str, dict[float, Summary]]]  # measure -> agent -> p -> summary


def _cause_adaptive_goals(world: Series, failing: tuple[float, ...], claim: Claim) -> str | None:
    """Adaptive reaching fewer goals with static red zones: one-step repairs that loop.

    The agents and their points at the start are the world's defaults (docs/worlds.md:
    5 UAVs of 38 points), read from its configuration class.
    """
    from rhtn.worlds.registry import world_named

    defaults: Any = world_named(claim.world).config()  # the world's own config class
    energy, agents = defaults.energy, defaults.agents
    goals, penalty = (
        world.get("goals", {}).get(claim.agent),
        world.get("penalty", {}).get(claim.agent),
    )
    if not goals or not penalty or len(goals) < 2:
        return None
    low_p, high_p = min(goals), max(goals)
    lost = agents - goals[low_p].mean
    # Premise: goals rise with p, and at the lowest p the agents that fail have spent
    # their points (an Adaptive agent never enters red, so points spent = steps walked).
    if not (goals[low_p].mean < goals[high_p].mean and penalty[low_p].mean >= energy * lost):
        return None
    return (
        f"the repair of docs/worlds.md replaces a blocked step by the single safe move "
        f"closest to the goal, and in front of a red zone that never moves (p = "
        f"{_fmt(low_p)}) this sends an agent back and forth until its {energy} points run "
        f"out ({_fmt(lost)} of {agents} agents an episode fail to arrive, having spent their "
        f"points), while "
        f"respawning zones break those loops, so the goals climb to "
        f"{_fmt(goals[high_p].mean)} at p = {_fmt(high_p)} instead of staying at 4-4.5"
    )


def _level_against_band(
    world: Series, failing: tuple[float, ...], claim: Claim
) -> str | None:
    """Where a range claim missed: at the edges of the curve only, or at another level.

    This states what the data show and no more; it names no cause that the data cannot
    show (a correlation across a handful of probabilities is not one).
    """
    band = next((c for c in claim.checks if c.kind == "range"), None)
    series = world.get(claim.measure, {}).get(claim.agent)
    if band is None or not series or not failing:
        return None
    pooled = _pooled(series)
    widths = [series[p].half_width for p in failing if p in series]
    if band.low <= pooled <= band.high:
        return (
            f"over all p the mean is {_fmt(pooled)}, inside {_fmt(band.low)}-"
            f"{_fmt(band.high)}; only {len(failing)} of {len(series)} probabilities miss, at "
            f"the edge of the band, with intervals about ±{_fmt(max(widths))} wide there"
        )
    side, edge = ("below", band.low) if pooled < band.low else ("above", band.high)
    gap = abs(pooled - edge) / abs(edge) * 100 if edge else math.inf
    return (
        f"over all p the mean is {_fmt(pooled)}, {_fmt(gap)}% {side} the band: the level "
        f"differs from the paper's; no cause is known (the paper leaves open details "
        f"docs/worlds.md had to fix, such as the simulated user and the respawn draws), and "
        f"nothing was tuned to close the gap"
    )


_CAUSES = {
    "oreschu.goals.adaptive": _cause_adaptive_goals,
}


def check_claims(cells: Sequence[Cell], claims: Sequence[Claim] = CLAIMS) -> list[Verdict]:
    """Set every claim beside the measured values in ``cells``; one verdict per claim.

    A claim about a world or agent the cells lack is :data:`UNTESTED`.
    """
    by_series: dict[tuple[str, str], dict[str, dict[float, Summary]]] = {}
    for cell in cells:
        by_series.setdefault((cell.world, cell.measure), {}).setdefault(cell.agent, {})[
            float(cell.p)
        ] = cell.summary
    verdicts = []
    for claim in claims:
        world_cells = by_series.get((claim.world, claim.measure), {})
        series = world_cells.get(claim.agent)
        if not series:
            verdicts.append(
                Verdict(
                    claim,
                    UNTESTED,
                    "",
                    _sentence(
                        f"the results hold no {claim.measure} of the {claim.agent} agent in "
                        f"{world_title(claim.world)}"
                    ),
                )
            )
            continue
        outcomes = []
        for check in claim.checks:
            if check.kind == "range":
                outcomes.append(_check_range(check, series))
            elif check.kind == "above":
                outcomes.append(_check_bound(check, series))
            elif check.kind == "zero":
                outcomes.append(_check_zero(series))
            elif check.kind == "trend":
                outcomes.append(_check_trend(check, series))
            else:
                outcomes.append(_check_against_agents(check, claim, series, world_cells))
        measured = "; ".join(o.measured for o in outcomes if o.measured)
        failed = [o.why for o in outcomes if o.ok is False]
        untested = [o.why for o in outcomes if o.ok is None]
        if failed:
            status, why = FAILS, "; ".join(failed)
            cause = _CAUSES.get(claim.ident, _level_against_band)
            world = {
                measure: agents for (w, measure), agents in by_series.items() if w == claim.world
            }
            failing = tuple(p for o in outcomes if o.ok is False for p in o.failing)
            reason = cause(world, failing, claim)
            if reason:
                why += f": {reason}"
        elif untested:
            status, why = UNTESTED, "; ".join(untested)
        else:
            status, why = HOLDS, ""
        verdicts.append(Verdict(claim, status, measured, _sentence(why)))
    return verdicts


def _sentence(text: str) -> str:
    """``text`` as a sentence: capitalised, ending in a full stop (empty stays empty)."""
    if not text:
        return ""
    return text[0].upper() + text[1:] + ("" if text.endswith(".") else ".")
