"""Figure 10: the uneven channels (paper §3.3, Table 5).

(A) Example runs of the five study controllers in one uneven channel: walls, robot
snapshots and centre-of-mass path; (B) progress categories per controller (continual
black, intermittent blue, ceased red; SPEC §5); (C) velocity and (D) COT distributions
over the channels (dots and violins) with the 95 % BCa intervals of the mean (black).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pandas as pd
from matplotlib import cbook
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from shcsnake import _libm
from shcsnake.figures._style import (
    CONTROLLER_SHORT_LABELS,
    PROGRESS_COLORS,
    PROGRESS_ORDER,
    controller_color,
    controller_label,
    controllers_present,
    draw_robot,
    draw_walls,
    n_links,
    new_figure,
    no_data,
    panel_label,
    require_columns,
    style_context,
)
from shcsnake.progress import progress_percentages, valid_uneven_runs

__all__ = ["example_channel", "plot_fig10", "progress_table"]


def progress_table(runs: pd.DataFrame) -> pd.DataFrame:
    """Percentage of included runs per progress category and controller (Table 5).

    :func:`shcsnake.progress.progress_percentages` of the controllers present, in the
    study's order.

    Parameters
    ----------
    runs : DataFrame
        Run rows with ``controller, progress`` (uneven rows with ``status == "ok"``
        are used when those columns exist).

    Returns
    -------
    DataFrame
        Index: controllers in study order; columns ``continual, intermittent, ceased``
        (percent of that controller's runs) and ``n``.
    """
    require_columns(runs, ["controller", "progress"], "runs")
    present = controllers_present(valid_uneven_runs(runs)["controller"].astype(str))
    return progress_percentages(runs, present)


def _series_channel(series: pd.DataFrame) -> pd.Series:
    if "channel" in series.columns:
        return pd.to_numeric(series["channel"], errors="coerce")
    env = series["environment"].astype(str)
    return pd.to_numeric(env.str.partition(":")[2], errors="coerce")


def example_channel(runs: pd.DataFrame, series: pd.DataFrame) -> int:
    """Default channel of panel A: one where every controller's run is kept, ok, and
    the spread of the controllers' velocities is largest (ties: lowest channel id)."""
    ch = _series_channel(series)
    ctrl = series["controller"].astype(str)
    have = {c: set(ch[ctrl == c].dropna().astype(int)) for c in pd.unique(ctrl)}
    common = set.intersection(*have.values()) if have else set()
    if not common:
        raise ValueError("no channel has a kept time series for every controller")
    ok = valid_uneven_runs(runs)
    if {"channel", "v_avg"} <= set(ok.columns) and not ok.empty:
        ok = ok[ok["channel"].isin(common)]
        counts = ok.groupby("channel")["controller"].nunique()
        full = counts[counts == len(have)].index
        if len(full):
            spread = ok[ok["channel"].isin(full)].groupby("channel")["v_avg"]
            rng = (spread.max() - spread.min()).sort_index()
            return int(rng.idxmax())
    return int(min(common))


def gaussian_kde(x: np.ndarray, coords: np.ndarray) -> np.ndarray:
    """Gaussian kernel density of the sample ``x`` at ``coords``, with Scott's bandwidth
    factor n^(−1/5) times the sample's standard deviation (ddof 1): matplotlib's
    ``mlab.GaussianKDE(x, "scott").evaluate`` for 1-D data, written without its
    covariance and inverse (BLAS/LAPACK) and with the host-independent ``exp``.

    >>> d = gaussian_kde(np.array([0.0, 1.0]), np.array([0.5]))
    >>> round(float(d[0]), 4)  # σ = 0.7071 · 2^(−1/5) = 0.6156; 2 φ(0.812) / (2 σ)
    0.466
    """
    x = np.asarray(x, dtype=np.float64)
    sigma = x.size ** (-0.2) * float(np.std(x, ddof=1))
    z = (np.asarray(coords, dtype=np.float64)[:, None] - x[None, :]) / sigma
    total = _libm.exp(-0.5 * z * z).sum(axis=1)
    return total / (x.size * sigma * math.sqrt(2.0 * math.pi))


def _strip(ax, groups, values, bca: pd.DataFrame | None, log: bool) -> None:
    """Violins, jittered dots and BCa intervals of ``values`` (list per group)."""
    rng = np.random.default_rng(0)  # fixed jitter: deterministic figure
    pos = np.arange(len(groups))
    for i, (c, v) in enumerate(zip(groups, values, strict=True)):
        v = np.asarray(v, dtype=float)
        v = v[np.isfinite(v) & ((v > 0) if log else True)]
        col = controller_color(c)
        if v.size >= 2 and np.ptp(v) > 0:
            # the density is estimated in log space for a log axis, drawn in data space
            data = _libm.log10(v) if log else v
            vp = cbook.violin_stats(data, gaussian_kde)
            if log:
                for st in vp:
                    st["coords"] = _libm.power(10.0, st["coords"])
            parts = ax.violin(vp, positions=[i], widths=0.8, showextrema=False)
            for body in parts["bodies"]:
                body.set_facecolor(col)
                body.set_edgecolor("none")
                body.set_alpha(0.25)
        jit = rng.uniform(-0.18, 0.18, v.size)
        ax.plot(
            i + jit,
            v,
            "o",
            ms=2.6,
            color=col,
            mec="white",
            mew=0.3,
            alpha=0.9,
            zorder=3,
        )
    if bca is not None and not bca.empty:
        b = bca.set_index(bca["group"].astype(str))
        for i, c in enumerate(groups):
            if c not in b.index:
                continue
            r = b.loc[c]
            lo, hi, m = float(r["lower"]), float(r["upper"]), float(r["mean"])
            if np.isfinite(lo) and np.isfinite(hi):
                ax.plot(
                    [i + 0.3, i + 0.3],
                    [lo, hi],
                    color="k",
                    lw=1.6,
                    solid_capstyle="butt",
                    zorder=4,
                )
                for y in (lo, hi):
                    ax.plot([i + 0.24, i + 0.36], [y, y], color="k", lw=1.0, zorder=4)
            if np.isfinite(m):
                ax.plot(i + 0.3, m, "o", color="k", ms=3, zorder=5)
    ax.set_xticks(pos, [CONTROLLER_SHORT_LABELS.get(c, c) for c in groups])
    ax.tick_params(axis="x", labelsize=6)
    ax.set_xlim(-0.6, len(groups) - 0.4)
    if log:
        ax.set_yscale("log")


def plot_fig10(
    runs: pd.DataFrame,
    channels: pd.DataFrame,
    series: pd.DataFrame,
    bca_v_avg: pd.DataFrame | None = None,
    bca_cot: pd.DataFrame | None = None,
    *,
    robot: Any,
    channel: int | None = None,
    snapshot_every: float = 10.0,
    cot_log: bool = True,
) -> Figure:
    """Figure 10 from the uneven-channel run rows, walls, series and BCa intervals.

    Parameters
    ----------
    runs : DataFrame
        Run rows (``controller, channel, status, progress, v_avg, cot``); uneven rows
        with ``status == "ok"`` enter panels B–D.
    channels : DataFrame
        Wall vertices ``channel, x, y_lower, y_upper`` (results/channels/uneven.parquet).
    series : DataFrame
        Thinned uneven series (``controller, environment, t, x_cm, y_cm, theta_1..6``).
    bca_v_avg, bca_cot : DataFrame, optional
        ``results/stats/{v_avg,cot}/bca.csv``: ``group, mean, lower, upper``.
    robot : shcsnake.robot.Robot
        Link geometry for the snapshots.
    channel : int, optional
        Channel of panel A (default :func:`example_channel`).
    snapshot_every : float, s
        Time between robot snapshots in panel A.
    cot_log : bool
        Logarithmic COT axis.

    Returns
    -------
    Figure
        One axis per controller in panel A, then B, C, D.
    """
    require_columns(runs, ["controller", "progress", "v_avg", "cot"], "runs")
    require_columns(channels, ["channel", "x", "y_lower", "y_upper"], "channels")
    links = n_links(series)
    cols = ["controller", "t", "x_cm", "y_cm", "theta_1"]
    cols += [f"theta_{i + 1}" for i in range(1, links)]
    require_columns(series, cols, "series")
    if "channel" not in series.columns:
        require_columns(series, ["environment"], "series")
    if channel is None:
        channel = example_channel(runs, series)
    s_ch = _series_channel(series)
    s_ctrl = series["controller"].astype(str)
    ok = valid_uneven_runs(runs)
    ok_ctrl = ok["controller"].astype(str)
    groups = controllers_present(list(ok_ctrl) + list(s_ctrl))
    example = [c for c in groups if ((s_ctrl == c) & (s_ch == channel)).any()]
    walls = channels[channels["channel"] == channel].sort_values("x")
    if walls.empty:
        raise ValueError(f"channel {channel} not in the channels table")
    examples = {
        c: series[(s_ctrl == c) & (s_ch == channel)].sort_values("t") for c in example
    }

    with style_context():
        n_a = max(len(example), 1)
        fig = new_figure(7.2, 1.05 * n_a + 3.4)
        gs = fig.add_gridspec(2, 1, height_ratios=[1.05 * n_a, 3.0])
        gs_a = gs[0].subgridspec(n_a, 1)
        gs_b = gs[1].subgridspec(1, 3, width_ratios=[1.0, 1.1, 1.1])
        if examples:
            axes_a = _panel_examples(fig, gs_a, examples, walls, robot, snapshot_every)
            _label_examples(axes_a, list(examples), runs, ok, channel, snapshot_every)
        else:
            ax = fig.add_subplot(gs_a[0])
            no_data(ax, f"no series for channel {channel}")
            panel_label(ax, "A", x=-0.05)
        ax_b = fig.add_subplot(gs_b[0])
        _panel_progress(ax_b, runs, groups)
        ax_c = fig.add_subplot(gs_b[1])
        ax_d = fig.add_subplot(gs_b[2])
        for ax, col, bca, log, lab in (
            (ax_c, "v_avg", bca_v_avg, False, r"Average velocity $v_{avg}$ (m/s)"),
            (ax_d, "cot", bca_cot, cot_log, "Cost of transport"),
        ):
            vals = [ok.loc[ok_ctrl == c, col].to_numpy(float) for c in groups]
            _strip(ax, groups, vals, bca, log)
            ax.set_ylabel(lab)
        ax_c.set_title("Velocity (black: mean, 95 % BCa)", loc="left")
        ax_d.set_title("COT (black: mean, 95 % BCa)", loc="left")
        for ax, letter in zip((ax_b, ax_c, ax_d), "BCD", strict=True):
            panel_label(ax, letter)
    return fig


def _panel_examples(
    fig: Figure,
    gs_a: Any,
    examples: dict[str, pd.DataFrame],
    walls: pd.DataFrame,
    robot: Any,
    snapshot_every: float,
) -> list[Axes]:
    """A: one axis per controller, each its run in the example channel (walls, robot
    snapshots every ``snapshot_every`` s, centre-of-mass path); returns the axes."""
    x_hi = 0.0
    for s in examples.values():
        x_hi = max(x_hi, float(s["x_cm"].max()) + 0.5 * robot.length + 0.3)
    x_lo = -0.1
    sel = (walls["x"] >= x_lo - 0.1) & (walls["x"] <= x_hi + 0.1)
    wx = walls.loc[sel, "x"].to_numpy(float)
    wlo = walls.loc[sel, "y_lower"].to_numpy(float)
    whi = walls.loc[sel, "y_upper"].to_numpy(float)
    axes_a: list[Axes] = []
    for c, s in examples.items():
        ax = fig.add_subplot(gs_a[len(axes_a)], sharex=axes_a[0] if axes_a else None)
        axes_a.append(ax)
        draw_walls(ax, wx, wlo, whi, depth=0.05)
        t, links = s["t"].to_numpy(float), n_links(s)
        snaps = np.arange(0.0, t[-1] + 1e-9, snapshot_every) if t.size else []
        for j, tk in enumerate(snaps):
            r = s.iloc[int(np.argmin(np.abs(t - tk)))]
            theta = [float(r[f"theta_{m + 1}"]) for m in range(links)]
            alpha = 0.25 + 0.6 * (j + 1) / len(snaps)
            draw_robot(
                ax,
                theta,
                float(r["x_cm"]),
                float(r["y_cm"]),
                robot,
                color=controller_color(c),
                alpha=alpha,
                lw=0.3,
            )
        ax.plot(s["x_cm"], s["y_cm"], color="k", lw=0.7, zorder=6)
    axes_a[0].set_xlim(x_lo, x_hi)
    return axes_a


def _label_examples(
    axes_a: list[Axes],
    controllers: list[str],
    runs: pd.DataFrame,
    ok: pd.DataFrame,
    channel: int,
    snapshot_every: float,
) -> None:
    """A: each axis titled with its run's progress and velocity (or status)."""
    ok_ctrl = ok["controller"].astype(str)
    for k, (ax, c) in enumerate(zip(axes_a, controllers, strict=True)):
        row = (
            ok[(ok_ctrl == c) & (ok["channel"] == channel)]
            if "channel" in ok
            else ok.iloc[:0]
        )
        if not row.empty:
            r0 = row.iloc[0]
            info = f"{r0['progress']}, {float(r0['v_avg']):.3f} m/s"
        else:
            full = runs[(runs["controller"].astype(str) == c)]
            if "channel" in full.columns:
                full = full[full["channel"] == channel]
            info = f"{full.iloc[0]['status']}" if not full.empty else ""
        ax.set_title(f"{controller_label(c)}: {info}", loc="left", fontsize=7, pad=2)
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_ylabel("y (m)")
        if k < len(axes_a) - 1:
            ax.tick_params(labelbottom=False)
    axes_a[-1].set_xlabel(
        f"x (m); channel {channel}, snapshots every {snapshot_every:g} s, "
        "line: centre-of-mass path"
    )
    panel_label(axes_a[0], "A", x=-0.05)


def _panel_progress(ax: Axes, runs: pd.DataFrame, groups: list[str]) -> None:
    """B: the progress categories of each controller's runs (Table 5), stacked."""
    table = progress_table(runs)
    groups_b = [c for c in groups if c in table.index]
    bottom = np.zeros(len(groups_b))
    for cat in PROGRESS_ORDER:
        vals = table.loc[groups_b, cat].fillna(0.0).to_numpy(float)
        ax.bar(
            np.arange(len(groups_b)),
            vals,
            bottom=bottom,
            width=0.7,
            color=PROGRESS_COLORS[cat],
            label=cat,
            edgecolor="white",
            lw=0.4,
        )
        bottom += vals
    ax.set_xticks(
        np.arange(len(groups_b)),
        [CONTROLLER_SHORT_LABELS.get(c, c) for c in groups_b],
    )
    ax.tick_params(axis="x", labelsize=6)
    for i, c in enumerate(groups_b):
        ax.text(
            i,
            101,
            f"n={int(table.loc[c, 'n'])}",
            ha="center",
            va="bottom",
            fontsize=5.5,
        )
    ax.set_ylim(0, 118)
    ax.set_yticks([0, 25, 50, 75, 100])
    ax.set_ylabel("Runs (%)")
    ax.legend(
        loc="upper center",
        bbox_to_anchor=(0.5, -0.2),
        ncol=3,
        fontsize=6,
        handlelength=1.0,
        columnspacing=0.8,
    )
    ax.set_title("Progress", loc="left")
