"""Supplementary Figure S2: convergence of the bootstrapped COT intervals (§3.3).

For each controller, the 95 % BCa (solid) and percentile (dashed) interval of the mean
COT over the uneven channels, computed on the first B resamples of one bootstrap
distribution (:func:`shcsnake.stats.bootstrap_convergence`), against B. The dotted
lines mark the interval of ``results/stats/cot/bca.csv``, the grey bands each bound's
Monte-Carlo error (its spread over independent bootstrap seeds, ``<bound>_mcse``) and
the ticks the B from which on the BCa bound stays inside that band
(:func:`shcsnake.stats.stable_from`): where the bound has stabilised.

:func:`plot_convergence` is shared with Figure S3 (velocity).
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from shcsnake.figures._style import (
    controller_color,
    controller_label,
    controllers_present,
    new_figure,
    panel_label,
    require_columns,
    style_context,
)

__all__ = ["convergence_by_group", "plot_convergence", "plot_figS2"]

CONVERGENCE_COLUMNS = ("group", "n_resamples", "method", "lower", "upper")


def convergence_by_group(
    runs: pd.DataFrame,
    value: str,
    *,
    seed: int,
    n_resamples: int,
    step: int | None = None,
    confidence: float = 0.95,
    group: str = "controller",
) -> pd.DataFrame:
    """Bootstrap convergence of every group's interval (Figs. S2–S3).

    Group ``k`` (in :func:`shcsnake.stats.group_order`) draws from
    ``group_rng(seed, k)`` as in :func:`shcsnake.stats.bca_by_group`, so the last BCa
    row of each group equals its entry of ``bca.csv`` for the same runs, seed and B.

    Parameters
    ----------
    runs : DataFrame
        Already filtered run rows (uneven channels, ``status == "ok"``).
    value : str
        Metric column (``v_avg`` or ``cot``).
    seed : int
        Root seed (the config's ``seed``).
    n_resamples : int
        Length B of the bootstrap distribution.
    step : int, optional
        Prefix increment (default B/100, at least 1).
    confidence : float
    group : str
        Grouping column.

    Returns
    -------
    DataFrame
        ``group, n_resamples, method, lower, upper, reason``.
    """
    from shcsnake.stats import bootstrap_convergence, group_order, group_rng

    require_columns(runs, [group, value], "runs")
    if step is None:
        step = max(1, n_resamples // 100)
    frames = []
    for k, label in enumerate(group_order(runs, group)):
        x = runs.loc[runs[group] == label, value].to_numpy(float)
        conv = bootstrap_convergence(
            x,
            rng=group_rng(seed, k),
            n_resamples=n_resamples,
            step=step,
            confidence=confidence,
        )
        conv.insert(0, "group", str(label))
        frames.append(conv)
    if not frames:
        return pd.DataFrame(columns=[*CONVERGENCE_COLUMNS, "reason"])
    return pd.concat(frames, ignore_index=True)


def plot_convergence(
    convergence: pd.DataFrame,
    *,
    ylabel: str,
    bca: pd.DataFrame | None = None,
    title: str | None = None,
) -> Figure:
    """Small multiples of interval bounds against the number of resamples.

    Parameters
    ----------
    convergence : DataFrame
        ``group, n_resamples, method ("BCa" | "percentile"), lower, upper``.
    ylabel : str
        Label of the metric axis (with units).
    bca : DataFrame, optional
        ``bca.csv`` (``group, lower, upper``): final intervals, drawn dotted.
    title : str, optional
        Figure title.

    Returns
    -------
    Figure
        One axis per group (panel letters A, B, …).
    """
    require_columns(convergence, CONVERGENCE_COLUMNS, "convergence")
    groups = controllers_present(convergence["group"].astype(str))
    n = max(len(groups), 1)
    ncol = min(n, 3)
    nrow = math.ceil(n / ncol)
    final = None
    if bca is not None and not bca.empty:
        final = bca.set_index(bca["group"].astype(str))
    with style_context():
        fig = new_figure(7.2, 2.3 * nrow + 0.3)
        axes = np.atleast_1d(fig.subplots(nrow, ncol, squeeze=False).ravel())
        for ax, c in zip(axes, groups, strict=False):
            d = convergence[convergence["group"].astype(str) == c]
            col = controller_color(c)
            for method, ls, lw in (("BCa", "-", 1.1), ("percentile", "--", 0.8)):
                m = d[d["method"] == method].sort_values("n_resamples")
                if m.empty:
                    continue
                ax.plot(
                    m["n_resamples"],
                    m["upper"],
                    color=col,
                    ls=ls,
                    lw=lw,
                    label=f"{method} bounds",
                )
                ax.plot(m["n_resamples"], m["lower"], color=col, ls=ls, lw=lw)
            if final is not None and c in final.index:
                bca_series = d[d["method"] == "BCa"].sort_values("n_resamples")
                _draw_reported(ax, final.loc[c], bca_series)
            ax.set_title(controller_label(c), loc="left")
            ax.set_xlabel("Bootstrap resamples B")
            ax.set_ylabel(ylabel)
            ax.set_xscale("log")
            ax.grid(True, lw=0.3, color="0.88")
        for ax in axes[len(groups) :]:
            ax.set_visible(False)
        if groups:
            _legend(axes, len(groups), final)
        for ax, letter in zip(axes[: len(groups)], "ABCDEFGHIJ", strict=False):
            panel_label(ax, letter)
        if title:
            fig.suptitle(title, fontsize=8.5)
    return fig


def _legend(axes, n_groups: int, final: pd.DataFrame | None) -> None:
    """The legend, in the first empty panel when there is one."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    handles, labels = axes[0].get_legend_handles_labels()
    if final is not None:
        handles.append(Line2D([], [], color="k", ls=":", lw=0.7))
        labels.append("reported 95 % BCa interval")
        if {"lower_mcse", "upper_mcse"} <= set(final.columns):
            handles += [
                Patch(color="0.82"),
                Line2D([], [], color="k", marker="|", ls="none", ms=6),
            ]
            labels += [
                "± its Monte-Carlo error (bootstrap seeds)",
                "bound stable from this B on",
            ]
    spare = axes[n_groups:]
    if len(spare):
        spare[0].set_visible(True)
        spare[0].axis("off")
        spare[0].legend(handles, labels, loc="center", fontsize=6.5)
    else:
        axes[0].legend(handles, labels, loc="best", fontsize=6)


def _draw_reported(ax, row: pd.Series, bca_series: pd.DataFrame) -> None:
    """The reported bounds (dotted), their Monte-Carlo error band and, ticked and
    labelled with its B, where each BCa prefix bound stabilises
    (:func:`shcsnake.stats.stable_from`)."""
    from shcsnake.stats import stable_from

    for bound in ("lower", "upper"):
        y = float(row[bound])
        if not np.isfinite(y):
            continue
        ax.axhline(y, color="k", ls=":", lw=0.7)
        err = float(row.get(f"{bound}_mcse", np.nan))
        if not np.isfinite(err):
            continue
        ax.axhspan(y - err, y + err, color="0.82", lw=0, zorder=0)
        b = stable_from(bca_series["n_resamples"], bca_series[bound], y, err)
        if b is not None:
            ax.plot([b], [y], marker="|", ms=8, mew=1.2, color="k", zorder=5)
            ax.annotate(f"{b:,}", (b, y), xytext=(0, 5), textcoords="offset points",
                        ha="center", va="bottom", fontsize=5.5)  # fmt: skip


def plot_figS2(convergence: pd.DataFrame, bca: pd.DataFrame | None = None) -> Figure:
    """Figure S2: convergence of the COT intervals (uneven channels).

    Parameters
    ----------
    convergence : DataFrame
        :func:`convergence_by_group` of ``cot``.
    bca : DataFrame, optional
        ``results/stats/cot/bca.csv``.
    """
    return plot_convergence(
        convergence,
        ylabel="Mean cost of transport",
        bca=bca,
        title="Convergence of the bootstrapped 95 % intervals of the mean COT",
    )
