"""Figure 8: tactile sensing in a straight 0.3 m channel (paper §3.2).

(A) Snapshots of the robot with lateral-undulation SHC (+T) control moving through the
channel; (B) forward position X_CM over time with and without tactile sensing (+T) for
the five study controllers; (C) SHC kernel activity and forcing term f(x) during contact
(z_T = 1 shaded): contact speeds the kernels up; (D) the faster, smaller joint
trajectories that result.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import pandas as pd
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from shcsnake.figures._style import (
    add_headroom,
    controller_color,
    controller_label,
    controller_linestyle,
    controllers_present,
    draw_robot,
    draw_walls,
    kernel_panel,
    n_joints,
    new_figure,
    no_data,
    panel_label,
    plot_joint_angles,
    require_columns,
    shade_contact,
    style_context,
    zero_line,
)
from shcsnake.metrics import average_velocity

__all__ = ["plot_fig08"]


def _nearest_rows(s: pd.DataFrame, times: Sequence[float]) -> list[pd.Series]:
    t = s["t"].to_numpy(float)
    out = []
    for tk in times:
        i = int(np.clip(np.searchsorted(t, tk), 0, t.size - 1))
        if i > 0 and abs(t[i - 1] - tk) < abs(t[i] - tk):
            i -= 1
        out.append(s.iloc[i])
    return out


def plot_fig08(
    series: pd.DataFrame,
    *,
    robot: Any,
    width: float = 0.30,
    snapshot_controller: str = "shc_lu_T",
    snapshot_times: Sequence[float] | None = None,
    detail_controller: str = "shc_lu_T",
    reference_controller: str | None = "shc_lu",
    t_window: tuple[float, float] = (0.0, 6.0),
    kernels: Sequence[int] = (4, 5, 6, 7, 13, 14, 15, 16),
) -> Figure:
    """Figure 8 from the straight-channel series at one width.

    Parameters
    ----------
    series : DataFrame
        Concatenated ``results/straight/*_series.parquet`` (kept for W = 0.30 m):
        ``controller, t, x_cm, y_cm, theta_1..6, phi_1..5, x_1..18, f_1..5, z_T``.
    robot : shcsnake.robot.Robot
        Link geometry for the snapshots (``Robot.from_config(cfg)``).
    width : float, m
        Channel width W (walls at ±W/2).
    snapshot_controller : str
        Controller of panel A.
    snapshot_times : sequence of float, s, optional
        Snapshot times (default four, evenly spread over the run).
    detail_controller : str
        Controller of panels C–D.
    reference_controller : str or None
        Drawn dashed in C–D for comparison (same channel, no sensing).
    t_window : (float, float), s
        Time window of panels C–D.
    kernels : sequence of int
        Kernels (1-based) drawn in panel C; the default are those weighted for the
        anterior joint by the lateral-undulation weights.

    Returns
    -------
    Figure
        Five axes: A, B, C (kernels), C (forcing), D.
    """
    cols = ["controller", "t", "x_cm", "y_cm", "z_T"]
    jn = n_joints(series)
    cols += [f"theta_{i + 1}" for i in range(jn + 1)]
    cols += [f"phi_{i + 1}" for i in range(jn)]
    require_columns(series, cols, "series")
    ctrl = series["controller"].astype(str)
    present = controllers_present(ctrl)

    def of(c: str) -> pd.DataFrame:
        return series[ctrl == c].sort_values("t")

    with style_context():
        fig = new_figure(7.2, 8.6)
        gs = fig.add_gridspec(2, 1, height_ratios=[1.0, 1.6])
        ax_a = fig.add_subplot(gs[0])
        gs_low = gs[1].subgridspec(3, 2, width_ratios=[1.0, 1.25])
        ax_b = fig.add_subplot(gs_low[:, 0])
        ax_ck = fig.add_subplot(gs_low[0, 1])
        ax_cf = fig.add_subplot(gs_low[1, 1], sharex=ax_ck)
        ax_d = fig.add_subplot(gs_low[2, 1], sharex=ax_ck)

        s_a = of(snapshot_controller)
        if s_a.empty:
            no_data(ax_a, f"no series for {snapshot_controller}")
        else:
            _panel_snapshots(
                ax_a, s_a, snapshot_controller, snapshot_times, robot, width
            )
        _panel_progress(ax_b, {c: of(c) for c in present}, width)
        s_c = of(detail_controller)
        win = s_c[(s_c["t"] >= t_window[0]) & (s_c["t"] <= t_window[1])]
        ref = of(reference_controller) if reference_controller else s_c.iloc[:0]
        ref = ref[(ref["t"] >= t_window[0]) & (ref["t"] <= t_window[1])]
        title = f"{controller_label(detail_controller)} (grey: contact, $z_T$ = 1)"
        kernel_panel(ax_ck, win, kernels, lw=0.8, title=title)
        _panel_forcing(ax_cf, win, ref, detail_controller, reference_controller)
        _panel_joints(ax_d, win, ref, reference_controller, t_window)
        for ax in (ax_ck, ax_cf, ax_d):
            shade_contact(ax, win["t"], win["z_T"])

        for ax, letter in zip((ax_a, ax_b, ax_ck, ax_d), "ABCD", strict=True):
            panel_label(ax, letter, x=-0.06 if ax is ax_a else -0.12)
    return fig


def _panel_snapshots(
    ax: Axes,
    s_a: pd.DataFrame,
    controller: str,
    snapshot_times: Sequence[float] | None,
    robot: Any,
    width: float,
) -> None:
    """A: the robot at the snapshot times, one channel strip below the other."""
    t_end = float(s_a["t"].iloc[-1])
    times = (
        np.linspace(0.0, t_end, 4)
        if snapshot_times is None
        else np.asarray(snapshot_times, dtype=float)
    )
    rows = _nearest_rows(s_a, times)
    half_len = 0.5 * robot.length + 0.05
    x_lo = float(s_a["x_cm"].min()) - half_len
    x_hi = float(s_a["x_cm"].max()) + half_len
    depth = 0.04
    gap = width + 2 * depth + 0.04
    yticks = []
    for k, r in enumerate(rows):
        off = -k * gap
        walls = ([-width / 2] * 2, [width / 2] * 2)
        draw_walls(ax, np.array([x_lo, x_hi]), *walls, y_offset=off, depth=depth)
        _draw_snapshot(ax, r, off, controller, robot, n_joints(s_a) + 1)
        yticks.append((off, f"t = {float(r['t']):.1f} s"))
    ax.set_xlim(x_lo, x_hi)
    ax.set_ylim(-(len(rows) - 0.5) * gap, 0.5 * gap)
    ax.set_aspect("equal", adjustable="box")
    ax.set_yticks([y for y, _ in yticks], [lab for _, lab in yticks])
    ax.spines["left"].set_visible(False)
    ax.tick_params(axis="y", length=0)
    ax.set_xlabel("x (m)")
    ax.set_title(
        f"{controller_label(controller)} in a {width:.2f} m channel "
        "(red outline: wall contact, +: centre of mass)"
    )


def _draw_snapshot(
    ax: Axes, r: pd.Series, off: float, controller: str, robot: Any, links: int
) -> None:
    """One snapshot (series row ``r``), shifted by ``off`` in y: outlined red in wall
    contact, + at the centre of mass."""
    theta = [float(r[f"theta_{i + 1}"]) for i in range(links)]
    contact = float(r["z_T"]) > 0.5
    draw_robot(
        ax,
        theta,
        float(r["x_cm"]),
        float(r["y_cm"]) + off,
        robot,
        color=controller_color(controller),
        edgecolor="#D62728" if contact else "k",
        lw=0.9 if contact else 0.5,
    )
    ax.plot(float(r["x_cm"]), float(r["y_cm"]) + off, "+", color="k", ms=4, zorder=5)


def _panel_progress(ax: Axes, by_controller: dict[str, pd.DataFrame], width) -> None:
    """B: forward position X_CM over time, labelled with each run's v_avg."""
    for c, s in by_controller.items():
        t, x = s["t"].to_numpy(float), s["x_cm"].to_numpy(float)
        v = average_velocity(t, x)
        ax.plot(
            t,
            x,
            color=controller_color(c),
            ls=controller_linestyle(c),
            label=f"{controller_label(c)} ({v:.3f} m/s)",
        )
    zero_line(ax)
    ax.set_xlabel("Time (s)")
    ax.set_ylabel(r"Forward position $X_{CM}$ (m)")
    ax.set_title(f"W = {width:.2f} m")
    ax.legend(loc="upper left", fontsize=6)


def _reference_line(ax: Axes, ref: pd.DataFrame, y: Any, label: str) -> None:
    """The reference controller's run (no sensing), dashed grey."""
    ax.plot(ref["t"], y, color="0.45", ls="--", lw=0.8, label=label)


def _panel_forcing(
    ax: Axes, win: pd.DataFrame, ref: pd.DataFrame, detail: str, reference: str | None
) -> None:
    """C, bottom: the anterior joint's forcing term f(x) during contact."""
    jn = n_joints(win)
    fcol = f"f_{jn}"
    if fcol in win.columns:
        ax.plot(
            win["t"],
            win[fcol],
            color=controller_color(detail),
            label=f"{controller_label(detail)}",
        )
    if fcol in ref.columns and not ref.empty:
        _reference_line(ax, ref, ref[fcol], f"{controller_label(reference)}")
    zero_line(ax)
    ax.set_ylabel(f"$f_{jn}(x)$ (rad/s²)")
    add_headroom(ax, 0.4)
    ax.legend(loc="upper center", ncol=2, fontsize=6)
    ax.tick_params(labelbottom=False)


def _panel_joints(
    ax: Axes,
    win: pd.DataFrame,
    ref: pd.DataFrame,
    reference: str | None,
    t_window: tuple[float, float],
) -> None:
    """D: the joint trajectories, the reference's anterior joint dashed."""
    jn = n_joints(win)
    plot_joint_angles(ax, win, lw=0.9)
    if not ref.empty:
        label = f"joint {jn}, {controller_label(reference)}"
        _reference_line(ax, ref, np.degrees(ref[f"phi_{jn}"]), label)
    zero_line(ax)
    ax.set_xlabel("Time (s)")
    ax.set_ylabel(r"Joint angle $\phi_i$ (°)")
    ax.set_xlim(*t_window)
    add_headroom(ax, 0.45)
    ax.legend(loc="upper center", ncol=3, fontsize=5.5)
