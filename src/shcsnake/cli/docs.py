"""``shcsnake docs``: the docs' generated blocks, from the committed full-scale summary.

    shcsnake docs --update results   # after a full run: refresh reports/full/, rewrite
    shcsnake docs --check            # CI: exit 1 when a block is not what it gives

See :mod:`shcsnake.docblocks`.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from shcsnake.cli import UsageError

__all__ = ["register", "run"]

REPO = Path(__file__).resolve().parents[3]


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "docs",
        help="write (or check) the docs' generated numbers from reports/full/",
        description="Rewrite the generated blocks of README.md and docs/fidelity.md "
        "from the committed full-scale summary (reports/full/); with --update, first "
        "refresh that summary from a full run's results; with --check, change nothing "
        "and exit 1 when a block is stale.",
    )
    p.add_argument(
        "--update",
        metavar="RESULTS",
        help="a full run's results directory to refresh the summary from",
    )
    p.add_argument(
        "--summary",
        metavar="DIR",
        default=str(REPO / "reports" / "full"),
        help="the summary directory (default: reports/full of the repository)",
    )
    p.add_argument("--check", action="store_true", help="exit 1 if any block is stale")
    p.add_argument(
        "--fingerprint",
        action="store_true",
        help="only compare the checkout's code fingerprint with the summary's "
        "(exit 0: the summary was made by this code, 1: the code changed since)",
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from shcsnake.docblocks import (
        DOCS,
        code_fingerprint,
        fingerprint_matches,
        stale_blocks,
        update_summary,
        write_blocks,
        write_fingerprint,
    )

    if sum(map(bool, (args.check, args.update, args.fingerprint))) > 1:
        raise UsageError("--check, --update and --fingerprint exclude each other")
    summary = Path(args.summary)
    if args.fingerprint:
        if fingerprint_matches(REPO, summary):
            print(f"docs: {summary} was made by this checkout's code")
            return 0
        print(
            f"docs: the code changed since {summary} was made "
            f"(checkout {code_fingerprint(REPO)[:12]})"
        )
        return 1
    files = [REPO / f for f in DOCS]
    if args.update:
        results = Path(args.update)
        if not results.is_dir():
            raise UsageError(f"--update: no such directory: {results}")
        try:
            update_summary(results, summary)
        except FileNotFoundError as exc:
            raise UsageError(f"--update: {exc}") from None
        # the results are taken to be this checkout's (.ci/full.sh --update makes sure)
        write_fingerprint(REPO, summary)
    if not summary.is_dir():
        raise UsageError(f"--summary: no such directory: {summary}")
    if args.check:
        stale = stale_blocks(files, summary)
        for path, name in stale:
            print(f"stale: {path.relative_to(REPO)} block '{name}'", file=sys.stderr)
        if stale:
            print("run `shcsnake docs` to rewrite them from " + str(summary))
            return 1
        print(f"docs: every generated block matches {summary}")
        return 0
    changed = write_blocks(files, summary)
    print(f"docs: rewrote {len(changed)} file(s) from {summary}")
    return 0
