"""``shcsnake aggregate IN.parquet ... --out OUT.parquet [--config CFG]``."""

from __future__ import annotations

import argparse

from shcsnake.cli._common import (
    add_config_overlay_option,
    config_of,
    read_parquet_table,
    usage_errors,
)


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "aggregate",
        help="concatenate run tables into one, with provenance",
        description="Concatenate run tables (parquet), make controller, experiment, "
        "status and progress ordered categoricals in the study's order, sort the rows "
        "deterministically and write OUT atomically, with the config hash, git commit "
        "and package versions in the parquet schema metadata.",
    )
    p.add_argument("inputs", nargs="+", metavar="IN.parquet", help="run tables")
    p.add_argument("--out", required=True, metavar="OUT.parquet", help="output table")
    p.add_argument(
        "--config",
        metavar="CFG",
        help="config whose metric readings (Eqs. 19-20) v_avg and the COTs are "
        "evaluated under (default: as simulated); its hash is recorded when the rows "
        "do not share one",
    )
    add_config_overlay_option(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from shcsnake.aggregate import aggregate_frames
    from shcsnake.io import check_output

    check_output(args.out)
    cfg = config_of(args) if args.config else None
    frames = [read_parquet_table(p, "IN.parquet") for p in args.inputs]
    # a label outside its categories, no controller column
    with usage_errors(ValueError, prefix=f"run tables {', '.join(args.inputs)}: "):
        df = aggregate_frames(frames, args.out, cfg)
    print(f"wrote {len(df)} rows from {len(args.inputs)} tables to {args.out}")
    return 0
