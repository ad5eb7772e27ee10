"""The report of an experiment that has its own (``Experiment.reported``: the bend and
junction channels, issue 22, and any plugin experiment): statistics, a table, figures.

For each group of its runs (``Experiment.report_groups``, the values of its
``group_column``; one group ``all`` without one; the bends experiment's are the channel
types S and T) and metric (v_avg, COT; along the centre line's arc length in a channel),
the valid runs (status ``ok``, SPEC §5's exclusions applied) get Kruskal–Wallis over the
controllers, Dunn–Šidák pairs and BCa intervals (:func:`shcsnake.stats.run_stats`, the
paper's §3.3 tests), written to ``<out>/stats/<group>/<metric>/{kruskal,dunn,bca}.csv``.
The table (``<out>/table.{csv,md,tex}``) has one row per group and controller: valid
runs, v_avg and COT with their BCa intervals, the Kruskal–Wallis p of the group, the
progress categories (% of valid runs) and the experiment's own columns
(``Experiment.report_row``: for T channels the exits taken and when).
``<out>/kruskal.txt`` has one line per group and metric; the figures
(``Experiment.report_figures``) are drawn by ``Experiment.plot_report``. Every file's
path is :func:`shcsnake.layout.report_files`'s.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd

from shcsnake import layout
from shcsnake.progress import PROGRESS_CATEGORIES

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from shcsnake.environments.base import Experiment

__all__ = [
    "FIGURES",
    "METRICS",
    "kruskal_lines",
    "number",
    "report_stats",
    "report_table",
    "valid_runs",
    "write_report",
]

METRICS = ("v_avg", "cot")


def _metrics(exp: Experiment, runs, series, channels, stats_dir, order) -> Figure:
    from shcsnake.figures.future import plot_future_metrics

    return plot_future_metrics(
        runs, stats_dir, order, exp.report_groups, exp.group_column, METRICS
    )


def _trajectories(exp: Experiment, runs, series, channels, stats_dir, order) -> Figure:
    from shcsnake.figures.future import plot_future_trajectories

    return plot_future_trajectories(channels, series, order)


#: The report's own figures, which any reported experiment may list in its
#: ``report_figures``: the velocity and COT panels (per group), the trajectories over
#: an S and T channels table. Another figure is the experiment's ``plot_report``.
FIGURES = {"metrics": _metrics, "trajectories": _trajectories}


def valid_runs(runs: pd.DataFrame) -> pd.DataFrame:
    """The runs that count: status ``ok`` (not excluded, not diverged)."""
    return runs[runs["status"] == "ok"]


def _group(exp: Experiment, runs: pd.DataFrame, group: str) -> pd.DataFrame:
    """The runs of one of ``exp``'s report groups."""
    return runs if exp.group_column is None else runs[runs[exp.group_column] == group]


def report_stats(
    exp: Experiment, runs: pd.DataFrame, cfg: dict[str, Any], out_dir: str | Path,
    order: Sequence[str],
) -> dict[tuple[str, str], Any]:  # fmt: skip
    """Kruskal–Wallis, Dunn–Šidák and BCa of each metric per group, written under
    ``out_dir/<group>/<metric>/``; returns the results by (group, metric)."""
    from shcsnake.stats import run_stats

    st = cfg["stats"]
    ok = valid_runs(runs)
    out = {}
    for group in exp.report_groups:
        sub = _group(exp, ok, group)
        sub = sub.assign(controller=sub["controller"].astype(str))
        for metric in METRICS:
            out[group, metric] = run_stats(
                sub, metric, "controller", Path(out_dir) / group / metric,
                seed=int(cfg["seed"]), n_resamples=int(st["n_resamples"]),
                confidence=float(st["confidence"]), order=list(order),
            )  # fmt: skip
    return out


def _interval(bca: pd.DataFrame, controller: str) -> tuple[float, float, float]:
    row = bca[bca["group"].astype(str) == controller]
    if row.empty:
        return (np.nan, np.nan, np.nan)
    r = row.iloc[0]
    return float(r["mean"]), float(r["lower"]), float(r["upper"])


