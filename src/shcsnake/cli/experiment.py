"""``shcsnake experiment NAME [TASK]``: every stage of one registered experiment.

    shcsnake experiment NAME --controller C --config CFG [--channels CH] \\
        [--shard K --n-shards N] [--weights W.json] --out RUNS.parquet [--series S]
    shcsnake experiment NAME channels --config CFG --out CH.parquet
    shcsnake experiment NAME merge --config CFG --runs SHARD.parquet ... --out RUNS
    shcsnake experiment NAME report --config CFG [--channels CH] --runs R ... \\
        [--series S ...] --out DIR

``run`` (the default task): all runs of one controller in the experiment (or one shard
of its environments), the tidy run rows and the kept series. ``channels``: a channel
experiment's seeded channels table. ``merge``: a sharded experiment's shard tables of
one controller as one table, in the study's order. ``report``: an experiment's own
report (statistics, table, figures; :mod:`shcsnake.experiment_report`). The same
command serves every experiment a module of the config's ``plugins`` registers.
"""

from __future__ import annotations

import argparse
import json
from typing import Any

from shcsnake import environments as registry
from shcsnake.cli import UsageError
from shcsnake.cli._common import (
    add_config_options,
    check_duration,
    check_workers,
    config_from_args,
    read_channels_table,
    read_parquet_table,
    weights_for,
)

TASKS = ("run", "channels", "merge", "report")
#: The columns ``report`` reads of the run tables and of the kept series.
REPORT_RUN_COLUMNS = ("controller", "status", "v_avg", "cot", "progress")
REPORT_SERIES_COLUMNS = ("controller", "environment", "t", "x_cm", "y_cm")


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "experiment",
        help="run, merge or report an experiment "
        f"({', '.join(registry.names())}); make a channel experiment's channels",
        description=__doc__.splitlines()[0],
    )
    # no argparse choices: a plugin experiment is registered when the config is
    # loaded (its `plugins` key), after the arguments are parsed
    p.add_argument(
        "experiment",
        help=f"a registered experiment ({', '.join(registry.names())} and any a "
        "module of the config's plugins registers)",
    )
    p.add_argument("task", nargs="?", default="run", choices=TASKS,
                   help="what to make (default: run)")  # fmt: skip
    p.add_argument("--controller", help="a controller of the config (task run)")
    p.add_argument("--channels", metavar="FILE", help="the channels table")
    p.add_argument("--shard", type=int, default=0, help="shard index k")
    p.add_argument("--n-shards", type=int, default=1, help="number of shards N")
    p.add_argument("--weights", metavar="JSON", help="learned weights (task run)")
    p.add_argument("--runs", nargs="+", default=[], help="run tables (merge, report)")
    add_config_options(p)
    p.add_argument(
        "--out", required=True, metavar="PATH",
        help="run: the run table (one row per run, SPEC §8); channels: the channels "
        "table; merge: the merged table; report: the report's directory",
    )  # fmt: skip
    p.add_argument("--series", nargs="*", default=[], metavar="SERIES.parquet",
                   help="run: the kept time series; report: every kept series")  # fmt: skip
    p.add_argument(
        "--threads", type=int, default=1,
        help="runs simulated at a time, in threads; each run's bytes are the same "
        "whatever the number (default: 1)",
    )  # fmt: skip
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    cfg = config_from_args(args)
    try:
        exp = registry.experiment(args.experiment)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    task = {"run": _run, "channels": _channels, "merge": _merge, "report": _report}
    return task[args.task](args, cfg, exp)


def _read_channels(args: argparse.Namespace, exp: Any) -> Any:
    """The experiment's channels table of ``--channels``."""
    if not args.channels:
        raise UsageError(f"the {exp.name} experiment needs --channels FILE")
    if exp.name == "uneven":  # the uneven channels' own checks (walls apart, finite)
        return read_channels_table(args.channels, "--channels")
    try:
        return exp.read_channels(args.channels)
    except (OSError, ValueError) as exc:
        raise UsageError(f"--channels {args.channels}: {exc}") from None


