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
from matplotlib.figure import Figure

from shcsnake.figures._style import (
    controller_color,
    controller_label,
    controller_linestyle,
    controllers_present,
    draw_robot,
    draw_walls,
    n_joints,
    new_figure,
    panel_label,
    plot_joint_angles,
    plot_kernels,
    require_columns,
    shade_contact,
    style_context,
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

        # --- A: snapshots, one strip per time
        s_a = of(snapshot_controller)
        if s_a.empty:
            ax_a.text(
                0.5,
                0.5,
                f"no series for {snapshot_controller}",
                ha="center",
                transform=ax_a.transAxes,
            )
        else:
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
            x_wall = np.array([x_lo, x_hi])
            yticks = []
            for k, r in enumerate(rows):
                off = -k * gap
                draw_walls(
                    ax_a,
                    x_wall,
                    [-width / 2] * 2,
                    [width / 2] * 2,
                    y_offset=off,
                    depth=depth,
                )
                theta = [float(r[f"theta_{i + 1}"]) for i in range(jn + 1)]
                contact = float(r["z_T"]) > 0.5
                draw_robot(
                    ax_a,
                    theta,
                    float(r["x_cm"]),
                    float(r["y_cm"]) + off,
                    robot,
                    color=controller_color(snapshot_controller),
                    edgecolor="#D62728" if contact else "k",
                    lw=0.9 if contact else 0.5,
                )
                ax_a.plot(
                    float(r["x_cm"]),
                    float(r["y_cm"]) + off,
                    "+",
                    color="k",
                    ms=4,
                    zorder=5,
                )
                yticks.append((off, f"t = {float(r['t']):.1f} s"))
            ax_a.set_xlim(x_lo, x_hi)
            ax_a.set_ylim(-(len(rows) - 0.5) * gap, 0.5 * gap)
            ax_a.set_aspect("equal", adjustable="box")
            ax_a.set_yticks([y for y, _ in yticks], [lab for _, lab in yticks])
            ax_a.spines["left"].set_visible(False)
            ax_a.tick_params(axis="y", length=0)
            ax_a.set_xlabel("x (m)")
            ax_a.set_title(
                f"{controller_label(snapshot_controller)} in a {width:.2f} m channel "
                "(red outline: wall contact, +: centre of mass)"
            )

        # --- B: forward position over time
        for c in present:
            s = of(c)
            t, x = s["t"].to_numpy(float), s["x_cm"].to_numpy(float)
            v = average_velocity(t, x)
            ax_b.plot(
                t,
                x,
                color=controller_color(c),
                ls=controller_linestyle(c),
                label=f"{controller_label(c)} ({v:.3f} m/s)",
            )
        ax_b.axhline(0.0, color="0.6", lw=0.5, zorder=0)
        ax_b.set_xlabel("Time (s)")
        ax_b.set_ylabel(r"Forward position $X_{CM}$ (m)")
        ax_b.set_title(f"W = {width:.2f} m")
        ax_b.legend(loc="upper left", fontsize=6)

        # --- C: kernels and forcing term during contact
        s_c = of(detail_controller)
        win = s_c[(s_c["t"] >= t_window[0]) & (s_c["t"] <= t_window[1])]
        ref = of(reference_controller) if reference_controller else s_c.iloc[:0]
        ref = ref[(ref["t"] >= t_window[0]) & (ref["t"] <= t_window[1])]
        plot_kernels(ax_ck, win, kernels, lw=0.8)
        ax_ck.set_ylim(-0.05, 1.45)
        ax_ck.set_yticks([0.0, 0.5, 1.0])
        ax_ck.set_ylabel("Kernel activity $x$")
        ax_ck.set_title(
            f"{controller_label(detail_controller)} (grey: contact, $z_T$ = 1)"
        )
        ax_ck.legend(loc="upper center", ncol=2, fontsize=6)
        ax_ck.tick_params(labelbottom=False)

        fcol = f"f_{jn}"
        if fcol in win.columns:
            ax_cf.plot(
                win["t"],
                win[fcol],
                color=controller_color(detail_controller),
                label=f"{controller_label(detail_controller)}",
            )
        if fcol in ref.columns and not ref.empty:
            ax_cf.plot(
                ref["t"],
                ref[fcol],
                color="0.45",
                ls="--",
                lw=0.8,
                label=f"{controller_label(reference_controller)}",
            )
        ax_cf.axhline(0.0, color="0.6", lw=0.5, zorder=0)
        ax_cf.set_ylabel(f"$f_{jn}(x)$ (rad/s²)")
        lo, hi = ax_cf.get_ylim()
        ax_cf.set_ylim(lo, hi + 0.4 * (hi - lo))
        ax_cf.legend(loc="upper center", ncol=2, fontsize=6)
        ax_cf.tick_params(labelbottom=False)

        # --- D: joint trajectories
        plot_joint_angles(ax_d, win, lw=0.9)
        if not ref.empty:
            ax_d.plot(
                ref["t"],
                np.degrees(ref[f"phi_{jn}"]),
                color="0.45",
                ls="--",
                lw=0.8,
                label=f"joint {jn}, {controller_label(reference_controller)}",
            )
        ax_d.axhline(0.0, color="0.6", lw=0.5, zorder=0)
        ax_d.set_xlabel("Time (s)")
        ax_d.set_ylabel(r"Joint angle $\phi_i$ (°)")
        ax_d.set_xlim(*t_window)
        lo, hi = ax_d.get_ylim()
        ax_d.set_ylim(lo, hi + 0.45 * (hi - lo))
        ax_d.legend(loc="upper center", ncol=3, fontsize=5.5)

        for ax in (ax_ck, ax_cf, ax_d):
            shade_contact(ax, win["t"], win["z_T"])

        for ax, letter in zip((ax_a, ax_b, ax_ck, ax_d), "ABCD", strict=True):
            panel_label(ax, letter, x=-0.06 if ax is ax_a else -0.12)
    return fig
