"""The ``rhtn`` command line: one subcommand a module in this package.

Each subcommand module defines ``HELP`` (one line), ``add_arguments(parser)`` and
``main(args) -> int``. Bad input ends with exit status 2 and one line on stderr.

A command line that starts with a subcommand's name imports only that subcommand's
module (``rhtn plan`` pays for neither the worlds' registry nor the lab); ``rhtn
--help`` and anything else imports them all, to list each with its ``HELP``.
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


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The ``rhtn`` parser with every subcommand whose module is present.

    With ``command`` (a name in :data:`SUBCOMMANDS`), only that subcommand is added and
    only its module imported: enough to parse a command line that starts with it.
    """
    from rhtn.version import __version__

    parser = _Parser(
        prog="rhtn",
        description="Rebellious online HTN planning: run, sweep, reproduce and show R-HTN agents.",
    )
    parser.add_argument("--version", action="version", version=f"rhtn {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name, module_name in SUBCOMMANDS:
        if command is not None and name != command:
            continue
        try:
            module = importlib.import_module(module_name)
        except ModuleNotFoundError as err:
            if err.name == module_name:
                continue  # that subcommand is not built yet
            raise
        subparser = sub.add_parser(name, help=module.HELP, description=module.HELP)
        module.add_arguments(subparser)
        subparser.set_defaults(run=module.main)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``rhtn`` command line; returns the process exit status."""
    args_given = sys.argv[1:] if argv is None else list(argv)
    try:  # reads the registries: a broken plugin fails here
        parser = build_parser(_command_named_first(args_given))
    except RhtnError as err:
        print(f"rhtn: error: {err}", file=sys.stderr)
        return 2
    for arg in args_given:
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


def _command_named_first(argv: Sequence[str]) -> str | None:
    """The subcommand a command line starts with, or None (then every one is needed)."""
    if argv and any(argv[0] == name for name, _ in SUBCOMMANDS):
        return argv[0]
    return None


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
