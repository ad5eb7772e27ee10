"""The ``shcsnake`` command line (SPEC §9).

Each sub-command lives in its own module under ``shcsnake.cli`` and exposes
``register(subparsers)``, which adds its parser and sets ``func`` to a callable taking the
parsed namespace and returning an exit code. Bad input (an option, a config key, an
input file, an output that cannot be written) exits with code 2 and a one-line message
naming it; docs/guarantees.md lists what each command promises.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from shcsnake import __version__

# sub-command modules, in --help order
COMMANDS = (
    "simulate",
    "experiment",
    "channels",
    "aggregate",
    "stats",
    "learn",
    "tables",
    "figures",
    "scorecard",
    "replicates",
    "sensitivity",
    "screening",
    "report_diff",
    "docs",
    "animate",
)


class UsageError(Exception):
    """Bad command-line input: reported on one line, exit code 2."""


class HelpFormatter(argparse.HelpFormatter):
    """argparse's help, with every option's default said the same way.

    An option with a default (not None, False or empty, and not a flag such as
    ``--no-progress``, whose stored True would read as the opposite) whose help does
    not already say it gets ``(default: VALUE)``; a help text that names a default in words
    (``(default: learning.max_iterations)``) uses the same form.
    """

    def _get_help_string(self, action: argparse.Action) -> str:
        text = action.help or ""
        default = action.default
        if (
            not action.option_strings
            or "(default: " in text
            or default is None
            or default is False
            or default == []
            or default is argparse.SUPPRESS
            or action.nargs == 0  # a flag (store_true/store_false): its name says it
        ):
            return text
        return f"{text} (default: %(default)s)".lstrip()


class Parser(argparse.ArgumentParser):
    """The parser of ``shcsnake`` and its commands: :class:`HelpFormatter`, and a bad
    argument reported on one line (``shcsnake COMMAND: error: ...``, exit code 2)
    like every other usage error, without the usage block."""

    def __init__(self, *args, **kwargs) -> None:
        kwargs.setdefault("formatter_class", HelpFormatter)
        super().__init__(*args, **kwargs)

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(2, f"{self.prog}: error: {' '.join(message.split())}\n")


def build_parser() -> argparse.ArgumentParser:
    parser = Parser(
        prog="shcsnake",
        description="Simulate, analyse and plot the SHC snake-robot study "
        "(Frontiers in Electronics, 2025).",
    )
    parser.add_argument(
        "--version", action="version", version=f"shcsnake {__version__}"
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMANDS:
        try:
            mod = importlib.import_module(f"shcsnake.cli.{name}")
        except ModuleNotFoundError as exc:  # a command not built yet
            if exc.name != f"shcsnake.cli.{name}":
                raise
            continue
        mod.register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    from shcsnake.config import ConfigError
    from shcsnake.io import OutputError

    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        return int(args.func(args) or 0)
    except (UsageError, ConfigError, OutputError) as exc:
        message = str(exc)
    except OSError as exc:  # an input or output the checks above did not name
        where = f"{exc.filename}: " if exc.filename else ""
        message = f"{where}{exc.strerror or exc}"
    message = " ".join(message.split())  # one line
    print(f"shcsnake {args.command}: error: {message}", file=sys.stderr)
    return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
