"""``shcsnake report-diff REFERENCE_DIR NEW_DIR [--exact | --update] [tolerances]``.

Exit 0 when nothing changed beyond tolerance, 1 when something did (the Markdown table
on stdout says what), 2 on unusable input or a tolerance that is not a finite number
>= 0. ``--exact`` instead lists the CSV and Markdown files that are not byte-identical
(exit 1 when any). ``--update`` instead makes REFERENCE_DIR mirror NEW_DIR (exit 0).
"""

from __future__ import annotations

import argparse

from shcsnake.cli._common import usage_errors


def _tolerance(text: str) -> float:
    from shcsnake.reportdiff import ReportDiffError, check_tolerance

    try:
        return check_tolerance("the tolerance", text)
    except ReportDiffError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def register(subparsers) -> None:
    from shcsnake.reportdiff import (
        DEFAULT_BOOTSTRAP_RTOL,
        DEFAULT_IMAGE_TOL,
        DEFAULT_P_TOL,
        DEFAULT_RTOL,
        IMAGE_WINDOW,
        P_FLOOR,
    )

    w = IMAGE_WINDOW
    p = subparsers.add_parser(
        "report-diff",
        help="compare a results tree with a reference (tables, Markdown, figures)",
        description="Compare every file REFERENCE_DIR and NEW_DIR hold (e.g. "
        "reports/reference and results), except the exclusions of "
        "shcsnake.reportdiff.EXCLUDED (parquet, PDF, LaTeX, configs, the optional "
        "targets' folders, hidden files), and print a Markdown table of what changed. "
        "A file on one side only is a change. CSVs: rows matched by their leading "
        "text columns, row and column order compared, text exactly (whitespace "
        "included; an empty cell is not 'nan' or 'None'), numbers within --rtol "
        "relative to the larger value (the BCa bounds within --bootstrap-rtol), "
        f"p-values within --p-tol decades (both <= {P_FLOOR:g}: equal). Markdown and "
        "other text: line by line, exactly. PNGs: size, mode and RGBA pixels; a "
        f"figure changed when the mean absolute difference of one channel over some "
        f"{w}x{w} px window exceeds --image-tol. Exit 0: no change, 1: changes, 2: "
        "unusable input (a missing directory, an unreadable file, a reference "
        "without CSV, a bad tolerance).",
    )
    p.add_argument("reference", metavar="REFERENCE_DIR")
    p.add_argument("new", metavar="NEW_DIR")
    p.add_argument(
        "--rtol",
        type=_tolerance,
        default=DEFAULT_RTOL,
        help="tolerance of numbers, relative to the larger value",
    )
    p.add_argument(
        "--bootstrap-rtol",
        type=_tolerance,
        default=DEFAULT_BOOTSTRAP_RTOL,
        help="tolerance of the BCa bootstrap bounds and their Monte-Carlo errors, "
        "relative to the larger value (loosen it to compare runs made with other "
        "resampling settings)",
    )
    p.add_argument(
        "--p-tol",
        type=_tolerance,
        default=DEFAULT_P_TOL,
        help="tolerance of p-values (columns p, p_adj, p_value, *_p, ...) in decades: "
        "|log10 p_new - log10 p_ref|",
    )
    p.add_argument(
        "--image-tol",
        type=_tolerance,
        default=DEFAULT_IMAGE_TOL,
        help=f"largest mean absolute difference (0-1) of one channel over a {w}x{w} "
        "px window that a figure may show",
    )
    mode = p.add_mutually_exclusive_group()
    mode.add_argument(
        "--exact",
        action="store_true",
        help="instead of explaining the changes, list the CSV and Markdown files "
        "that are not byte-identical or on one side only (exit 1 when any); "
        "tolerances do not apply",
    )
    mode.add_argument(
        "--update",
        action="store_true",
        help="make REFERENCE_DIR mirror NEW_DIR (every file but the exclusions, "
        "written together; reference files NEW_DIR no longer has are removed) "
        "instead of comparing",
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from shcsnake.reportdiff import (
        ReportDiffError,
        compare_dirs,
        exact_diff,
        format_exact,
        format_markdown,
        update_reference,
    )

    with usage_errors(ReportDiffError):
        if args.update:
            for line in update_reference(args.reference, args.new):
                print(line)
            return 0
        if args.exact:
            result = exact_diff(args.reference, args.new)
            print(format_exact(result), end="")
            return 1 if result.changed else 0
        result = compare_dirs(
            args.reference,
            args.new,
            rtol=args.rtol,
            bootstrap_rtol=args.bootstrap_rtol,
            image_tol=args.image_tol,
            p_tol=args.p_tol,
        )
    print(format_markdown(result), end="")
    return 1 if result.changed else 0
