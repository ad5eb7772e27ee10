"""``shcsnake report-diff REFERENCE_DIR NEW_DIR [--rtol R] [--bootstrap-rtol R] [--image-tol T]``.

Exit 0 when nothing changed beyond tolerance, 1 when something did (the Markdown table
on stdout says what), 2 on unusable input. ``--update`` instead makes REFERENCE_DIR
hold NEW_DIR's tables, statistics CSVs and figures (exit 0).
"""

from __future__ import annotations

import argparse

from shcsnake.cli import UsageError


def _tolerance(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not value >= 0:
        raise argparse.ArgumentTypeError(f"must be >= 0: {text!r}")
    return value


def register(subparsers) -> None:
    from shcsnake.reportdiff import (
        DEFAULT_BOOTSTRAP_RTOL,
        DEFAULT_IMAGE_TOL,
        DEFAULT_RTOL,
        REFERENCE_PATTERNS,
    )

    p = subparsers.add_parser(
        "report-diff",
        help="compare result CSVs and figures with a reference",
        description="Compare every CSV and PNG under REFERENCE_DIR with the file at "
        "the same relative path under NEW_DIR (e.g. reports/reference and results). "
        "Deterministic numbers must agree within --rtol, the Monte-Carlo ones (the "
        "BCa bootstrap bounds of stats/*/bca.csv and tables/table5.csv) within "
        "--bootstrap-rtol, text exactly; a tolerance is relative to the larger of "
        "the two values, |a - b| <= rtol max(|a|, |b|). A figure changed when its "
        "size differs or its mean absolute pixel difference (RGB, 0-1) exceeds "
        "--image-tol. A file of the reference's kind that only NEW_DIR has is a "
        "change. Prints a Markdown table of the changes. Exit 0: no change, "
        "1: changes, 2: unusable input (missing directory or file, unreadable CSV "
        "or PNG).",
    )
    p.add_argument("reference", metavar="REFERENCE_DIR")
    p.add_argument("new", metavar="NEW_DIR")
    p.add_argument(
        "--rtol",
        type=_tolerance,
        default=DEFAULT_RTOL,
        help="tolerance of deterministic numbers, relative to the larger value",
    )
    p.add_argument(
        "--bootstrap-rtol",
        type=_tolerance,
        default=DEFAULT_BOOTSTRAP_RTOL,
        help="tolerance of the BCa bootstrap bounds and their Monte-Carlo errors, "
        "relative to the larger value",
    )
    p.add_argument(
        "--image-tol",
        type=_tolerance,
        default=DEFAULT_IMAGE_TOL,
        help="mean absolute pixel difference (RGB on a 0-1 scale) a figure may have",
    )
    p.add_argument(
        "--update",
        action="store_true",
        help=f"copy NEW_DIR's {', '.join(REFERENCE_PATTERNS)} into REFERENCE_DIR "
        "(removing reference CSVs and PNGs NEW_DIR no longer has) instead of "
        "comparing",
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from shcsnake.reportdiff import (
        ReportDiffError,
        compare_dirs,
        format_markdown,
        update_reference,
    )

    try:
        if args.update:
            for line in update_reference(args.reference, args.new):
                print(line)
            return 0
        result = compare_dirs(
            args.reference,
            args.new,
            rtol=args.rtol,
            bootstrap_rtol=args.bootstrap_rtol,
            image_tol=args.image_tol,
        )
    except ReportDiffError as exc:
        raise UsageError(str(exc)) from None
    print(format_markdown(result), end="")
    return 1 if result.changed else 0
