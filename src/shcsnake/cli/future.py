"""``shcsnake future``: the S and T channels of issue 22.

    shcsnake future channels --config CFG --out results/future/channels.parquet
    shcsnake future report --config CFG --channels CH --runs R.parquet ... \\
        --series S.parquet ... --out results/future

``channels`` writes one row per vertex (``kind, channel, part, index, x, y``) of
every S and T channel; ``report`` writes, from the runs of ``shcsnake experiment
future``, ``runs.parquet``, the statistics per channel type (``stats/``), the table
(``table.{csv,md,tex}``) and the figures (``figures/trajectories.png``,
``figures/metrics.png``, with PDFs).
"""

from __future__ import annotations

import argparse
import json

from shcsnake.cli import UsageError
from shcsnake.cli._common import add_config_options, config_from_args


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "future", help="S and T channels (issue 22): channels, statistics, table, figures",
        description=__doc__.splitlines()[0],
    )  # fmt: skip
    sub = p.add_subparsers(dest="future_command", required=True)
    c = sub.add_parser("channels", help="generate the seeded S and T channels")
    c.add_argument("--out", required=True, help="output parquet file")
    add_config_options(c)
    c.set_defaults(func=run_channels)
    r = sub.add_parser("report", help="statistics, table and figures of the runs")
    r.add_argument("--channels", required=True, help="the future channels table")
    r.add_argument("--runs", nargs="+", required=True, help="run tables (parquet)")
    r.add_argument("--series", nargs="*", default=[], help="kept series (parquet)")
    r.add_argument("--out", required=True, help="output directory")
    add_config_options(r)
    r.set_defaults(func=run_report)


def run_channels(args: argparse.Namespace) -> int:
    from shcsnake import __version__
    from shcsnake.channels_future import generate_table
    from shcsnake.io import check_output, write_parquet

    cfg = config_from_args(args)
    check_output(args.out)
    try:
        df = generate_table(cfg["seed"], cfg["future"])
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    meta = {"seed": cfg["seed"], "params": cfg["future"], "version": __version__}
    write_parquet(df, args.out, meta)
    print(json.dumps({"out": args.out, "rows": len(df)}))
    return 0


def run_report(args: argparse.Namespace) -> int:
    from pathlib import Path

    import pandas as pd

    from shcsnake.figures._style import save_figure
    from shcsnake.figures.future import plot_future_metrics, plot_future_trajectories
    from shcsnake.future_report import future_stats, future_table, kruskal_lines
    from shcsnake.io import write_parquet
    from shcsnake.tables import write_table

    cfg = config_from_args(args)
    order = list(cfg["future"]["controllers"])
    out = Path(args.out)
    try:
        runs = pd.concat([pd.read_parquet(p) for p in args.runs], ignore_index=True)
        series = (pd.concat([pd.read_parquet(p) for p in args.series], ignore_index=True)
                  if args.series else pd.DataFrame())  # fmt: skip
        channels = pd.read_parquet(args.channels)
    except OSError as exc:
        raise UsageError(str(exc)) from None
    out.mkdir(parents=True, exist_ok=True)
    write_parquet(runs, out / "runs.parquet", {"experiment": "future"})
    future_stats(runs, cfg, out / "stats", order)
    table, display = future_table(runs, out / "stats", order)
    title = "S and T channels: valid runs, v_avg and COT along the centre line (BCa)"
    write_table(table, out, "table", title, display)
    (out / "kruskal.txt").write_text("\n".join(kruskal_lines(out / "stats")) + "\n")
    figs = out / "figures"
    figs.mkdir(exist_ok=True)
    if len(series):
        save_figure(plot_future_trajectories(channels, series, order),
                    figs / "trajectories.png")  # fmt: skip
    save_figure(plot_future_metrics(runs, out / "stats", order), figs / "metrics.png")
    print(json.dumps({"out": str(out), "runs": len(runs)}))
    return 0
