"""The report of a results directory: ``REPORT.md``, ``summary.csv`` and the figures.

Everything is read back from ``DIR/results.sqlite``, so the report describes exactly the
episodes stored, whichever sweeps produced them. When ``DIR`` holds replicate seed sets
(:mod:`rhtn.lab.replicates`), every claim is also tested on each, and the claims table
says in how many it holds; the figures and tables show replicate 0.
"""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from rhtn.lab.ablation import misses_section
from rhtn.lab.cells import load_cells
from rhtn.lab.claims import CLAIMS, FAILS, HOLDS, UNTESTED, Verdict, check_claims
from rhtn.lab.figures import FIGURES_DIR, figure_name, plot_figures
from rhtn.lab.measures import measure_label, measures_of, world_title
from rhtn.lab.replicates import Tally, replicate_verdicts, reproduced_at, tally
from rhtn.lab.stats import Cell
from rhtn.lab.store import RESULTS_FILE
from rhtn.worlds.variants import PAPER_VARIANTS

#: The columns of ``summary.csv``, in order.
SUMMARY_COLUMNS: tuple[str, ...] = (
    "world",
    "agent",
    "p",
    "measure",
    "mean",
    "ci_low",
    "ci_high",
    "n",
)
REPORT_FILE = "REPORT.md"
SUMMARY_FILE = "summary.csv"


@dataclass(frozen=True)
class ReportFiles:
    """The files a report wrote, the claims' verdicts on replicate 0, and their tallies
    over every replicate (one replicate when the directory holds no others)."""

    report: Path
    summary: Path
    figures: tuple[Path, ...]
    verdicts: tuple[Verdict, ...]
    tallies: tuple[Tally, ...] = ()

    def headline(self) -> str:
        """Both counts: the claims that hold on replicate 0, and those reproduced."""
        return headline(self.verdicts, self.tallies)


def headline(verdicts: Sequence[Verdict], tallies: Sequence[Tally]) -> str:
    """``"9 of 21 claims hold on replicate 0; 8 of 21 are reproduced (...)"``."""
    holding = sum(v.status == HOLDS for v in verdicts)
    replicates = tallies[0].replicates if tallies else 1
    reproduced = sum(t.reproduced for t in tallies)
    need = reproduced_at(replicates)
    return (
        f"{holding} of the {len(verdicts)} claims hold on replicate 0 (the paper's seed "
        f"set); {reproduced} of {len(verdicts)} are reproduced: they hold in at least "
        f"{need} of the {replicates} replicate{'' if replicates == 1 else 's'}"
    )


def draw_figures(directory: str | Path) -> list[Path]:
    """Draw the paper's figures of ``directory``'s results into ``directory/figures``."""
    cells, _, _, _ = load_cells(directory)
    return plot_figures(cells, Path(directory) / FIGURES_DIR)


def _number(x: float) -> str:
    """Full precision for the CSV; an undefined bound (n = 1) is an empty field."""
    return "" if math.isnan(x) else repr(float(x))


def write_summary_csv(cells: Sequence[Cell], path: str | Path) -> Path:
    """Write one line per (world, agent, p, measure) with its mean, 95% CI and n."""
    path = Path(path)
    with path.open("w", newline="", encoding="utf-8") as handle:
        writer = csv.writer(handle, lineterminator="\n")
        writer.writerow(SUMMARY_COLUMNS)
        for c in cells:
            s = c.summary
            writer.writerow(
                (c.world, c.agent, c.p, c.measure, _number(s.mean), _number(s.ci_low),
                 _number(s.ci_high), s.n)
            )  # fmt: skip
    return path


def _cell_text(cell: Cell | None) -> str:
    if cell is None:
        return "–"
    s = cell.summary
    if math.isnan(s.ci_low):
        return f"{s.mean:.3g} (n=1)"
    return f"{s.mean:.3g} [{s.ci_low:.3g}, {s.ci_high:.3g}]"


def _agents(cells: Sequence[Cell]) -> list[str]:
    present = {c.agent for c in cells}
    return [a for a in PAPER_VARIANTS if a in present] + sorted(present - set(PAPER_VARIANTS))


