"""Command-line options shared by ``rhtn run`` and ``rhtn sweep``: the options beyond the paper."""

from __future__ import annotations

import argparse


def add_beyond_paper_options(parser: argparse.ArgumentParser) -> None:
    """Declare ``--lookahead``, ``--wind``, ``--gap`` and ``--energy-directive``.

    Defaults leave the paper's agents and worlds as they are: lookahead 1, no wind
    (``args.wind`` None), SPEC's gap (``args.gap`` None), no energy directive.
    """
    parser.add_argument(
        "--lookahead", type=int, default=1, metavar="N",
        help="actions ahead the agents check for projected D-discrepancies (default 1)",
    )
    parser.add_argument(
        "--wind", type=float, default=None, metavar="Q",
        help="probability that a step drifts one cell sideways (0-1; default 0)",
    )
    parser.add_argument(
        "--gap", type=int, default=None, metavar="G",
        help="least free cells between hazards (default 1; 0 lets them touch)",
    )
    parser.add_argument(
        "--energy-directive", action="store_true",
        help="oreschu only: a hard 'keep enough energy to reach the destination' directive, "
        "the red-zone one made soft",
    )
