"""Beyond the paper: every agent variant and option on the paper's grid, same seeds.

``rhtn reproduce --extended`` runs, after the paper's experiment, the *arms* of
:data:`ARMS` on the paper's grid (both worlds, p = 0, 0.05, ..., 0.5, 100 episodes each,
the same world seeds as the paper's agents):

- ``base``: every variant (:data:`rhtn.worlds.variants.VARIANTS`, plugins' included) in
  the paper's worlds;
- ``lookahead-3``: the careful variants looking three actions ahead;
- ``wind-0.1``: every variant with wind q = 0.1 (:mod:`rhtn.worlds.wind`).

Each arm is an ordinary results directory, ``DIR/extended/<arm>/results.sqlite``: one
configuration per world, its hash covering the world's settings and the agents'
options, so rows of different options can never be mixed. The report compares, episode
by episode (same world seed, same p), every variant of the base arm with the paper's Adaptive, and
every variant of another arm with itself in the base arm: the paired difference and its
95% Student-t interval.

Decision time is not deterministic, so it is kept out of the stored rows (which must be
identical on every backend): a separate timed pass (:func:`time_decisions`) plays
:data:`TIMED_EPISODES` episodes per p of each (arm, world, variant) serially in this
process with ``run_episode(..., timed=True)`` and writes ``DIR/extended/timing.json``;
the report reads the mean time per decision from there.
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Any

from rhtn.errors import ConfigError
from rhtn.lab.grid import PAPER_EPISODES, PAPER_PROBABILITIES, Grid, world_seed
from rhtn.lab.measures import measure_label, measures_of, world_title
from rhtn.lab.stats import Cell, Summary, mean_ci, summarise
from rhtn.lab.store import ResultsStore
from rhtn.worlds.registry import PAPER_WORLDS, WORLDS
from rhtn.worlds.variants import ADAPTIVE, ADAPTIVE_PLAN, EXTENDED, VARIANTS, careful_variants

#: The folder of the extended results inside a results directory.
EXTENDED_DIR = "extended"
#: The file of the timed pass inside it.
TIMING_FILE = "timing.json"
#: Episodes per p (and per arm, world and variant) of the timed pass.
TIMED_EPISODES = 10

#: The variant every other of the base arm is compared with.
REFERENCE = ADAPTIVE.name
#: The variant the expectations are about, and what it is expected to beat.
CHALLENGER = ADAPTIVE_PLAN.name


@dataclass(frozen=True)
class Arm:
    """One arm of the extended experiment: which variants, with which options.

    Attributes:
        label: the arm's folder name under ``DIR/extended``.
        title: how the report names it.
        chosen: the variants it runs; None (default) for every registered variant, or
            every careful one with ``careful_only``, read from the registry when asked
            (:attr:`agents`), so that defining the arms loads no plugin.
        lookahead: the agents' lookahead.
        wind: the worlds' wind.
        careful_only: with ``chosen`` None, only the variants that heed directives.
    """

    label: str
    title: str
    chosen: tuple[str, ...] | None = None
    lookahead: int = 1
    wind: float = 0.0
    careful_only: bool = False

    @property
    def agents(self) -> tuple[str, ...]:
        """The variants it runs, in the registry's order."""
        if self.chosen is not None:
            return self.chosen
        return careful_variants() if self.careful_only else tuple(VARIANTS)

    def runs_in(self, world: str) -> bool:
        """True when ``world`` has every world setting the arm changes (a world without
        wind, such as a plugin's, sits the wind arm out rather than run it windless)."""
        from rhtn.worlds.registry import world_named

        settings = world_named(world).config.field_names()
        return all(name in settings for name in self.overrides() if name != "lookahead")

    def overrides(self) -> dict[str, Any]:
        """The episode keywords of this arm (none at the paper's values)."""
        options: dict[str, Any] = {}
        if self.lookahead != 1:
            options["lookahead"] = self.lookahead
        if self.wind:
            options["wind"] = self.wind
        return options


#: The arms, in the order the report shows them; ``base`` first (the others compare to it).
ARMS: tuple[Arm, ...] = (
    Arm("base", "the paper's worlds"),
    Arm("lookahead-3", "lookahead 3", lookahead=3, careful_only=True),
    Arm("wind-0.1", "wind q = 0.1", wind=0.1),
)


def arm_grid(arm: Arm, base_seed: int = 0, *, worlds: Sequence[str] = PAPER_WORLDS,
             probabilities: Sequence[float] = PAPER_PROBABILITIES,
             episodes: int = PAPER_EPISODES) -> Grid:
    """The grid of ``arm``: the paper's grid (by default) with the arm's variants."""
    return Grid(tuple(worlds), arm.agents, tuple(probabilities), episodes, base_seed)


