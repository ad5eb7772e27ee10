"""``shcsnake experiment``: all runs of one controller in one experiment (or shard)."""

from __future__ import annotations

import argparse

from shcsnake import ALL_CONTROLLERS, controllers
from shcsnake import environments as registry
from shcsnake.cli import UsageError
from shcsnake.cli._common import (
    add_config_options,
    check_duration,
    check_workers,
    config_from_args,
    read_channels_table,
    weights_for,
)


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "experiment",
        help="run one controller through an experiment "
        f"({', '.join(registry.names())})",
        description="Run every environment of an experiment with one controller and "
        "write the tidy run rows (and the kept time series) as parquet.",
    )
    # no argparse choices: a plugin experiment is registered when the config is
    # loaded (its `plugins` key), after the arguments are parsed
    p.add_argument(
        "experiment",
        help=f"a registered experiment ({', '.join(registry.names())} and any a "
        "module of the config's plugins registers)",
    )
    p.add_argument(
        "--controller",
        required=True,
        help="a controller of the config (one of "
        f"{', '.join(ALL_CONTROLLERS)} in the default one)",
    )
    p.add_argument("--channels", metavar="FILE", help="uneven channels parquet")
    p.add_argument("--shard", type=int, default=0, help="shard index k (uneven)")
    p.add_argument(
        "--n-shards", type=int, default=1, help="number of shards N (uneven)"
    )
    p.add_argument(
        "--weights", metavar="JSON", help="learned weights (for shc_learned*)"
    )
    add_config_options(p)
    p.add_argument(
        "--out",
        required=True,
        metavar="RUNS.parquet",
        help="run table: one row per run (environment), SPEC §8",
    )
    p.add_argument("--series", metavar="SERIES.parquet", help="kept time series")
    p.add_argument(
        "--threads",
        type=int,
        default=1,
        help="runs simulated at a time, in threads; each run's bytes are the same "
        "whatever the number (default: 1)",
    )
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    import sys

    from shcsnake.config import config_hash
    from shcsnake.experiments import run_experiment
    from shcsnake.io import check_output, output_set, write_parquet

    cfg = config_from_args(args)
    try:
        exp = registry.experiment(args.experiment)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    if args.controller not in controllers(cfg):
        raise UsageError(
            f"unknown controller '{args.controller}' "
            f"(choose from {', '.join(controllers(cfg))})"
        )
    if args.n_shards < 1 or not 0 <= args.shard < args.n_shards:
        raise UsageError(
            f"need 0 <= --shard < --n-shards, got {args.shard} of {args.n_shards}"
        )
    check_workers("--threads", args.threads)
    if exp.needs_channels and not args.channels:
        raise UsageError(f"the {exp.name} experiment needs --channels FILE")
    duration = exp.duration(cfg)
    check_duration(f"{exp.config_section}.duration", duration, cfg)
    outputs = [p for p in (args.out, args.series) if p]
    if args.out == args.series:
        raise UsageError("--out and --series must name different files")
    for path in outputs:
        check_output(path)
    weights = weights_for(cfg, args.controller, args.weights)
    channels = None
    if exp.needs_channels and hasattr(exp, "read_channels"):
        try:
            channels = exp.read_channels(args.channels)
        except (OSError, ValueError) as exc:
            raise UsageError(f"--channels {args.channels}: {exc}") from None
    elif exp.needs_channels:
        channels = read_channels_table(args.channels, "--channels")
    runs, series = run_experiment(
        cfg,
        args.experiment,
        args.controller,
        channels=channels,
        shard=args.shard,
        n_shards=args.n_shards,
        weights=weights,
        progress=not args.quiet,
        threads=args.threads,
    )
    if runs.empty and not exp.needs_channels:
        raise UsageError(f"the {exp.name} experiment has no environments")
    if runs.empty:
        raise UsageError(
            f"shard {args.shard} of {args.n_shards} has no channels: {args.channels} "
            f"has {channels['channel'].nunique()} below {exp.config_section}'s "
            "number of channels"
        )
    meta = {"config_hash": config_hash(cfg), "experiment": args.experiment}
    with output_set(*outputs) as temps:
        for frame, tmp in zip((runs, series), temps, strict=False):
            write_parquet(frame, tmp, meta)
    for _, r in runs[runs["status"] == "diverged"].iterrows():
        print(f"warning: {r['reason']}", file=sys.stderr)
    return 0
