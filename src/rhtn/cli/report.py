"""``rhtn report DIR``: REPORT.md, summary.csv and the figures of the results in DIR."""

from __future__ import annotations

import argparse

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


def main(args: argparse.Namespace) -> int:
    """Write the report and print what it wrote; returns 0."""
    from rhtn.lab.report import write_report

    print(describe_report(write_report(args.dir)))
    return 0
