"""Command-line options shared by ``rhtn run`` and ``rhtn sweep``: the options beyond the paper.

:func:`add_beyond_paper_options` declares them and :func:`beyond_paper_options` turns them
into an episode's keywords, one translation for both commands.
"""

from __future__ import annotations

import argparse
from collections.abc import Mapping
from typing import Any

from rhtn.errors import ConfigError


def add_beyond_paper_options(parser: argparse.ArgumentParser) -> None:
    """Declare ``--lookahead``, ``--wind``, ``--gap`` and ``--energy-directive``.

    Defaults leave the paper's agents and worlds as they are: lookahead 1, no wind
    (``args.wind`` None), docs/worlds.md's gap (``args.gap`` None), no energy directive.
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
        help=f"{' and '.join(w.name for w in _having('energy_directive'))} only: a hard "
        "'keep enough energy to reach the destination' directive, the red-zone one made soft",
    )


def _having(setting: str) -> list[Any]:
    """The registry's worlds whose configuration has ``setting``, in the registry's order."""
    from rhtn.worlds.registry import WORLDS

    return [info for info in WORLDS.values() if setting in info.config.field_names()]


def beyond_paper_options(
    world: str, args: argparse.Namespace, settings: Mapping[str, object] | None = None
) -> dict[str, Any]:
    """The episode keywords of ``--lookahead``, ``--wind``, ``--gap`` and
    ``--energy-directive`` for ``world``: what ``rhtn run`` and ``rhtn sweep`` both pass.

    Only the options given, and a lookahead other than the paper's, are passed, so a sweep
    without them keeps the paper's configuration hash and resumes into the same results
    directory. ``settings`` are the world settings given otherwise (``--set``): an option
    that sets one of them again is refused rather than silently winning.
    """
    from rhtn.worlds.registry import WORLDS, gap_setting

    options: dict[str, Any] = {}
    if args.lookahead != 1:
        options["lookahead"] = args.lookahead
    if args.wind is not None:
        options["wind"] = args.wind
    if args.gap is not None:
        options.update(gap_setting(world, args.gap))
    if args.energy_directive:
        if "energy_directive" not in WORLDS.named(world).config.field_names():
            having = [i.title for i in _having("energy_directive")]
            raise ConfigError(
                f"--energy-directive is an {' or '.join(having)} option, not a "
                f"{WORLDS.named(world).title} one"
            )
        options["energy_directive"] = True
    for name in options:
        if settings is not None and name in settings:
            raise ConfigError(f"give {name} once: both --set {name}=... and its own option")
    return options