def _arm_grids(arms: Sequence[Arm], base_seed: int,
               grid_of: Callable[[Arm, int], Grid]) -> Iterator[tuple[Arm, Grid]]:
    """Each arm with its grid, less the worlds it does not run in (:meth:`Arm.runs_in`).

    Raises :class:`ConfigError` for an arm that runs in no world of its grid.
    """
    for arm in arms:
        grid = grid_of(arm, base_seed)
        worlds = tuple(w for w in grid.worlds if arm.runs_in(w))
        if not worlds:
            raise ConfigError(
                f"the arm {arm.label} runs in none of the worlds {', '.join(grid.worlds)}: "
                f"none has the settings {', '.join(arm.overrides())}; leave the arm out"
            )
        yield arm, dataclasses.replace(grid, worlds=worlds)


def run_extended(
    out: str | Path,
    base_seed: int = 0,
    *,
    arms: Sequence[Arm] = ARMS,
    grid_of: Callable[[Arm, int], Grid] | None = None,
    stream: IO[str] | None = None,
    **sweep_options: Any,
) -> list[Any]:
    """Sweep every arm into ``out/extended/<label>``; returns each arm's SweepResult.

    ``grid_of(arm, base_seed)`` gives an arm's grid (default :func:`arm_grid`, the
    paper's grid);
    ``sweep_options`` go to :func:`rhtn.lab.sweep.run_sweep` (backend, workers, ...).
    Resumable like any sweep: what is stored is not run again.
    """
    from rhtn.lab.sweep import run_sweep

    grid_of = grid_of or arm_grid  # looked up now, so a test can put a small grid in
    results = []
    for arm, grid in _arm_grids(arms, base_seed, grid_of):
        overrides = {world: arm.overrides() for world in grid.worlds}
        results.append(run_sweep(grid, Path(out) / EXTENDED_DIR / arm.label,
                                 overrides=overrides, stream=stream, **sweep_options))
    return results


def time_decisions(
    out: str | Path,
    base_seed: int = 0,
    *,
    arms: Sequence[Arm] = ARMS,
    grid_of: Callable[[Arm, int], Grid] | None = None,
    episodes: int = TIMED_EPISODES,
) -> Path:
    """The timed pass: mean wall-clock time per decision, written to ``timing.json``.

    For each arm, world and variant, the first ``episodes`` world seeds of the arm's grid
    at every p of it, played serially here with ``timed=True``; the time counts the
    agents' ``decide`` calls only (not the simulator). It varies with the machine and
    its load, which is why it lives outside the results store.
    """
    from rhtn.worlds.episode import run_episode

    grid_of = grid_of or arm_grid
    table: dict[str, Any] = {"episodes_per_p": episodes, "cpus": os.cpu_count(), "arms": {}}
    for arm, grid in _arm_grids(arms, base_seed, grid_of):
        per_world: dict[str, Any] = {}
        for world in grid.worlds:
            seeds = [world_seed(base_seed, world, k) for k in range(min(episodes,
                                                                         grid.episodes))]
            per_agent: dict[str, Any] = {}
            for agent in arm.agents:
                seconds = 0.0
                count = 0
                for p in grid.probabilities:
                    for seed in seeds:
                        result = run_episode(world, agent, p, seed, timed=True,
                                             **arm.overrides())
                        seconds += result["decision_seconds"]
                        count += result["decision_count"]
                per_agent[agent] = {
                    "decisions": count,
                    "episodes": len(seeds) * len(grid.probabilities),
                    "us_per_decision": 1e6 * seconds / count if count else None,
                }
            per_world[world] = per_agent
        table["arms"][arm.label] = per_world
    path = Path(out) / EXTENDED_DIR / TIMING_FILE
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(table, indent=2, sort_keys=True) + "\n", encoding="utf-8")
    return path


# -- the report ----------------------------------------------------------------------


@dataclass(frozen=True)
class Difference:
    """A paired difference over the same episodes: ``agent`` minus ``against``."""

    against: str
    summary: Summary


def _paired(
    rows: Sequence[Mapping[str, Any]], reference: Sequence[Mapping[str, Any]], measure: str
) -> Summary | None:
    """Mean and 95% CI of ``row - reference row`` over the episodes both have."""
    ref = {(r["world"], r["p"], r["episode"]): r for r in reference}
    diffs = []
    for row in rows:
        other = ref.get((row["world"], row["p"], row["episode"]))
        if other is not None and row.get(measure) is not None and other.get(measure) is not None:
            diffs.append(float(row[measure]) - float(other[measure]))
    return mean_ci(diffs) if diffs else None


