"""``shcsnake replicates draw|collect``: the claims of replicated channel draws.

``draw`` evaluates every claim and Table 5 on one draw of the uneven channels (its
channels and its uneven runs beside the study's other runs; see
:mod:`shcsnake.replicates`) and writes ``OUT/claims.csv`` and ``OUT/table5.csv``.
``collect`` stacks the draws into ``OUT/claims.csv`` (claim × draw), ``OUT/table5.csv``
and ``OUT/table5_spread.csv`` (the across-draw spread of every Table 5 cell), which
``shcsnake scorecard --replicates`` reads for the verdicts over draws.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from shcsnake import layout
from shcsnake.cli import UsageError
from shcsnake.cli._common import (
    add_config_options,
    add_out_dir_option,
    config_from_args,
    csv_text,
    out_dir,
    read_channels_table,
    read_csv_table,
    read_parquet_table,
    read_weights_file,
    to_json,
)

__all__ = ["register", "run_collect", "run_draw"]


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "replicates",
        help="evaluate the claims on replicated channel draws, and collect them",
        description="Judge the claims that read the uneven channels over replicated "
        "draws (SPEC §11): 'draw' evaluates every claim and Table 5 on one draw, "
        "'collect' stacks the draws for 'shcsnake scorecard --replicates'.",
    )
    sub = p.add_subparsers(dest="action", metavar="ACTION", required=True)
    d = sub.add_parser(
        "draw",
        help="every claim and Table 5 on one channel draw",
        description="Evaluate every claim and Table 5 on draw R: its uneven run "
        "tables beside the study's other runs, its channels, the learned weights. "
        "Writes OUT/claims.csv and OUT/table5.csv.",
    )
    d.add_argument("--draw", type=int, required=True, help="draw number R, 0 to 999")
    add_config_options(d)
    d.add_argument(
        "--runs", required=True, metavar="RUNS.parquet", help="the study's run rows"
    )
    d.add_argument(
        "--uneven",
        nargs="+",
        required=True,
        metavar="RUNS.parquet",
        help="the draw's uneven run tables (one per controller)",
    )
    d.add_argument(
        "--channels", required=True, metavar="FILE", help="the draw's channels"
    )
    d.add_argument("--weights", metavar="JSON", help="learned weights (weights.json)")
    add_out_dir_option(d)
    d.set_defaults(func=run_draw)
    c = sub.add_parser(
        "collect",
        help="stack the draws' claims and Table 5",
        description="Stack DIR/claims.csv and DIR/table5.csv of each draw into "
        "OUT/claims.csv, OUT/table5.csv and OUT/table5_spread.csv.",
    )
    c.add_argument("draws", nargs="+", metavar="DIR", help="one directory per draw")
    add_out_dir_option(c)
    c.set_defaults(func=run_collect)


def _write(out: Path, tables: dict) -> list[Path]:
    """Write each of ``tables`` (role in :data:`shcsnake.layout.REPLICATE_FILES` ->
    frame) as its CSV file in ``out``, all of them or none."""
    from shcsnake.io import check_output, output_set, write_text_atomic

    out = out_dir(out)
    paths = [check_output(out / layout.REPLICATE_FILES[role]) for role in tables]
    with output_set(*paths) as temps:
        for tmp, frame in zip(temps, tables.values(), strict=True):
            write_text_atomic(tmp, csv_text(frame))
    return paths


def run_draw(args: argparse.Namespace) -> int:
    from shcsnake.config import load_schema
    from shcsnake.replicates import draw_config, summarise_draw

    most = load_schema()["properties"]["replicates"]["maximum"]  # draws 0 ... most - 1
    if not 0 <= args.draw < most:
        raise UsageError(
            f"--draw must be an integer in [0, {most - 1}], got {args.draw}"
        )
    cfg = draw_config(config_from_args(args), args.draw)
    runs = read_parquet_table(args.runs, "--runs", ("experiment", "controller"))
    uneven = [
        read_parquet_table(
            p, "--uneven", ("experiment", "controller", "status", "seed")
        )
        for p in args.uneven
    ]
    for path, frame in zip(args.uneven, uneven, strict=True):
        if not (frame["experiment"].astype(str) == "uneven").all():
            raise UsageError(f"--uneven {path} holds runs of another experiment")
        if len(frame) and int(frame["seed"].iloc[0]) != cfg["seed"]:
            raise UsageError(
                f"--uneven {path} was run with seed {int(frame['seed'].iloc[0])}, "
                f"not draw {args.draw}'s {cfg['seed']}"
            )
    channels = read_channels_table(args.channels, "--channels")
    weights = read_weights_file(args.weights, "--weights") if args.weights else None
    claims, table5 = summarise_draw(cfg, args.draw, runs, uneven, channels, weights)
    paths = _write(Path(args.out), {"claims": claims, "table5": table5})
    print(
        to_json(
            {"draw": args.draw, "seed": cfg["seed"], "out": [str(p) for p in paths]}
        )
    )
    return 0


def run_collect(args: argparse.Namespace) -> int:
    from shcsnake.replicates import CLAIM_COLUMNS, collect, table5_spread

    files = layout.REPLICATE_FILES
    claims = [
        read_csv_table(Path(d) / files["claims"], "draws", CLAIM_COLUMNS)
        for d in args.draws
    ]
    tables = [
        read_csv_table(Path(d) / files["table5"], "draws", ("draw",))
        for d in args.draws
    ]
    seen = [int(c["draw"].iloc[0]) for c in claims if len(c)]
    if len(set(seen)) != len(seen):
        raise UsageError(f"draws: a draw is given twice ({sorted(seen)})")
    all_claims, all_t5 = collect(claims), collect(tables)
    out = {
        "claims": all_claims,
        "table5": all_t5,
        "spread": table5_spread(all_t5),
    }
    paths = _write(Path(args.out), out)
    print(to_json({"draws": len(seen), "out": [str(p) for p in paths]}))
    return 0
