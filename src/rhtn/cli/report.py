"""``rhtn report DIR``: REPORT.md, summary.csv and the figures of the results in DIR."""

from __future__ import annotations

import argparse
from pathlib import Path

from rhtn.errors import RhtnError

HELP = "Write DIR/REPORT.md and DIR/summary.csv (and the figures) from DIR/results.sqlite."


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The options of ``rhtn report``."""
    parser.add_argument("dir", metavar="DIR", help="a results directory made by rhtn sweep")


def describe_report(files: object) -> str:
    """Lines on what a report wrote and how the paper's claims fared."""
    from rhtn.lab.claims import FAILS, HOLDS, UNTESTED
    from rhtn.lab.report import ReportFiles

    assert isinstance(files, ReportFiles)
    counts = {s: sum(v.status == s for v in files.verdicts) for s in (HOLDS, FAILS, UNTESTED)}
    return (
        f"{files.report}\n{files.summary}\n{len(files.figures)} figures in "
        f"{files.figures[0].parent if files.figures else '-'}\n"
        f"paper's claims: {counts[HOLDS]} hold, {counts[FAILS]} do not, "
        f"{counts[UNTESTED]} not tested"
    )


def figure_outputs(
    directory: str | Path, *, extended: bool = False
) -> tuple[list[Path], list[Path]]:
    """The figure files and folders a report (or ``rhtn plot``) of ``directory`` may write.

    Read from the worlds the results file holds and the figure names of
    :mod:`rhtn.lab.figures`; with ``extended``, also those of each arm beyond the paper.

    Raises:
        ResultsFileError: no usable results file in ``directory``.
    """
    from rhtn.lab.figures import FIGURES_DIR, figure_name
    from rhtn.lab.measures import measures_of
    from rhtn.lab.store import ResultsStore

    with ResultsStore.open(directory) as store:
        worlds = list(store.world_configs())
    figures = Path(directory) / FIGURES_DIR
    folders = [figures]
    if extended:
        from rhtn.lab.extended import ARMS, EXTENDED_DIR
        from rhtn.worlds.registry import PAPER_WORLDS

        folders += [figures / f"{EXTENDED_DIR}-{arm.label}" for arm in ARMS]
        worlds = list(dict.fromkeys([*worlds, *PAPER_WORLDS]))  # the arms sweep these
    files = [folder / figure_name(w, m) for folder in folders for w in worlds
             for m in measures_of(w)]
    return files, folders


def main(args: argparse.Namespace) -> int:
    """Check every output path, then write the report and print what it wrote; returns 0."""
    from rhtn.lab.outputs import check_outputs
    from rhtn.lab.report import REPORT_FILE, SUMMARY_FILE, write_report

    directory = Path(args.dir)
    figures, folders = figure_outputs(directory, extended=True)
    # All of them first: a report must not rewrite summary.csv and then fail on REPORT.md.
    check_outputs([directory / REPORT_FILE, directory / SUMMARY_FILE, *figures], folders)
    try:
        files = write_report(directory)
    except OSError as err:
        raise RhtnError(f"cannot write the report in {directory}: {err}") from None
    print(describe_report(files))
    return 0
