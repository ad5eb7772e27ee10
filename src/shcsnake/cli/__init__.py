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
    "report_diff",
    "docs",
    "animate",
)


class UsageError(Exception):
    """Bad command-line input: reported on one line, exit code 2."""


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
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
