"""The ablation of docs/worlds.md's readings: the paper's grid once per reading, k of R per claim.

An *arm* is one configuration of the worlds: semantics version 2's defaults (``spec-v2``),
then one arm per value of every reading other than its default, changing that one
setting in every world where it applies (``step_order=vertical``), then semantics version 1's
values all together (``spec-v1``). Each arm runs the paper's grid on R replicate seed
sets (:mod:`rhtn.lab.replicates`) into ``OUT/<arm>/``, through :func:`rhtn.lab.sweep.
run_sweep`: the same store, resume, process pool, progress bar and Ray backend, so a
killed ablation resumes where it stopped.

Then :func:`write_ablation` writes ``ABLATION.md``, ``ablation.csv`` (one line per arm:
the pooled mean of every measure of every agent over all p and replicates, and k of R
for every claim) and ``ablation.png`` (arms as rows, claims as columns, colour k / R).
Nothing is tuned: every value of every reading is shown, and the defaults are docs/worlds.md's.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from rhtn.lab.claims import CLAIMS, Claim
from rhtn.lab.grid import PAPER_EPISODES, PAPER_PROBABILITIES, Grid
from rhtn.lab.measures import measures_of, world_title
from rhtn.lab.replicates import Tally, replicate_dir, replicate_verdicts, reproduced_at, tally
from rhtn.worlds.registry import PAPER_WORLDS, WORLDS
from rhtn.worlds.variants import PAPER_VARIANTS

ABLATION_FILE = "ABLATION.md"
CSV_FILE = "ablation.csv"
FIGURE_FILE = "ablation.png"
DEFAULTS = "spec-v2"
"""The arm of semantics version 2's defaults."""
V1 = "spec-v1"
"""The arm of semantics version 1's values, all together."""


@dataclass(frozen=True)
class Arm:
    """One configuration of the ablation.

    Attributes:
        name: ``spec-v2``, ``spec-v1`` or ``reading=value``.
        label: words for tables (``step order: vertical``).
        settings: per world, the settings changed from semantics v2's defaults; the worlds
            the arm runs are its keys (a reading of one world runs in that world only).
    """

    name: str
    label: str
    settings: Mapping[str, Mapping[str, Any]] = field(default_factory=dict)

    @property
    def worlds(self) -> tuple[str, ...]:
        """The worlds this arm runs."""
        return tuple(self.settings)

    @property
    def folder(self) -> str:
        """Its results folder inside the ablation directory."""
        return self.name.replace("=", "-")


def _text(value: object) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    return str(value)


def ablation_arms(worlds: Sequence[str] = PAPER_WORLDS) -> list[Arm]:
    """Semantics v2's defaults, an arm per non-default value of every reading, then semantics v1."""
    from rhtn.worlds.readings import READINGS, v1_settings, world_readings

    arms = [Arm(DEFAULTS, "semantics v2 defaults", {w: {} for w in worlds})]
    for reading in READINGS:
        applies = [w for w in worlds if reading.parameter(w)]
        for value in reading.values[1:] if applies else ():
            arms.append(Arm(
                f"{reading.name}={_text(value)}",
                f"{reading.label}: {_text(value)}",
                {w: {reading.worlds[w]: value} for w in applies},
            ))
    v1: dict[str, dict[str, Any]] = {}
    for w in worlds:
        defaults = {name: r.default for name, r in world_readings(w).items()}
        v1[w] = {k: v for k, v in v1_settings(w).items() if defaults[k] != v}
    arms.append(Arm(V1, "semantics v1, all its values", v1))
    return arms


def paper_world_grid(worlds: tuple[str, ...], base_seed: int) -> Grid:
    """The paper's grid (three agents, 11 p, 100 episodes) on ``worlds``."""
    return Grid(worlds, PAPER_VARIANTS, PAPER_PROBABILITIES, PAPER_EPISODES, base_seed)