def _results_tables(cells: Sequence[Cell]) -> list[str]:
    lines: list[str] = []
    for world in dict.fromkeys(c.world for c in cells):
        world_cells = [c for c in cells if c.world == world]
        agents = _agents(world_cells)
        lines.append(f"### {world_title(world)}")
        lines.append("")
        for measure in measures_of(world):
            index = {(c.agent, c.p): c for c in world_cells if c.measure == measure}
            if not index:
                continue
            ps = sorted({p for _, p in index}, key=float)
            lines.append(f"**{measure_label(world, measure)}** (`{measure}`)")
            lines.append("")
            lines.append("| p | " + " | ".join(a.capitalize() for a in agents) + " |")
            lines.append("| ---: | " + " | ".join("---:" for _ in agents) + " |")
            for p in ps:
                row = " | ".join(_cell_text(index.get((a, p))) for a in agents)
                lines.append(f"| {p} | {row} |")
            lines.append("")
    return lines


def _claims_table(verdicts: Sequence[Verdict], tallies: Sequence[Tally]) -> list[str]:
    marks = {HOLDS: "holds", FAILS: "**does not hold**", UNTESTED: "not tested"}
    lines = [
        "| domain | measure | agent | paper | measured (replicate 0) | replicate 0 | "
        "replicates | why not (replicate 0) |",
        "| --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for v, t in zip(verdicts, tallies, strict=True):
        c = v.claim
        measured = v.measured.replace("|", "/") or "–"
        over = t.text() if t.reproduced else f"**{t.text()}**"
        lines.append(
            f"| {world_title(c.world)} | {c.measure} | {c.agent.capitalize()} | {c.paper} | "
            f"{measured} | {marks[v.status]} | {over} | {v.why} |"
        )
    return lines


def _readings_lines(configs: dict) -> list[str]:
    """The readings (docs/worlds.md) of each world as this directory's results were made."""
    from rhtn.worlds.readings import world_readings

    lines = []
    for world, (_, config) in configs.items():
        readings = world_readings(world)
        if not readings:
            continue
        parts = []
        for name, reading in readings.items():
            value = config.get(name, "not recorded")
            mark = "" if value == reading.default else " (not the default of docs/worlds.md)"
            parts.append(f"`{name}={_setting_text(value)}`{mark}")
        semantics = config.get("semantics", 1)
        lines.append(
            f"- {world_title(world)} readings of docs/worlds.md (worlds' semantics version "
            f"{semantics}): {', '.join(parts)}"
        )
    return lines


def _setting_text(value: object) -> str:
    """A setting as ``--set`` takes it: ``true``/``false`` for flags."""
    if isinstance(value, bool):
        return "true" if value else "false"
    return str(value)


def _configuration(
    directory: Path, configs: dict, meta: dict[str, str], cells: Sequence[Cell], episodes: int
) -> list[str]:
    lines = [
        # Relative to the report, which sits beside it: the directory may be moved.
        f"- results file: `{RESULTS_FILE}`, {episodes} episodes "
        f"(made by {meta.get('created_by', 'an unknown rhtn')})",
        f"- base seed: {meta.get('base_seed', 'not recorded')}; the episode with index k of "
        "a world uses one world seed for every agent and every p, a hash of (base seed, "
        "world, k)",
    ]
    for world, (config_hash, _config) in configs.items():
        world_cells = [c for c in cells if c.world == world]
        if not world_cells:
            lines.append(f"- {world_title(world)}: configuration {config_hash}, no episodes")
            continue
        ns = [c.summary.n for c in world_cells]
        ps = sorted({c.p for c in world_cells}, key=float)
        per_cell = f"{min(ns)}" if min(ns) == max(ns) else f"{min(ns)} to {max(ns)} (incomplete)"
        lines.append(
            f"- {world_title(world)}: agents {', '.join(_agents(world_cells))}; p in "
            f"{{{', '.join(ps)}}}; {per_cell} episodes per agent and p; configuration hash "
            f"`{config_hash}`"
        )
    lines += _readings_lines(configs)
    lines.append("")
    for world, (_, config) in configs.items():
        lines.append(f"<details><summary>{world_title(world)} configuration</summary>")
        lines.append("")
        lines.append("```json")
        lines.append(json.dumps(config, indent=2, sort_keys=True))
        lines.append("```")
        lines.append("")
        lines.append("</details>")
        lines.append("")
    return lines


def _replicates_line(directory: Path, meta: dict[str, str], replicates: int) -> str:
    if replicates == 1:
        return (
            "- replicates: 1 (this directory holds no other seed set; `rhtn reproduce "
            "--replicates R` adds them)"
        )
    base = meta.get("base_seed", "0")
    last = int(base) + replicates - 1 if base.isdigit() else "?"
    return (
        f"- replicates: {replicates} independent seed sets, replicate r with base seed "
        f"{base} + r ({base} to {last}); replicate 0 is this directory, the others are in "
        f"`{directory / 'replicates'}`; the figures and tables show replicate 0"
    )


def write_report(directory: str | Path, replicates: int | None = None) -> ReportFiles:
    """Write ``REPORT.md``, ``summary.csv`` and the figures of ``directory``'s results.

    ``replicates`` is how many replicate seed sets to test the claims on (default: every
    one the directory holds, :func:`rhtn.lab.replicates.found_replicates`).

    Raises:
        ResultsFileError: no usable results file in ``directory``, or a replicate made
            under another configuration than replicate 0.
    """
    from rhtn.version import __version__

    directory = Path(directory)
    cells, configs, meta, episodes = load_cells(directory)
    figures = plot_figures(cells, directory / FIGURES_DIR)
    summary = write_summary_csv(cells, directory / SUMMARY_FILE)
    verdicts = check_claims(cells)
    per_replicate = [verdicts, *replicate_verdicts(
        directory, replicates, worlds={w: h for w, (h, _) in configs.items()}, first=1
    )]
    tallies = tally(per_replicate)
    count = len(per_replicate)
    tested = [v for v in verdicts if v.status != UNTESTED]

    lines = [
        "# R-HTN reproduction report",
        "",
        f"Written by `rhtn report` (rhtn {__version__}) from the stored episodes; the "
        "experiment is the paper's Section 6 as docs/worlds.md fixes it.",
        "",
        "## Configuration",
        "",
        _replicates_line(directory, meta, count),
        *_configuration(directory, configs, meta, cells, episodes),
        "## The paper's claims against the measured values",
        "",
        f"**{headline(verdicts, tallies)}** ({len(verdicts) - len(tested)} of {len(CLAIMS)} "
        "not tested on replicate 0).",
        "",
        f"Each claim is tested on each of the {count} replicate seed set"
        f"{'' if count == 1 else 's'} on its own; it counts as reproduced when it holds in "
        f"at least four fifths of them, rounded up ({reproduced_at(count)} of {count}). "
        "Replicate 0 is the paper's own 100 episodes per point.",
        "",
        "How each claim is tested (fixed before any result was measured): a range holds "
        "when at every p the 95% confidence interval of the mean overlaps it; a bound "
        "when the 95% interval of the mean pooled over every p lies beyond it; "
        '"close to x" is the range x/1.25 to '
        'x·1.25; "0" means a mean of 0 at every p; a trend needs the 95% interval of '
        "the least-squares slope of the means over p on the claimed side of zero; "
        '"fewest", "lowest" and "highest" compare the means over all p with every '
        'other agent; "about half of X" and "about X\'s" need the ratio of those '
        "means within a factor 1.25 of 0.5 or 1.",
        "",
        *_claims_table(verdicts, tallies),
        "",
        *misses_section(directory, tallies, configs),
        "",
        "## Figures",
        "",
    ]
    for path in figures:
        world, _, measure = path.stem.partition("_")
        lines.append(f"![{world_title(world)}: {measure_label(world, measure)}]"
                     f"({FIGURES_DIR}/{path.name})")  # fmt: skip
        lines.append("")
    lines += [
        "## Mean and 95% confidence interval per agent and p",
        "",
        "Each cell: mean [95% CI] over the episodes of that agent and p. The interval is "
        "Student's t: mean ± t(0.975, n-1)·s/√n with s the sample standard deviation; "
        "a single episode has no interval. The same numbers, unrounded, are in "
        f"`{SUMMARY_FILE}`.",
        "",
        *_results_tables(cells),
    ]
    from rhtn.lab.extended import extended_section

    extra = extended_section(directory, figures_dir=FIGURES_DIR)
    if extra:
        lines += ["", *extra]
    report = directory / REPORT_FILE
    report.write_text("\n".join(lines).rstrip() + "\n", encoding="utf-8")
    return ReportFiles(report, summary, tuple(figures), tuple(verdicts), tuple(tallies))


__all__ = [
    "SUMMARY_COLUMNS",
    "ReportFiles",
    "draw_figures",
    "figure_name",
    "load_cells",
    "write_report",
    "write_summary_csv",
]
