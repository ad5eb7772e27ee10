"""``shcsnake aggregate IN.parquet ... --out OUT.parquet [--config CFG]``."""

from __future__ import annotations

import argparse
from pathlib import Path

import pyarrow as pa

from shcsnake.cli import UsageError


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
        help="config whose hash is recorded (default: the rows' config_hash)",
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from shcsnake.aggregate import aggregate_files
    from shcsnake.config import load_config

    missing = [p for p in args.inputs if not Path(p).is_file()]
    if missing:
        raise UsageError(f"input table not found: {', '.join(missing)}")
    cfg = load_config(args.config) if args.config else None
    try:
        df = aggregate_files(args.inputs, args.out, cfg)
    except (OSError, pa.ArrowException) as exc:
        raise UsageError(f"cannot read run tables: {exc}") from None
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    print(f"wrote {len(df)} rows from {len(args.inputs)} tables to {args.out}")
    return 0
