"""``shcsnake scorecard --results DIR --out results/fidelity.md``.

Checks every number and claim of the paper's §3.1–3.3, Discussion and Tables 4–5
against the pipeline's results (see :mod:`shcsnake.scorecard`) and writes a Markdown
scorecard plus ``fidelity.csv`` beside it. Missing inputs make claims ``n/a``.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from shcsnake.cli import UsageError

__all__ = ["register", "run"]


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "scorecard",
        help="check every number and claim of the paper's results against ours",
        description="Evaluate the paper's results (§3.1-3.3), Discussion and Tables "
        "4-5 claim by claim on the pipeline's outputs and write a Markdown scorecard "
        "and a CSV beside it (same name, .csv). Each claim holds, fails or is n/a "
        "(input missing).",
    )
    p.add_argument(
        "--results",
        default="results",
        metavar="DIR",
        help="results directory with runs.parquet, stats/, learning/, channels/ "
        "(default: results)",
    )
    p.add_argument(
        "--out",
        default="results/fidelity.md",
        metavar="FILE.md",
        help="Markdown output; the CSV goes beside it (default: results/fidelity.md)",
    )
    p.add_argument("--runs", metavar="RUNS.parquet", help="default: DIR/runs.parquet")
    p.add_argument("--stats", metavar="STATS_DIR", help="default: DIR/stats")
    p.add_argument(
        "--weights", metavar="JSON", help="default: DIR/learning/weights.json"
    )
    p.add_argument(
        "--channels", metavar="FILE", help="default: DIR/channels/uneven.parquet"
    )
    p.add_argument(
        "--config", metavar="FILE", help="config YAML (default: the paper's)"
    )
    p.add_argument(
        "--strict",
        action="store_true",
        help="exit with status 1 when any claim fails",
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from shcsnake.config import load_config
    from shcsnake.scorecard import Inputs, scorecard, summary_counts, write_scorecard

    out = Path(args.out)
    if out.suffix.lower() != ".md":
        raise UsageError(f"--out must name a .md file, got {out}")
    if out.exists() and out.is_dir():
        raise UsageError(f"--out is a directory: {out}")
    results = Path(args.results)
    if not results.is_dir():
        print(
            f"shcsnake scorecard: warning: results directory {results} not found; "
            "claims read n/a",
            file=sys.stderr,
        )
    cfg = load_config(args.config)
    inp = Inputs(
        results=results,
        runs=args.runs,
        stats=args.stats,
        weights=args.weights,
        channels=args.channels,
        cfg=cfg,
    )
    card = scorecard(inp)
    md, csv = write_scorecard(card, out)
    n = summary_counts(card)
    print(
        f"{n['holds']} holds, {n['fails']} fails, {n['n/a']} n/a "
        f"(of {len(card)} claims): wrote {md} and {csv}"
    )
    return 1 if args.strict and n["fails"] else 0
