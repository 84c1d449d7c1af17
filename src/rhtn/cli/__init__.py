"""The ``rhtn`` command line: one subcommand a module in this package.

Each subcommand module defines ``HELP`` (one line), ``add_arguments(parser)`` and
``main(args) -> int``. Bad input ends with exit status 2 and one line on stderr.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

from rhtn.errors import RhtnError

# Subcommand name -> module; kept in the order ``rhtn --help`` lists them.
SUBCOMMANDS: tuple[tuple[str, str], ...] = (
    ("run", "rhtn.cli.run"),
    ("explain", "rhtn.cli.explain"),
    ("sweep", "rhtn.cli.sweep"),
    ("reproduce", "rhtn.cli.reproduce"),
    ("ablate", "rhtn.cli.ablate"),
    ("plot", "rhtn.cli.plot"),
    ("report", "rhtn.cli.report"),
    ("render", "rhtn.cli.render"),
    ("replay", "rhtn.cli.replay"),
    ("plan", "rhtn.cli.plan"),
    ("act", "rhtn.cli.act"),
    ("verify", "rhtn.cli.verify"),
)


class _Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line and exit status 2, no usage dump."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(2, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    """The ``rhtn`` parser with every subcommand whose module is present."""
    from rhtn.version import __version__

    parser = _Parser(
        prog="rhtn",
        description="Rebellious online HTN planning: run, sweep, reproduce and show R-HTN agents.",
    )
    parser.add_argument("--version", action="version", version=f"rhtn {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name, module_name in SUBCOMMANDS:
        try:
            module = importlib.import_module(module_name)
        except ModuleNotFoundError as err:
            if err.name == module_name:
                continue  # that subcommand is not built yet
            raise
        command = sub.add_parser(name, help=module.HELP, description=module.HELP)
        module.add_arguments(command)
        command.set_defaults(run=module.main)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``rhtn`` command line; returns the process exit status."""
    try:
        parser = build_parser()  # reads the registries: a broken plugin fails here
    except RhtnError as err:
        print(f"rhtn: error: {err}", file=sys.stderr)
        return 2
    for arg in sys.argv[1:] if argv is None else argv:
        if "\x00" in arg:  # no file name or value can hold one; open() would raise
            print(f"rhtn: error: argument {arg!r} holds a NUL character", file=sys.stderr)
            return 2
    args = parser.parse_args(argv)
    if not getattr(args, "run", None):
        parser.print_help()
        return 2
    try:
        return int(args.run(args) or 0)
    except RhtnError as err:
        print(f"rhtn {args.command}: error: {err}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        return 0
    except OSError as err:  # the file system refused: one line, as for any bad input
        print(f"rhtn {args.command}: error: {err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"rhtn {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
