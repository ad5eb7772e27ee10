"""``shcsnake scorecard --results DIR --out results/fidelity.md``.

Checks every number and claim of the paper's §3.1–3.3, Discussion and Tables 4–5
against the pipeline's results (see :mod:`shcsnake.scorecard`) and writes a Markdown
scorecard plus ``fidelity.csv`` beside it. Inputs missing from the results directory
make their claims ``n/a`` (with a warning; with ``--strict`` they are an error);
unreadable inputs, and inputs named on the command line that do not exist, are errors
(exit code 2).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from shcsnake.cli import UsageError
from shcsnake.cli._common import (
    add_config_file_option,
    add_config_overlay_option,
    add_force_option,
    checked_outputs,
    config_of,
    read_channels_table,
    read_csv_table,
    read_parquet_table,
    read_weights_file,
)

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
        help="results directory with runs.parquet, stats/, learning/, channels/",
    )
    p.add_argument(
        "--out",
        default="results/fidelity.md",
        metavar="FILE.md",
        help="Markdown output; the CSV goes beside it",
    )
    p.add_argument(
        "--runs", metavar="RUNS.parquet", help="run table (default: DIR/runs.parquet)"
    )
    p.add_argument(
        "--stats", metavar="STATS_DIR", help="statistics directory (default: DIR/stats)"
    )
    p.add_argument(
        "--weights",
        metavar="JSON",
        help="learned weights (default: DIR/learning/weights.json)",
    )
    p.add_argument(
        "--channels",
        metavar="FILE",
        help="uneven channels (default: DIR/channels/uneven.parquet)",
    )
    add_config_file_option(p)
    p.add_argument(
        "--replicates",
        metavar="CLAIMS.csv",
        help="the claims of every channel draw (replicates/claims.csv of the pipeline):"
        " adds each claim's verdict over draws (holds / consistent / inconsistent)",
    )
    p.add_argument(
        "--strict",
        action="store_true",
        help="exit with status 1 when any claim fails, and refuse (status 2, "
        "nothing written) when an input is missing",
    )
    add_force_option(p)
    add_config_overlay_option(p)
    p.set_defaults(func=run)


def _check_inputs(args: argparse.Namespace, inp) -> None:
    """Refuse unreadable inputs, and named ones that are missing (exit code 2).

    An input that is simply absent from the results directory makes its claims n/a
    (with a warning); one that exists but cannot be read, or one named on the command
    line that does not exist, is an error rather than a scorecard of n/a's.
    """
    named = {
        "--runs": (args.runs, inp.runs_path, read_parquet_table),
        "--channels": (args.channels, inp.channels_path, read_channels_table),
        "--weights": (args.weights, inp.weights_path, read_weights_file),
    }
    stats = [
        inp.stats_dir / m / f"{n}.csv"
        for m in ("v_avg", "cot")
        for n in ("kruskal", "dunn", "bca")
    ]
    missing = []
    for option, (given, path, read) in named.items():
        if path.exists() or given:
            read(path, option)
        else:
            missing.append(str(path))
    for path in stats:
        if path.exists():
            read_csv_table(path, "--stats")
        else:
            missing.append(str(path))
    if args.stats and not inp.stats_dir.is_dir():
        raise UsageError(f"--stats: no such directory: {inp.stats_dir}")
    if missing and args.strict:
        raise UsageError(
            f"--strict: inputs not found: {', '.join(missing)} (their claims would "
            "read n/a)"
        )
    if missing:
        print(
            f"shcsnake scorecard: warning: not found: {', '.join(missing)}; "
            "the claims that need them read n/a",
            file=sys.stderr,
        )


def run(args: argparse.Namespace) -> int:
    from shcsnake.io import output_set
    from shcsnake.scorecard import Inputs, scorecard, summary_counts, write_scorecard

    out = Path(args.out)
    if out.suffix.lower() != ".md":
        raise UsageError(f"--out must name a .md file, got {out}")
    outputs = checked_outputs([out, out.with_suffix(".csv")], args.force)
    cfg = config_of(args)
    inp = Inputs(
        results=Path(args.results),
        runs=args.runs,
        stats=args.stats,
        weights=args.weights,
        channels=args.channels,
        cfg=cfg,
    )
    _check_inputs(args, inp)
    card = scorecard(inp)
    n_draws = None
    if args.replicates:
        from shcsnake.replicates import CLAIM_COLUMNS, judge
        from shcsnake.study import Study

        draws = read_csv_table(args.replicates, "--replicates", CLAIM_COLUMNS)
        card = judge(card, draws, study=Study.from_config(cfg))
        n_draws = int(draws["draw"].nunique())
    with output_set(*outputs) as temps:
        write_scorecard(card, temps[0], draws=n_draws)
    n = summary_counts(card)
    line = f"{n['holds']} holds, {n['fails']} fails, {n['n/a']} n/a"
    if n_draws is not None:
        from shcsnake.scorecard import sampling_summary

        line = sampling_summary(card, n_draws).removeprefix("Summary: ")
    print(f"{line}; wrote {outputs[0]} and {outputs[1]}")
    return 1 if args.strict and n["fails"] else 0