def _run(args: argparse.Namespace, cfg: dict[str, Any], exp: Any) -> int:
    import sys

    from shcsnake.config import config_hash
    from shcsnake.experiments import run_experiment
    from shcsnake.io import check_output, output_set, write_parquet
    from shcsnake.study import Study

    study = Study.from_config(cfg)
    if args.controller not in study.controllers:
        raise UsageError(
            f"unknown controller '{args.controller}' (choose from "
            f"{', '.join(study.order)})"
        )
    if args.n_shards < 1 or not 0 <= args.shard < args.n_shards:
        raise UsageError(
            f"need 0 <= --shard < --n-shards, got {args.shard} of {args.n_shards}"
        )
    check_workers("--threads", args.threads)
    if len(args.series) > 1:
        raise UsageError("--series names one file (the kept series of the runs)")
    series_out = args.series[0] if args.series else None
    check_duration(f"{exp.config_section}.duration", exp.duration(cfg), cfg)
    if args.out == series_out:
        raise UsageError("--out and --series must name different files")
    outputs = [p for p in (args.out, series_out) if p]
    for path in outputs:
        check_output(path)
    weights = weights_for(cfg, args.controller, args.weights)
    channels = _read_channels(args, exp) if exp.needs_channels else None
    runs, series = run_experiment(
        cfg, args.experiment, args.controller, channels=channels, shard=args.shard,
        n_shards=args.n_shards, weights=weights, progress=not args.quiet,
        threads=args.threads, study=study,
    )  # fmt: skip
    if runs.empty and not exp.needs_channels:
        raise UsageError(f"the {exp.name} experiment has no environments")
    if runs.empty:
        raise UsageError(
            f"shard {args.shard} of {args.n_shards} has no channels: {args.channels} "
            f"has no channel the config's {exp.config_section} runs"
        )
    meta = {"config_hash": config_hash(cfg), "experiment": args.experiment}
    with output_set(*outputs) as temps:
        for frame, tmp in zip((runs, series), temps, strict=False):
            write_parquet(frame, tmp, meta)
    for _, r in runs[runs["status"] == "diverged"].iterrows():
        print(f"warning: {r['reason']}", file=sys.stderr)
    return 0


def _channels(args: argparse.Namespace, cfg: dict[str, Any], exp: Any) -> int:
    from shcsnake.io import check_output

    if not exp.needs_channels:
        raise UsageError(f"the {exp.name} experiment has no channels table")
    check_output(args.out)
    if not args.out.lower().endswith(".parquet"):
        raise UsageError(f"--out must name a .parquet file, got {args.out}")
    try:
        table = exp.generate_channels(cfg)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    exp.write_channels(table, args.out, cfg)
    print(json.dumps({"out": args.out, "rows": len(table)}))
    return 0


def _merge(args: argparse.Namespace, cfg: dict[str, Any], exp: Any) -> int:
    from shcsnake import controllers
    from shcsnake.aggregate import aggregate_runs, make_provenance, write_runs
    from shcsnake.io import check_output

    if not args.runs:
        raise UsageError("merge needs --runs SHARD.parquet ...")
    check_output(args.out)
    frames = [read_parquet_table(p, "--runs") for p in args.runs]
    try:
        df = aggregate_runs(frames, controllers(cfg))  # in the order of the ids
    except ValueError as exc:  # a label outside its categories, no controller column
        raise UsageError(f"--runs {', '.join(args.runs)}: {exc}") from None
    write_runs(df, args.out, make_provenance(df))
    print(f"wrote {len(df)} rows from {len(args.runs)} tables to {args.out}")
    return 0


def _report(args: argparse.Namespace, cfg: dict[str, Any], exp: Any) -> int:
    from pathlib import Path

    import pandas as pd

    from shcsnake.experiment_report import write_report

    if not exp.reported:
        raise UsageError(f"the {exp.name} experiment has no report of its own")
    if not args.runs:
        raise UsageError("report needs --runs RUNS.parquet ...")
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise UsageError(f"--out {out} exists and is not a directory")
    columns = (*REPORT_RUN_COLUMNS, *((exp.group_column,) if exp.group_column else ()))
    runs = pd.concat([read_parquet_table(p, "--runs", columns) for p in args.runs],
                     ignore_index=True)  # fmt: skip
    series = (pd.concat([read_parquet_table(p, "--series", REPORT_SERIES_COLUMNS)
                         for p in args.series], ignore_index=True)
              if args.series else pd.DataFrame())  # fmt: skip
    channels = _read_channels(args, exp) if exp.needs_channels else None
    write_report(exp, cfg, runs, series, channels, out)
    print(json.dumps({"out": str(out), "runs": len(runs)}))
    return 0
