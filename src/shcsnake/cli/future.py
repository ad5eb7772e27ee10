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


#: The columns ``report`` reads: of the channels table, of the run tables (those of
#: ``shcsnake experiment future``) and of the kept series.
CHANNEL_COLUMNS = ("kind", "channel", "part", "index", "x", "y")
RUN_COLUMNS = ("controller", "channel_type", "status", "v_avg", "cot", "progress",
               "exit", "t_exit")  # fmt: skip
SERIES_COLUMNS = ("controller", "environment", "t", "x_cm", "y_cm")


def run_channels(args: argparse.Namespace) -> int:
    from shcsnake import __version__
    from shcsnake.channels_future import generate_table
    from shcsnake.io import atomic_path, check_output, write_parquet

    check_output(args.out)
    if not args.out.lower().endswith(".parquet"):
        raise UsageError(f"--out must name a .parquet file, got {args.out}")
    cfg = config_from_args(args)
    try:
        df = generate_table(cfg["seed"], cfg["future"])
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    meta = {"seed": cfg["seed"], "params": cfg["future"], "version": __version__}
    atomic_path(args.out, lambda tmp: write_parquet(df, tmp, meta))
    print(json.dumps({"out": args.out, "rows": len(df)}))
    return 0


def _report_files(with_series: bool) -> list[str]:
    """The files ``report`` writes, relative to ``--out``."""
    from shcsnake.future_report import CHANNEL_TYPES, METRICS

    names = ["runs.parquet", "table.csv", "table.md", "table.tex", "kruskal.txt"]
    names += [f"stats/{k}/{m}/{f}.csv" for k in CHANNEL_TYPES for m in METRICS
              for f in ("kruskal", "dunn", "bca")]  # fmt: skip
    figures = ["metrics", "trajectories"] if with_series else ["metrics"]
    return names + [f"figures/{f}.{ext}" for f in figures for ext in ("png", "pdf")]


def run_report(args: argparse.Namespace) -> int:
    from pathlib import Path

    import pandas as pd

    from shcsnake.cli._common import read_parquet_table
    from shcsnake.figures._style import save_figure
    from shcsnake.figures.future import plot_future_metrics, plot_future_trajectories
    from shcsnake.future_report import future_stats, future_table, kruskal_lines
    from shcsnake.io import check_output, output_tree, write_parquet
    from shcsnake.tables import write_table

    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise UsageError(f"--out {out} exists and is not a directory")
    cfg = config_from_args(args)
    order = list(cfg["future"]["controllers"])
    runs = pd.concat([read_parquet_table(p, "--runs", RUN_COLUMNS) for p in args.runs],
                     ignore_index=True)  # fmt: skip
    series = (pd.concat([read_parquet_table(p, "--series", SERIES_COLUMNS)
                         for p in args.series], ignore_index=True)
              if args.series else pd.DataFrame())  # fmt: skip
    channels = read_parquet_table(args.channels, "--channels", CHANNEL_COLUMNS)
    names = _report_files(len(series) > 0)  # the trajectories need kept series
    for name in names:
        check_output(out / name)
    with output_tree(out, names) as work:
        write_parquet(runs, work / "runs.parquet", {"experiment": "future"})
        future_stats(runs, cfg, work / "stats", order)
        table, display = future_table(runs, work / "stats", order)
        title = (
            "S and T channels: valid runs, v_avg and COT along the centre line (BCa)"
        )
        write_table(table, work, "table", title, display)
        (work / "kruskal.txt").write_text(
            "\n".join(kruskal_lines(work / "stats")) + "\n"
        )
        figs = work / "figures"
        figs.mkdir()
        if len(series):
            save_figure(plot_future_trajectories(channels, series, order),
                        figs / "trajectories.png")  # fmt: skip
        save_figure(plot_future_metrics(runs, work / "stats", order),
                    figs / "metrics.png")  # fmt: skip
    print(json.dumps({"out": str(out), "runs": len(runs)}))
    return 0
