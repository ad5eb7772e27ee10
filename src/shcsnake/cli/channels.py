"""``shcsnake channels``: generate seeded uneven channels to parquet (SPEC §9, §4).

    shcsnake channels --n N --seed S --out FILE.parquet [--config FILE]

Writes one row per wall vertex (``channel``, ``x``, ``y_lower``, ``y_upper``, ``seed``)
with the seed and generator parameters in the parquet metadata, and prints one line
of JSON (``out``, ``n``, ``seed``, ``rows``) on stdout.
"""

from __future__ import annotations

import argparse
import json
import sys

from shcsnake.cli import UsageError
from shcsnake.cli._common import add_config_options, config_from_args, usage_errors

# The schema's bound on uneven.n_channels: about 20 kB of vertices and 10 ms a channel.
MAX_CHANNELS = 10_000


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "channels",
        help="generate seeded uneven channels (parquet)",
        description="Generate uneven channels (§2.3.3): one parquet row per wall vertex.",
    )
    p.add_argument(
        "--n",
        type=int,
        default=None,
        help="number of channels (default: uneven.n_channels)",
    )
    p.add_argument("--out", required=True, help="output file (.parquet)")
    add_config_options(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from shcsnake.channels import generate_uneven_channels, write_channels
    from shcsnake.config import check_wall_vertices
    from shcsnake.io import check_output

    if not args.out:
        raise UsageError("--out must name a file")
    check_output(args.out)
    if not args.out.lower().endswith(".parquet"):  # the one format it writes
        raise UsageError(f"--out must name a .parquet file, got {args.out}")
    cfg = config_from_args(args)
    n = cfg["uneven"]["n_channels"] if args.n is None else args.n
    seed = cfg["seed"]
    if not 1 <= n <= MAX_CHANNELS:
        raise UsageError(f"--n must be an integer in [1, {MAX_CHANNELS}], got {n}")
    if args.n is not None:
        check_wall_vertices(n, cfg["uneven"], f"--n {n}")
    params = {k: cfg["uneven"][k] for k in cfg["uneven"]}
    with usage_errors(ValueError):
        df = generate_uneven_channels(n, seed, params, progress=n >= 10)
    path = write_channels(df, args.out)
    print(
        json.dumps({"out": str(path), "n": int(n), "seed": int(seed), "rows": len(df)})
    )
    sys.stdout.flush()
    return 0
