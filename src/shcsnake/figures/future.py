"""Figures of an experiment's own report (:mod:`shcsnake.experiment_report`): velocity
and COT per controller and group (like Fig. 10C-D; the bend and junction channels'
groups are the channel types S and T, issue 22), and the trajectories over the S and T
channels (like Figure 10A)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from shcsnake.figures._style import (
    controller_color,
    controller_label,
    controller_marker,
    new_figure,
    panel_label,
    style_context,
)

__all__ = ["plot_future_metrics", "plot_future_trajectories"]


def plot_future_trajectories(
    channels: pd.DataFrame, series: pd.DataFrame, order: Sequence[str],
    examples: int = 2,
) -> Figure:  # fmt: skip
    """The walls and centre line of the first ``examples`` S and T channels, with the
    CM trajectory of every controller in each."""
    with style_context():
        fig = new_figure(3.0 * examples, 6.0)
        axes = fig.subplots(2, examples, squeeze=False)
        for r, kind in enumerate(("s", "t")):
            for k in range(examples):
                ax = axes[r, k]
                rows = channels[(channels["kind"] == kind) & (channels["channel"] == k)]
                if rows.empty:
                    ax.set_axis_off()
                    continue
                for (part, _), g in rows.groupby(["part", "index"], sort=True):
                    ax.plot(g["x"], g["y"], color="k" if part == "wall" else "0.6",
                            lw=0.8 if part == "wall" else 0.6,
                            ls="-" if part == "wall" else "--")  # fmt: skip
                env = f"{kind}:{k}"
                for c in order:
                    s = series[(series["environment"] == env)
                               & (series["controller"].astype(str) == c)]  # fmt: skip
                    if len(s):
                        ax.plot(s["x_cm"], s["y_cm"], color=controller_color(c), lw=1.0,
                                label=controller_label(c))  # fmt: skip
                ax.set_aspect("equal", adjustable="datalim")
                ax.set_title(f"{kind.upper()} channel {k}")
                ax.set_xlabel("x (m)")
                ax.set_ylabel("y (m)")
        axes[0, 0].legend(fontsize=6, loc="best")
        panel_label(axes[0, 0], "A")
        panel_label(axes[1, 0], "B")
    return fig


def plot_future_metrics(
    runs: pd.DataFrame, stats_dir: str | Path, order: Sequence[str],
    groups: Mapping[str, str] | None = None, column: str | None = "channel_type",
    metrics: Sequence[str] = ("v_avg", "cot"),
) -> Figure:  # fmt: skip
    """v_avg and COT (``metrics``) of the valid runs (status ``ok``) per controller
    (dots) with the BCa mean and interval of ``stats_dir/<group>/<metric>/bca.csv``
    (bars), one column per group (``groups``: value of ``column`` -> panel title; the
    S and T channel types by default; ``column`` None: one group, all runs)."""
    groups = {"S": "S channels", "T": "T channels"} if groups is None else groups
    ok = runs[runs["status"] == "ok"]
    jitter = np.random.default_rng(0)  # a plotting detail, as Fig. 10's dots
    with style_context():
        fig = new_figure(3.25 * len(groups), 5.0)
        axes = fig.subplots(2, len(groups), squeeze=False)
        for j, (kind, title) in enumerate(groups.items()):
            mine = ok if column is None else ok[ok[column] == kind]
            for i, m in enumerate(metrics):
                ax = axes[i, j]
                bca = pd.read_csv(Path(stats_dir) / kind / m / "bca.csv")
                for g, c in enumerate(order):
                    v = mine[mine["controller"].astype(str) == c][m].to_numpy()
                    x = g + jitter.uniform(-0.15, 0.15, v.size)
                    ax.plot(x, v, ls="none", marker=controller_marker(c), ms=3,
                            color=controller_color(c), alpha=0.6)  # fmt: skip
                    row = bca[bca["group"].astype(str) == c]
                    if len(row) and np.isfinite(row["mean"].iloc[0]):
                        mu, lo, hi = (
                            float(row[k].iloc[0]) for k in ("mean", "lower", "upper")
                        )
                        ax.errorbar(g + 0.3, mu, yerr=[[mu - lo], [hi - mu]], fmt="o",
                                    color="k", ms=3, capsize=2)  # fmt: skip
                ax.set_xticks(range(len(order)))
                ax.set_xticklabels([controller_label(c) for c in order], rotation=30,
                                   ha="right", fontsize=6)  # fmt: skip
                ax.set_ylabel("v_avg (m/s)" if m == "v_avg" else "COT")
                ax.set_title(title)
        panel_label(axes[0, 0], "A")
    return fig