def load_arms(directory: str | Path, arms: Sequence[Arm] = ARMS) -> dict[str, list[dict]]:
    """The stored rows of every arm found under ``directory/extended``, by arm label."""
    found: dict[str, list[dict]] = {}
    for arm in arms:
        folder = Path(directory) / EXTENDED_DIR / arm.label
        if (folder / "results.sqlite").exists():
            with ResultsStore.open(folder) as store:
                found[arm.label] = store.rows()
    return found


def _format(summary: Summary | None, signed: bool = False) -> str:
    if summary is None:
        return "–"
    sign = "+" if signed else ""
    if math.isnan(summary.ci_low):
        return f"{summary.mean:{sign}.3g}"
    return f"{summary.mean:{sign}.3g} [{summary.ci_low:{sign}.3g}, {summary.ci_high:{sign}.3g}]"


def _select(rows: Sequence[dict], world: str, agent: str) -> list[dict]:
    return [r for r in rows if r["world"] == world and r["agent"] == agent]


def _worlds(found: Mapping[str, list[dict]]) -> list[str]:
    """The worlds of the rows found, in the registry's order (the paper's first), then any other."""
    present = {row["world"] for rows in found.values() for row in rows}
    ordered = [world for world in WORLDS if world in present]
    return ordered + sorted(present - set(ordered))


def _timing(directory: Path) -> dict[str, Any]:
    path = directory / EXTENDED_DIR / TIMING_FILE
    if not path.exists():
        return {}
    try:
        return json.loads(path.read_text(encoding="utf-8")).get("arms", {})
    except (OSError, json.JSONDecodeError):
        return {}


def extended_section(
    directory: str | Path, arms: Sequence[Arm] = ARMS, figures_dir: str = "figures"
) -> list[str]:
    """The report's "Beyond the paper" section, and its figures under ``figures/extended*``.

    Empty when ``directory`` holds no extended results.
    """
    from rhtn.lab.figures import plot_figures

    directory = Path(directory)
    found = load_arms(directory, arms)
    if not found:
        return []
    timing = _timing(directory)
    by_label = {arm.label: arm for arm in arms}
    base = found.get("base", [])
    lines = [
        "## Beyond the paper",
        "",
        "Written from `rhtn reproduce --extended`: the agent variants and options beyond the "
        f"paper ({', '.join(f'`{name}`' for name in EXTENDED)}, lookahead, wind) on the "
        "paper's grid, with "
        "the paper's world seeds. Each cell: the mean over every p and episode [95% CI], "
        "then, in parentheses, the paired difference against the reference named in the "
        "row [95% CI], episode by episode (same world seed, same p). In the base arm the "
        "reference is the paper's Adaptive; in any other arm it is the same variant in the "
        "base arm, so the difference is what the option does to that variant. Decision "
        "time is the mean wall-clock time of one `decide` call, measured in a separate "
        f"serial pass over {TIMED_EPISODES} episodes per p (`{EXTENDED_DIR}/{TIMING_FILE}`), "
        "not in the stored rows, which must be identical on every backend.",
        "",
    ]
    for world in _worlds(found):
        measures = measures_of(world)
        lines.append(f"### {world_title(world)}")
        lines.append("")
        head = ["arm", "variant", *[measure_label(world, m) for m in measures],
                "decision time (µs)", "against"]
        lines.append("| " + " | ".join(head) + " |")
        lines.append("| " + " | ".join(["---"] * 2 + ["---:"] * (len(head) - 3) + ["---"]) + " |")
        for arm in arms:
            rows = found.get(arm.label)
            if not rows:
                continue
            for agent in arm.agents:
                mine = _select(rows, world, agent)
                if not mine:
                    continue
                is_reference = arm.label == "base" and agent == REFERENCE
                if arm.label == "base":
                    against, reference = REFERENCE, _select(base, world, REFERENCE)
                else:
                    against, reference = f"{agent}, base", _select(base, world, agent)
                cells = []
                for measure in measures:
                    values = [float(r[measure]) for r in mine if r.get(measure) is not None]
                    text = _format(mean_ci(values)) if values else "–"
                    if reference and not is_reference:
                        text += f" ({_format(_paired(mine, reference, measure), signed=True)})"
                    cells.append(text)
                us = timing.get(arm.label, {}).get(world, {}).get(agent, {}).get(
                    "us_per_decision")
                cells.append("–" if us is None else f"{us:.0f}")
                shown_against = "–" if is_reference else against
                lines.append(f"| {by_label[arm.label].title} | {agent} | "
                             + " | ".join(cells) + f" | {shown_against} |")
        lines.append("")
    lines += _expectations(found)
    lines += _wind_sentences(found)
    lines += ["### Figures", ""]
    for arm in arms:
        rows = found.get(arm.label)
        if not rows:
            continue
        folder = f"{figures_dir}/{EXTENDED_DIR}-{arm.label}"
        summaries: list[Cell] = summarise(rows, measures_of)
        for path in plot_figures(summaries, directory / folder, subtitle=arm.title):
            world, _, measure = path.stem.partition("_")
            lines.append(f"![{world_title(world)}, {arm.title}: {measure_label(world, measure)}]"
                         f"({folder}/{path.name})")
            lines.append("")
    return lines