def run_ablation(
    out: str | Path,
    *,
    worlds: Sequence[str] = PAPER_WORLDS,
    replicates: int = 5,
    base_seed: int = 0,
    grid: Callable[[tuple[str, ...], int], Grid] | None = None,
    on_done: Callable[[Arm, int, Any], None] | None = None,
    **options: Any,
) -> list[Arm]:
    """Sweep every arm's grid on every replicate into ``out/<arm>`` (resuming what is stored).

    ``grid(worlds, base_seed)`` is the grid of an arm (default :func:`paper_world_grid`);
    ``options`` go to :func:`rhtn.lab.sweep.run_sweep` (backend, workers, ray_address,
    chunk, stream); ``on_done(arm, r, result)`` follows each sweep. Returns the arms.
    """
    from rhtn.lab.replicates import check_replicates, run_replicates

    check_replicates(replicates)
    make_grid = grid or paper_world_grid
    arms = ablation_arms(worlds)
    for arm in arms:

        def done(r: int, result: Any, arm: Arm = arm) -> None:
            if on_done is not None:
                on_done(arm, r, result)

        def arm_grid(seed: int, arm: Arm = arm) -> Grid:
            return make_grid(arm.worlds, seed)

        run_replicates(
            arm_grid,
            Path(out) / arm.folder,
            replicates,
            base_seed=base_seed,
            on_done=done,
            overrides=arm.settings,
            **options,
        )
    return arms


@dataclass(frozen=True)
class ArmResult:
    """What one arm measured: the claims' tallies and the pooled means.

    ``means`` maps ``(world, measure, agent)`` to the mean over every episode of every p
    and replicate; ``tallies`` maps a claim's ident to its :class:`Tally` (claims of a
    world the arm does not run are absent).
    """

    arm: Arm
    replicates: int
    tallies: Mapping[str, Tally]
    means: Mapping[tuple[str, str, str], float]

    @property
    def reproduced(self) -> int:
        """How many of the claims it tested are reproduced."""
        return sum(t.reproduced for t in self.tallies.values())

    @property
    def tested(self) -> int:
        """How many claims it tested (those of its worlds)."""
        return len(self.tallies)


def arm_result(
    out: str | Path, arm: Arm, replicates: int, expected: int | None = None
) -> ArmResult:
    """Read one arm's replicates back from ``out/<arm>``.

    Raises:
        ResultsFileError: a replicate is missing, or holds fewer than ``expected``
            episodes (a sweep that was stopped).
    """
    from rhtn.lab.store import ResultsFileError, ResultsStore

    directory = Path(out) / arm.folder
    for r in range(replicates):
        with ResultsStore.open(replicate_dir(directory, r)) as store:
            held = store.count()
        if expected is not None and held < expected:
            raise ResultsFileError(
                f"{replicate_dir(directory, r)} holds {held} of {expected} episodes"
            )
    claims = [c for c in CLAIMS if c.world in arm.worlds]
    tallies = {t.claim.ident: t for t in tally(replicate_verdicts(directory, replicates, claims))}
    sums: dict[tuple[str, str, str], list[float]] = {}
    for r in range(replicates):
        with ResultsStore.open(replicate_dir(directory, r)) as store:
            rows = store.rows()
        for row in rows:
            for measure in measures_of(row["world"]):
                key = (row["world"], measure, row["agent"])
                total = sums.setdefault(key, [0.0, 0.0])
                total[0] += float(row[measure])
                total[1] += 1
    means = {key: s / n for key, (s, n) in sums.items() if n}
    return ArmResult(arm, replicates, tallies, means)


def measure_keys(worlds: Sequence[str] = PAPER_WORLDS) -> list[tuple[str, str, str]]:
    """Every (world, measure, agent) of the paper's worlds and agents, in figure order."""
    return [(w, m, a) for w in worlds for m in measures_of(w) for a in PAPER_VARIANTS]


def write_csv(results: Sequence[ArmResult], path: str | Path) -> Path:
    """``ablation.csv``: one line per arm, its pooled means and every claim's k (of R)."""
    path = Path(path)
    keys = measure_keys()
    with path.open("w", newline="", encoding="utf-8") as handle:
        writer = csv.writer(handle, lineterminator="\n")
        writer.writerow(
            ["arm", "replicates", "reproduced", "tested"]
            + [f"mean:{w}.{m}.{a}" for w, m, a in keys]
            + [f"k:{c.ident}" for c in CLAIMS]
        )
        for result in results:
            means = [result.means.get(k) for k in keys]
            ks = [result.tallies.get(c.ident) for c in CLAIMS]
            writer.writerow(
                [result.arm.name, result.replicates, result.reproduced, result.tested]
                + ["" if m is None else repr(m) for m in means]
                + ["" if t is None else t.holds for t in ks]
            )
    return path


