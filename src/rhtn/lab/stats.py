"""Means with Student-t confidence intervals, and the slope of a trend with its interval.

The 95% interval of a mean of ``n`` episodes is ``mean +- t(0.975, n-1) * s / sqrt(n)``
with ``s`` the sample standard deviation (divisor ``n - 1``). The episodes of one cell
are independent draws, and n is 100 in the paper's grid, where t and normal intervals
nearly agree; t keeps small test grids honest.

Edge cases: one episode gives no estimate of the spread, so its interval is undefined
(NaN bounds; the CSV writes them empty, the figures draw no band). Zero variance gives
an interval of width zero, which is what the formula says: every episode agreed. An
interval is clipped to the values the measure can take (:func:`rhtn.lab.measures.
measure_bounds`): no mean of 4.9 goals of 5 gets an interval reaching 5.01.

The t quantile is computed here, without SciPy: the exact distribution function of
Student's t for whole degrees of freedom (Abramowitz and Stegun 26.7.3 and 26.7.4) is
inverted by bisection; above 1000 degrees of freedom the Cornish-Fisher expansion around
the normal quantile is exact to far below print precision.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from statistics import NormalDist
from typing import Any

from rhtn.lab.measures import measure_bounds

# Above this many degrees of freedom the series of the exact CDF gets long and the
# Cornish-Fisher expansion is already exact to ~1e-13.
_EXACT_DF_LIMIT = 1000


def _t_central_mass(t: float, df: int) -> float:
    """P(|T| <= t) for Student's t with ``df`` degrees of freedom (A&S 26.7.3-4)."""
    theta = math.atan(t / math.sqrt(df))
    sin, cos2 = math.sin(theta), math.cos(theta) ** 2
    if df % 2 == 0:
        # sin(theta) * (1 + 1/2 cos^2 + 1*3/(2*4) cos^4 + ... up to cos^(df-2))
        term = total = 1.0
        for k in range(1, df // 2):
            term *= (2 * k - 1) / (2 * k) * cos2
            total += term
        return sin * total
    if df == 1:
        return 2 * theta / math.pi
    # 2/pi * (theta + sin * (cos + 2/3 cos^3 + ... up to cos^(df-2)))
    term = math.cos(theta)
    total = term
    for k in range(1, (df - 1) // 2):
        term *= (2 * k) / (2 * k + 1) * cos2
        total += term
    return 2 / math.pi * (theta + sin * total)


def t_quantile(confidence: float, df: int) -> float:
    """The two-sided critical value ``t`` with P(|T| <= t) = ``confidence`` for ``df`` d.o.f.

    ``t_quantile(0.95, 4)`` is 2.776445..., the ``t(0.975, 4)`` of the tables.
    """
    if not 0 < confidence < 1:
        raise ValueError(f"confidence must lie in (0, 1), got {confidence}")
    if df < 1 or int(df) != df:
        raise ValueError(f"degrees of freedom must be a whole number >= 1, got {df}")
    df = int(df)
    z = NormalDist().inv_cdf((1 + confidence) / 2)
    if df > _EXACT_DF_LIMIT:
        # Cornish-Fisher expansion of the t quantile in powers of 1/df.
        return (
            z
            + (z**3 + z) / (4 * df)
            + (5 * z**5 + 16 * z**3 + 3 * z) / (96 * df**2)
            + (3 * z**7 + 19 * z**5 + 17 * z**3 - 15 * z) / (384 * df**3)
            + (79 * z**9 + 776 * z**7 + 1482 * z**5 - 1920 * z**3 - 945 * z) / (92160 * df**4)
        )
    low, high = z, 2 * z
    while _t_central_mass(high, df) < confidence:  # t quantiles lie above the normal one
        high *= 2
    for _ in range(200):
        mid = (low + high) / 2
        if _t_central_mass(mid, df) < confidence:
            low = mid
        else:
            high = mid
        if high - low <= 1e-13 * high:
            break
    return (low + high) / 2


@dataclass(frozen=True, slots=True)
class Summary:
    """The mean of ``n`` values and its confidence interval ``[ci_low, ci_high]``.

    The bounds are NaN when ``n`` is 1 (no spread can be estimated from one value).
    """

    mean: float
    ci_low: float
    ci_high: float
    n: int
    sd: float = math.nan
    """The sample standard deviation (NaN when unknown or when ``n`` is 1)."""

    @property
    def half_width(self) -> float:
        """Half the width of the interval (NaN when it is undefined)."""
        return (self.ci_high - self.ci_low) / 2


def mean_ci(
    values: Sequence[float],
    confidence: float = 0.95,
    bounds: tuple[float, float] = (-math.inf, math.inf),
) -> Summary:
    """The mean of ``values`` with its Student-t ``confidence`` interval.

    The interval is clipped to ``bounds``, the least and greatest values the measure can
    take (a mean cannot lie outside them, so neither can a sensible interval).

    Raises:
        ValueError: ``values`` is empty.
    """
    n = len(values)
    if n == 0:
        raise ValueError("the mean of no values is undefined")
    mean = math.fsum(values) / n
    if n == 1:
        return Summary(mean, math.nan, math.nan, 1)
    variance = math.fsum((v - mean) ** 2 for v in values) / (n - 1)
    half = t_quantile(confidence, n - 1) * math.sqrt(variance / n)
    low, high = bounds
    return Summary(mean, max(low, mean - half), min(high, mean + half), n, math.sqrt(variance))


def pooled_ci(summaries: Sequence[Summary], confidence: float = 0.95) -> Summary:
    """The mean of every value behind ``summaries`` together, with its t interval.

    Each summary's spread is its ``sd``; a summary without one (made by hand) is read
    back from its interval's half width, which assumes that interval was not clipped.

    >>> a, b = mean_ci([0, 1, 1, 0]), mean_ci([1, 1, 1, 0])
    >>> pooled = pooled_ci([a, b])
    >>> pooled.mean, pooled.n, pooled == mean_ci([0, 1, 1, 0, 1, 1, 1, 0])
    (0.625, 8, True)
    """
    total = sum(s.n for s in summaries)
    if total == 0:
        raise ValueError("the mean of no values is undefined")
    mean = math.fsum(s.mean * s.n for s in summaries) / total
    if total == 1:
        return Summary(mean, math.nan, math.nan, 1)
    squares = math.fsum(
        (s.n - 1) * _sd(s, confidence) ** 2 + s.n * (s.mean - mean) ** 2 for s in summaries
    )
    sd = math.sqrt(squares / (total - 1))
    half = t_quantile(confidence, total - 1) * sd / math.sqrt(total)
    return Summary(mean, mean - half, mean + half, total, sd)


def _sd(s: Summary, confidence: float) -> float:
    """``s``'s standard deviation: its own, or read back from its interval (0 when n = 1)."""
    if s.n < 2:
        return 0.0
    if not math.isnan(s.sd):
        return s.sd
    return s.half_width / t_quantile(confidence, s.n - 1) * math.sqrt(s.n)


@dataclass(frozen=True, slots=True)
class Slope:
    """The least-squares slope of y on x with its confidence interval, from ``n`` points."""

    slope: float
    ci_low: float
    ci_high: float
    n: int


def slope_ci(xs: Sequence[float], ys: Sequence[float], confidence: float = 0.95) -> Slope:
    """The ordinary least-squares slope of ``ys`` on ``xs`` with its t interval (df = n - 2).

    With two points the slope is exact but its interval undefined (NaN bounds); with
    points that fit a line exactly the interval has width zero.

    Raises:
        ValueError: fewer than two points, unequal lengths, or all ``xs`` equal.
    """
    n = len(xs)
    if n != len(ys):
        raise ValueError(f"{n} x values but {len(ys)} y values")
    if n < 2:
        raise ValueError("a slope needs at least two points")
    mx, my = math.fsum(xs) / n, math.fsum(ys) / n
    sxx = math.fsum((x - mx) ** 2 for x in xs)
    if sxx == 0:
        raise ValueError("a slope needs at least two different x values")
    slope = math.fsum((x - mx) * (y - my) for x, y in zip(xs, ys, strict=True)) / sxx
    if n == 2:
        return Slope(slope, math.nan, math.nan, n)
    intercept = my - slope * mx
    residual = math.fsum((y - intercept - slope * x) ** 2 for x, y in zip(xs, ys, strict=True))
    half = t_quantile(confidence, n - 2) * math.sqrt(residual / (n - 2) / sxx)
    return Slope(slope, slope - half, slope + half, n)


@dataclass(frozen=True, slots=True)
class Cell:
    """The summary of one measure of one (world, agent, p) over its episodes."""

    world: str
    agent: str
    p: str
    measure: str
    summary: Summary


def summarise(
    rows: Sequence[Mapping[str, Any]],
    measures: Callable[[str], Sequence[str]],
    confidence: float = 0.95,
    bounds: Callable[[str, str], tuple[float, float]] = measure_bounds,
) -> list[Cell]:
    """Mean and interval of every measure per (world, agent, p) of store rows.

    ``measures(world)`` names the measures of a world, ``bounds(world, measure)`` the
    values a measure can take, which clip its intervals. Rows are grouped by their
    ``world``, ``agent`` and ``p`` (canonical text); a measure a row lacks (NULL) is left
    out of that cell. Cells come sorted by world, agent, p, then measure order.
    """
    groups: dict[tuple[str, str, str], list[Mapping[str, Any]]] = {}
    for row in rows:
        groups.setdefault((row["world"], row["agent"], row["p"]), []).append(row)
    cells = []
    for (world, agent, p), members in sorted(
        groups.items(), key=lambda item: (item[0][0], item[0][1], float(item[0][2]))
    ):
        for measure in measures(world):
            values = [float(r[measure]) for r in members if r.get(measure) is not None]
            if values:
                summary = mean_ci(values, confidence, bounds(world, measure))
                cells.append(Cell(world, agent, p, measure, summary))
    return cells