def _expectations(found: Mapping[str, list[dict]]) -> list[str]:
    """The issue's expectations, each checked by a rule fixed before any result existed.

    "more" / "lower" hold when the paired 95% interval lies entirely on that side of 0,
    fail when it lies entirely on the other side, and are "not shown" otherwise; "zero"
    holds when no episode has any.
    """
    base = found.get("base", [])
    if not base:
        return []
    lines = ["### Expectations", "",
             f"Stated before measuring: `{CHALLENGER}` reaches more goals at lower "
             "penalty than greedy Adaptive, with zero D-discrepancies; and every careful "
             "variant incurs no D-discrepancy, under wind too. Rule: \"more\" and \"lower\" "
             "hold when the paired 95% interval of the difference lies entirely on that side "
             "of zero, do not hold when it lies entirely on the other side, and are not "
             "shown otherwise; \"zero\" holds when no episode has any.", "",
             "| world | expectation | measured | verdict |", "| --- | --- | --- | --- |"]
    for world in _worlds(found):
        plan = _select(base, world, CHALLENGER)
        greedy = _select(base, world, REFERENCE)
        info = WORLDS.get(world)
        if not plan or not greedy or info is None:
            continue
        # Every score of the world, in its order (the paper's: goals and penalty, goals
        # and gold), as fixed by the registry before any result existed.
        checks = [(m.key, m.score, f"{'more' if m.score > 0 else 'lower'} {m.key} than "
                   f"{REFERENCE}") for m in info.measures if m.score]
        for measure, side, words in checks:
            diff = _paired(plan, greedy, measure)
            assert diff is not None
            low, high = diff.ci_low, diff.ci_high
            holds, fails = (low > 0, high < 0) if side > 0 else (high < 0, low > 0)
            verdict = "holds" if holds else "**does not hold**" if fails else "not shown"
            # The same difference without respawns and with them: the two regimes differ.
            split = []
            for name, keep in (("p = 0", lambda r: float(r["p"]) == 0),
                               ("p > 0", lambda r: float(r["p"]) > 0)):
                part = _paired([r for r in plan if keep(r)], greedy, measure)
                if part is not None:
                    split.append(f"{name}: {_format(part, signed=True)}")
            lines.append(f"| {world_title(world)} | {CHALLENGER}: {words} | Δ "
                         f"{_format(diff, signed=True)}; {'; '.join(split)} | {verdict} |")
        episodes = 0
        offenders = []
        for label, rows in found.items():
            for agent in careful_variants():
                mine = _select(rows, world, agent)
                episodes += len(mine)
                total = sum(int(r["discrepancies"]) for r in mine)
                if total:
                    offenders.append(f"{agent} ({label}): {total}")
        verdict = "**does not hold**" if offenders else "holds"
        measured = "; ".join(offenders) if offenders else f"0 in {episodes} episodes"
        lines.append(f"| {world_title(world)} | every careful variant, every arm: zero "
                     f"D-discrepancies | {measured} | {verdict} |")
    lines.append("")
    return lines


def _wind_sentences(found: Mapping[str, list[dict]]) -> list[str]:
    """What wind does to each variant, in words read off the paired differences."""
    base, windy = found.get("base", []), found.get("wind-0.1", [])
    if not base or not windy:
        return []
    lines = ["### What wind does", ""]
    for world in _worlds(found):
        measures = measures_of(world)
        for agent in VARIANTS:
            mine, reference = _select(windy, world, agent), _select(base, world, agent)
            if not mine or not reference:
                continue
            parts = []
            for measure in measures:
                values = [float(r[measure]) for r in mine]
                before = [float(r[measure]) for r in reference]
                diff = _paired(mine, reference, measure)
                assert diff is not None
                parts.append(f"{measure} {sum(values) / len(values):.3g} against "
                             f"{sum(before) / len(before):.3g} without wind "
                             f"(Δ {_format(diff, signed=True)})")
            lines.append(f"- {world_title(world)}, {agent}: " + "; ".join(parts) + ".")
    lines.append("")
    return lines