def _row(
    exp: Experiment, group: str, mine: pd.DataFrame, controller: str,
    stats: dict[str, tuple[pd.Series, pd.DataFrame]],
) -> tuple[dict[str, Any], dict[str, str]]:  # fmt: skip
    """One controller's row of the table in ``group``, and how it is shown."""
    runs_c = mine[mine["controller"].astype(str) == controller]
    ok_c = valid_runs(runs_c)
    row: dict[str, Any] = {exp.group_column: group} if exp.group_column else {}
    row.update(controller=controller, n_runs=len(runs_c), n_valid=len(ok_c))
    for m, (kw, bca) in stats.items():
        mean, lo, hi = _interval(bca, controller)
        row.update({m: mean, f"{m}_lower": lo, f"{m}_upper": hi,
                    f"{m}_kruskal_p": float(kw["p"])})  # fmt: skip
    n_ok = max(len(ok_c), 1)
    for cat in PROGRESS_CATEGORIES:
        row[f"{cat}_pct"] = 100.0 * (ok_c["progress"] == cat).sum() / n_ok
    row.update(exp.report_row(group, runs_c))
    shown = {"type": group} if exp.group_column else {}
    shown.update({
        "controller": controller, "valid": f"{len(ok_c)}/{len(runs_c)}",
        "v_avg (m/s) [95% BCa]": _fmt(row["v_avg"], row["v_avg_lower"],
                                      row["v_avg_upper"]),
        "COT [95% BCa]": _fmt(row["cot"], row["cot_lower"], row["cot_upper"]),
        "continual/intermittent/ceased %": "/".join(
            f"{row[f'{cat}_pct']:.0f}" for cat in PROGRESS_CATEGORIES),
    })  # fmt: skip
    shown.update(exp.report_shown(group, row))
    return row, shown


def report_table(
    exp: Experiment, runs: pd.DataFrame, stats_dir: str | Path, order: Sequence[str]
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The table (numbers) and its display (formatted), module docstring."""
    rows, shown = [], []
    for group in exp.report_groups:
        mine = _group(exp, runs, group)
        stats = {
            m: (pd.read_csv(Path(stats_dir) / group / m / "kruskal.csv").iloc[0],
                pd.read_csv(Path(stats_dir) / group / m / "bca.csv"))
            for m in METRICS
        }  # fmt: skip
        for c in order:
            row, show = _row(exp, group, mine, c, stats)
            rows.append(row)
            shown.append(show)
    return pd.DataFrame(rows), pd.DataFrame(shown)


def number(x: float, fmt: str = ".1f") -> str:
    """``x`` formatted, or a dash when it is not finite."""
    return "—" if not np.isfinite(x) else format(x, fmt)


def _fmt(mean: float, lo: float, hi: float) -> str:
    if not np.isfinite(mean):
        return "—"
    return f"{mean:.3g} [{number(lo, '.3g')}, {number(hi, '.3g')}]"


def kruskal_lines(exp: Experiment, stats_dir: str | Path) -> list[str]:
    """One line per group and metric: Kruskal–Wallis H, p, n."""
    out = []
    for group in exp.report_groups:
        for m in METRICS:
            k = pd.read_csv(Path(stats_dir) / group / m / "kruskal.csv").iloc[0]
            out.append(f"{group} {m}: H = {k['H']:.3g}, p = {k['p']:.3g}, "
                       f"n = {int(k['n_total'])} ({int(k['n_groups'])} controllers)")  # fmt: skip
    return out


def write_report(
    exp: Experiment, cfg: dict[str, Any], runs: pd.DataFrame, series: pd.DataFrame,
    channels: Any, out: str | Path,
) -> list[str]:  # fmt: skip
    """Every file of ``exp``'s report under ``out`` (its report directory), as one set
    (all or none); returns their paths relative to ``out``. Without kept series the
    figures that need them are left out (``Experiment.report_figures``)."""
    from shcsnake.figures._style import save_figure
    from shcsnake.io import check_output, output_tree, write_parquet
    from shcsnake.tables import write_table

    order = exp.controllers(cfg)
    files = layout.report_files(exp, with_series=len(series) > 0)
    figures = [f for f in exp.report_figures(len(series) > 0)]
    names = [*files.values(), *(layout.report_figure(f, "pdf") for f in figures)]
    names += layout.report_stats_files(exp, METRICS)
    for name in names:
        check_output(Path(out) / name)
    with output_tree(out, names) as work:
        write_parquet(runs, work / files["runs"], {"experiment": exp.name})
        stats = work / layout.REPORT_STATS
        report_stats(exp, runs, cfg, stats, order)
        table, display = report_table(exp, runs, stats, order)
        table_path = work / files["table"]
        write_table(table, table_path.parent, table_path.stem, exp.report_title,
                    display)  # fmt: skip
        (work / files["kruskal"]).write_text(
            "\n".join(kruskal_lines(exp, stats)) + "\n"
        )
        for f in figures:
            draw = FIGURES.get(f)
            args = (runs, series, channels, stats, order)
            fig = draw(exp, *args) if draw else exp.plot_report(f, *args)
            (work / files[f]).parent.mkdir(parents=True, exist_ok=True)
            save_figure(fig, work / files[f])
    return names
