"""``rhtn plot DIR``: the paper's figures of the results in DIR, as PNG files."""

from __future__ import annotations

import argparse

HELP = "Draw the paper's figures of DIR/results.sqlite into DIR/figures/*.png."


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The options of ``rhtn plot``."""
    parser.add_argument("dir", metavar="DIR", help="a results directory made by rhtn sweep")


def main(args: argparse.Namespace) -> int:
    """Draw the figures and print their paths; returns 0."""
    from rhtn.lab.report import draw_figures

    for path in draw_figures(args.dir):
        print(path)
    return 0
