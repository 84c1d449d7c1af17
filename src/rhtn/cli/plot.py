"""``rhtn plot DIR``: the paper's figures of the results in DIR, as PNG files."""

from __future__ import annotations

import argparse

from rhtn.errors import RhtnError

HELP = "Draw the paper's figures of DIR/results.sqlite into DIR/figures/*.png."


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The options of ``rhtn plot``."""
    parser.add_argument("dir", metavar="DIR", help="a results directory made by rhtn sweep")


def main(args: argparse.Namespace) -> int:
    """Check the figure paths, draw the figures and print their paths; returns 0."""
    from rhtn.cli.report import figure_outputs
    from rhtn.extras import require
    from rhtn.lab.outputs import check_outputs
    from rhtn.lab.report import draw_figures

    require("plot", "rhtn plot")
    check_outputs(*figure_outputs(args.dir))
    try:
        paths = draw_figures(args.dir)
    except OSError as err:
        raise RhtnError(f"cannot draw the figures of {args.dir}: {err}") from None
    for path in paths:
        print(path)
    return 0