def _initial(world: str) -> str:
    """A world's initial in the heat map: its title's first letter (O-RESCHU: ``O``)."""
    return world_title(world)[0]


def short_claim(claim: Claim) -> str:
    """A claim's column title: ``O goals A`` (world, measure, agent initials)."""
    info = WORLDS.get(claim.world)
    measure = claim.measure if info is None else info.measure(claim.measure).abbreviation
    return f"{_initial(claim.world)} {measure} {claim.agent[0].upper()}"


def _key_of_initials(claims: Sequence[Claim]) -> str:
    """What the initials stand for: ``O = O-RESCHU, M = MONSTER, C/N/A = agent``."""
    worlds = dict.fromkeys(c.world for c in claims)
    agents = dict.fromkeys(c.agent for c in claims)
    named = [f"{_initial(w)} = {world_title(w)}" for w in worlds]
    return ", ".join([*named, f"{'/'.join(a[0].upper() for a in agents)} = agent"])


def plot_heat_map(results: Sequence[ArmResult], path: str | Path) -> Path:
    """The heat map: arms as rows, claims as columns, colour k / R, each cell labelled k."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.colors import ListedColormap
    from matplotlib.figure import Figure

    path = Path(path)
    grid = [
        [
            math.nan if c.ident not in r.tallies else r.tallies[c.ident].holds / r.replicates
            for c in CLAIMS
        ]
        for r in results
    ]
    figure = Figure(figsize=(12.0, 0.42 * len(results) + 2.6), dpi=100)
    FigureCanvasAgg(figure)
    axes = figure.add_subplot()
    colours = ListedColormap(
        ["#d73027", "#fc8d59", "#fee08b", "#d9ef8b", "#91cf60", "#1a9850"]
    ).with_extremes(bad="#dddddd")
    image = axes.imshow(grid, cmap=colours, vmin=0.0, vmax=1.0, aspect="auto")
    for i, r in enumerate(results):
        for j, c in enumerate(CLAIMS):
            t = r.tallies.get(c.ident)
            axes.text(j, i, "n/a" if t is None else str(t.holds), ha="center", va="center",
                      fontsize=7)
    axes.set_xticks(range(len(CLAIMS)), [short_claim(c) for c in CLAIMS], rotation=60,
                    ha="right", fontsize=8)
    axes.set_yticks(range(len(results)), [r.arm.name for r in results], fontsize=8)
    replicates = results[0].replicates if results else 0
    axes.set_title(f"Claims held per reading: k of {replicates} replicates (colour k / R); "
                   f"{_key_of_initials(CLAIMS)}")
    figure.colorbar(image, ax=axes, label="k / R", fraction=0.025)
    figure.tight_layout()
    figure.savefig(path)
    return path


def _changes(result: ArmResult, baseline: ArmResult) -> str:
    """The claims whose reproduced status this arm flips against the defaults."""
    gained: list[str] = []
    lost: list[str] = []
    for ident, t in result.tallies.items():
        base = baseline.tallies.get(ident)
        if base is None or base.reproduced == t.reproduced:
            continue
        what = f"{ident} ({t.holds} of {t.replicates}, defaults {base.holds})"
        (gained if t.reproduced else lost).append(what)
    parts = []
    if gained:
        parts.append("reproduces " + ", ".join(gained))
    if lost:
        parts.append("loses " + ", ".join(lost))
    return "; ".join(parts) or "none"


def write_ablation(
    out: str | Path, replicates: int, worlds: Sequence[str] = PAPER_WORLDS,
    command: str = "rhtn ablate",
    grid: Callable[[tuple[str, ...], int], Grid] | None = None,
) -> tuple[Path, Path, Path, list[ArmResult]]:
    """Write ``ABLATION.md``, ``ablation.csv`` and ``ablation.png`` from the arms in ``out``.

    ``grid`` is the arms' grid, as for :func:`run_ablation`; an arm whose replicates do
    not all hold its whole grid is listed as not run yet.
    """
    from rhtn.lab.store import ResultsFileError

    out = Path(out)
    results = []
    missing = []
    make_grid = grid or paper_world_grid
    for arm in ablation_arms(worlds):
        try:
            results.append(arm_result(out, arm, replicates, len(make_grid(arm.worlds, 0))))
        except ResultsFileError:
            missing.append(arm.name)  # not run (yet): a killed ablation resumes
    if not results or results[0].arm.name != DEFAULTS:
        raise ResultsFileError(
            f"{out} holds no complete {DEFAULTS} arm of {replicates} replicates: run "
            f"rhtn ablate --out {out} first"
        )
    table = write_csv(results, out / CSV_FILE)
    figure = plot_heat_map(results, out / FIGURE_FILE)
    baseline = results[0]
    need = reproduced_at(replicates)
    lines = [
        "# Ablation of the readings of docs/worlds.md",
        "",
        f"Written by `{command}`. Each arm runs the paper's grid (three agents, 11 p, 100 "
        f"episodes per point) on {replicates} replicate seed sets (replicate r with base "
        f"seed r); a claim is reproduced when it holds in at least {need} of the "
        f"{replicates}. Every arm changes one reading from semantics v2's defaults in every "
        "world where it applies, except `spec-v1` (semantics v1's values together). Nothing "
        f"was tuned. The numbers are in `{CSV_FILE}`; the heat map is `{FIGURE_FILE}`.",
        "",
        *(
            [f"**Not run yet** (the ablation was stopped; rerun it to complete): "
             f"{', '.join(f'`{m}`' for m in missing)}.", ""]
            if missing else []
        ),
        f"![claims per reading]({FIGURE_FILE})",
        "",
        "## Claims reproduced per arm",
        "",
        "| arm | worlds | reproduced | against semantics v2's defaults |",
        "| --- | --- | ---: | --- |",
    ]
    for r in results:
        worlds_text = ", ".join(world_title(w) for w in r.arm.worlds)
        lines.append(
            f"| `{r.arm.name}` | {worlds_text} | {r.reproduced} of {r.tested} | "
            f"{'(the baseline)' if r is baseline else _changes(r, baseline)} |"
        )
    lines += [
        "",
        f"## k of {replicates} per claim",
        "",
        "| arm | " + " | ".join(short_claim(c) for c in CLAIMS) + " |",
        "| --- | " + " | ".join("---:" for _ in CLAIMS) + " |",
    ]
    for r in results:
        cells = [str(r.tallies[c.ident].holds) if c.ident in r.tallies else "–" for c in CLAIMS]
        lines.append(f"| `{r.arm.name}` | " + " | ".join(cells) + " |")
    for world in worlds:
        keys = measure_keys([world])
        lines += [
            "",
            f"## {world_title(world)}: pooled means over every p and replicate",
            "",
            "| arm | " + " | ".join(f"{m} {a[0].upper()}" for _, m, a in keys) + " |",
            "| --- | " + " | ".join("---:" for _ in keys) + " |",
        ]
        for r in results:
            if world not in r.arm.worlds:
                continue
            cells = [f"{r.means[k]:.3g}" if k in r.means else "–" for k in keys]
            lines.append(f"| `{r.arm.name}` | " + " | ".join(cells) + " |")
    report = out / ABLATION_FILE
    report.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return report, table, figure, results


# -- what the report says about its misses -----------------------------------------------


@dataclass(frozen=True)
class AblationTable:
    """The k of every claim in every arm, as read from an ``ablation.csv``.

    ``source`` says where it came from, for the report's sentence.
    """

    replicates: int
    ks: Mapping[str, Mapping[str, int]]  # arm -> claim ident -> k
    source: str

    def flips(self, ident: str) -> list[str]:
        """The arms (other than the defaults) in which claim ``ident`` is reproduced."""
        need = reproduced_at(self.replicates)
        return [
            arm for arm, ks in self.ks.items()
            if arm != DEFAULTS and ks.get(ident, -1) >= need
        ]


def read_table(path: str | Path, source: str) -> AblationTable:
    """An :class:`AblationTable` from an ``ablation.csv``."""
    ks: dict[str, dict[str, int]] = {}
    replicates = 0
    with Path(path).open(newline="", encoding="utf-8") as handle:
        for row in csv.DictReader(handle):
            replicates = int(row["replicates"])
            ks[row["arm"]] = {
                key[2:]: int(value) for key, value in row.items()
                if key.startswith("k:") and value != ""
            }
    return AblationTable(replicates, ks, source)


#: The ablation recorded with the package (``rhtn/lab/recorded_ablation.csv``, also shown
#: in ``docs/ablation.md``): read by reports of results with semantics v2's defaults when no
#: ablation was run beside them. It holds only for the semantics version it was made under.
RECORDED_FILE = "recorded_ablation.csv"
RECORDED_SEMANTICS = 2
RECORDED_NOTE = (
    "the ablation recorded in docs/ablation.md (`rhtn ablate`: the paper's grid, both "
    "worlds, 5 replicates, worlds' semantics version 2; not rerun for this report)"
)


def recorded_table() -> AblationTable | None:
    """The recorded ablation, or None when the package holds none for these rules."""
    from importlib import resources

    from rhtn.worlds.readings import SEMANTICS_VERSION

    if SEMANTICS_VERSION != RECORDED_SEMANTICS:
        return None
    resource = resources.files("rhtn.lab") / RECORDED_FILE
    if not resource.is_file():
        return None
    with resources.as_file(resource) as path:
        return read_table(path, RECORDED_NOTE)


def _is_spec_v2(configs: Mapping[str, tuple[str, Mapping[str, Any]]]) -> bool:
    """True when every world's readings are semantics v2's defaults, under this semantics."""
    from rhtn.worlds.readings import SEMANTICS_VERSION, world_readings

    for world, (_, config) in configs.items():
        if config.get("semantics", 1) != SEMANTICS_VERSION:
            return False
        for name, reading in world_readings(world).items():
            if config.get(name) != reading.default:
                return False
    return True


def misses_section(
    directory: str | Path,
    tallies: Sequence[Tally],
    configs: Mapping[str, tuple[str, Mapping[str, Any]]],
) -> list[str]:
    """The report's lines on the ablation: a link when one was run beside the results, and
    one line per claim not reproduced saying which readings, if any, reproduce it.

    The ablation is ``DIR/ablation/ablation.csv`` (``rhtn ablate``'s default place) when
    there is one; otherwise the recorded one, when the results are semantics v2's defaults
    under its semantics; otherwise the lines say that no ablation speaks to them.
    """
    directory = Path(directory)
    here = directory / "ablation" / CSV_FILE
    lines = ["## Which readings flip a miss", ""]
    table: AblationTable | None
    if here.is_file():
        table = read_table(here, "the ablation run beside these results")
        lines.append(
            f"An ablation of the readings of docs/worlds.md was run beside these results: "
            f"[ablation/{ABLATION_FILE}](ablation/{ABLATION_FILE}) (with its heat map). "
            f"From it, for each claim not reproduced here:"
        )
    else:
        table = recorded_table() if _is_spec_v2(configs) else None
        if table is None:
            lines.append(
                "No ablation was run beside these results, and none recorded with rhtn "
                "applies to their configuration (run `rhtn ablate --out DIR/ablation`), so "
                "no reading is named for the misses below:"
            )
        else:
            lines.append(
                f"No ablation was run beside these results (`rhtn ablate --out "
                f"DIR/ablation` runs one); these lines come from {table.source}, made on "
                f"its own replicates, so its counts may differ from this report's:"
            )
    lines.append("")
    misses = [t for t in tallies if t.tested and not t.reproduced]
    if not misses:
        lines.append("- every claim tested is reproduced")
    for t in misses:
        c = t.claim
        what = f"{world_title(c.world)} {c.measure}, {c.agent.capitalize()} ({t.text()})"
        if table is None:
            lines.append(f"- {what}: not known")
            continue
        flips = table.flips(c.ident)
        if flips:
            named = ", ".join(
                f"`{arm}` ({table.ks[arm][c.ident]} of {table.replicates})" for arm in flips
            )
            lines.append(f"- {what}: reproduced under {named}")
        else:
            lines.append(f"- {what}: no reading of docs/worlds.md flips it")
    return lines
