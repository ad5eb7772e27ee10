"""Figure 5: obstacle-free swimming (paper §3.1.1, Table 4).

(A) Joint angles φ_1…φ_5 of the serpenoid controller from rest, (B) the same for the
lateral-undulation SHC controller, (C) centre-of-mass paths of every open-water
controller, (D) cost of transport as a function of t_start (Eq. 20 from t_start to the
end of the run).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from shcsnake.figures._style import (
    controller_color,
    controller_label,
    controllers_present,
    n_joints,
    new_figure,
    no_data,
    panel_label,
    plot_joint_angles,
    require_columns,
    style_context,
    zero_line,
)
from shcsnake.metrics import COT_DISTANCES, average_velocity, cost_of_transport

__all__ = ["cot_vs_t_start", "plot_fig05"]


def cot_vs_t_start(
    series: pd.DataFrame,
    t_starts: Sequence[float],
    *,
    m_total: float,
    gravity: float = 9.81,
    distance: str = COT_DISTANCES[0],
) -> pd.DataFrame:
    """COT (Eq. 20) of each controller's run for every t_start (Fig. 5D).

    Parameters
    ----------
    series : DataFrame
        Open-water time series with ``controller, t, x_cm, energy``.
    t_starts : sequence of float, s
    m_total : float, kg
        Total robot mass.
    gravity : float, m/s²
    distance : str
        Reading of Eq. (20)'s denominator (``metrics.cot_distance``): ``position``
        (as printed, X_CM(t_max) from the start) or ``displacement`` (since t_start).

    Returns
    -------
    DataFrame
        ``controller, t_start, cot`` (NaN where the net progress is ≤ 0).
    """
    require_columns(series, ["controller", "t", "x_cm", "energy"], "series")
    rows = []
    for c in controllers_present(series["controller"]):
        s = series[series["controller"].astype(str) == c].sort_values("t")
        t = s["t"].to_numpy(float)
        x = s["x_cm"].to_numpy(float)
        e = s["energy"].to_numpy(float)
        for t0 in t_starts:
            cot = cost_of_transport(t, x, e, m_total, gravity, float(t0), distance)
            rows.append((c, float(t0), cot))
    return pd.DataFrame(rows, columns=["controller", "t_start", "cot"])


def _panel_joints(ax: Axes, s: pd.DataFrame, t_max: float, controller: str) -> None:
    """A, B: the joint angles of ``controller``'s run from rest to ``t_max`` and the
    anterior joint's reference φ_n*."""
    if s.empty:
        no_data(ax, f"no series for {controller}")
        ax.set_xlabel("Time (s)")
        ax.set_ylabel(r"Joint angle $\phi_i$ (°)")
        return
    s = s[s["t"] <= t_max + 1e-9]
    n = n_joints(s)
    plot_joint_angles(ax, s, lw=1.0)
    ax.plot(
        s["t"],
        np.degrees(s[f"phi_ref_{n}"]),
        color="k",
        lw=0.8,
        ls=":",
        label=rf"$\phi_{{{n}}}^*$ (reference)"
        if n > 9
        else rf"$\phi_{n}^*$ (reference)",
    )
    zero_line(ax)
    ax.set_xlim(0.0, t_max)
    ax.set_xlabel("Time (s)")
    ax.set_ylabel(r"Joint angle $\phi_i$ (°)")
    ax.set_title(controller_label(controller))


def plot_fig05(
    series: pd.DataFrame,
    *,
    m_total: float = 3.44,
    gravity: float = 9.81,
    t_max: float = 8.0,
    t_starts: Sequence[float] | None = None,
    distance: str = COT_DISTANCES[0],
    trajectory_controllers: tuple[str, str] = ("serpenoid", "shc_lu"),
) -> Figure:
    """Figure 5 from the open-water time series.

    Parameters
    ----------
    series : DataFrame
        Concatenated open-water series (``results/open_water/*_series.parquet``):
        ``controller, t, x_cm, y_cm, phi_1..5, phi_ref_5, energy``.
    m_total : float, kg
        Total mass for the COT (SPEC §5: 3.44 kg).
    gravity : float, m/s²
    t_max : float, s
        End of the joint-trajectory window of panels A–B (from rest at t = 0).
    t_starts : sequence of float, s, optional
        t_start values of panel D (default 0 … 5 s every 0.1 s).
    distance : str
        Reading of Eq. (20) in panel D (``metrics.cot_distance``).
    trajectory_controllers : (str, str)
        Controllers of panels A and B.

    Returns
    -------
    Figure
        Four axes, panels A–D.
    """
    cols = ["controller", "t", "x_cm", "y_cm", "energy"]
    n = n_joints(series)
    cols += [f"phi_{i + 1}" for i in range(n)] + [f"phi_ref_{n}"]
    require_columns(series, cols, "series")
    if t_starts is None:
        t_starts = np.round(np.arange(0.0, 5.0 + 1e-9, 0.1), 6)
    ctrl = series["controller"].astype(str)
    present = controllers_present(ctrl)

    with style_context():
        fig = new_figure(7.2, 5.6)
        gs = fig.add_gridspec(2, 2)
        ax_a = fig.add_subplot(gs[0, 0])
        ax_b = fig.add_subplot(gs[0, 1], sharey=ax_a)
        ax_c = fig.add_subplot(gs[1, 0])
        ax_d = fig.add_subplot(gs[1, 1])

        for ax, c in zip((ax_a, ax_b), trajectory_controllers, strict=True):
            _panel_joints(ax, series[ctrl == c].sort_values("t"), t_max, c)
        handles, labels = ax_a.get_legend_handles_labels()
        if handles:
            ax_b.legend(
                handles,
                labels,
                loc="upper left",
                bbox_to_anchor=(1.01, 1.0),
                fontsize=6,
            )
        by_controller = {c: series[ctrl == c].sort_values("t") for c in present}
        _panel_paths(ax_c, by_controller)
        cot = cot_vs_t_start(
            series, t_starts, m_total=m_total, gravity=gravity, distance=distance
        )
        _panel_cot(ax_d, cot, present, t_starts)
        for ax, letter in zip((ax_a, ax_b, ax_c, ax_d), "ABCD", strict=True):
            panel_label(ax, letter)
    return fig


def _panel_paths(ax: Axes, by_controller: dict[str, pd.DataFrame]) -> None:
    """C: each controller's centre-of-mass path, labelled with its v_avg (Eq. 19)."""
    for c, s in by_controller.items():
        t, x = s["t"].to_numpy(float), s["x_cm"].to_numpy(float)
        v = average_velocity(t, x)
        ax.plot(
            x,
            s["y_cm"].to_numpy(float),
            color=controller_color(c),
            label=f"{controller_label(c)} ({v:.3f} m/s)",
        )
        ax.plot(x[-1], s["y_cm"].iloc[-1], "o", color=controller_color(c), ms=3)
    ax.plot(0.0, 0.0, "k+", ms=6)
    ax.set_xlabel(r"$X_{CM}$ (m)")
    ax.set_ylabel(r"$Y_{CM}$ (m)")
    ax.set_title("Centre-of-mass paths")
    ax.legend(loc="upper left", fontsize=6)
    ylo, yhi = ax.get_ylim()
    half = max(abs(ylo), abs(yhi), 0.25)
    ax.set_ylim(-half, 1.6 * half)


def _panel_cot(
    ax: Axes, cot: pd.DataFrame, present: list[str], t_starts: Sequence[float]
) -> None:
    """D: each controller's COT (Eq. 20) against t_start (:func:`cot_vs_t_start`)."""
    for c in present:
        d = cot[cot["controller"] == c]
        ax.plot(
            d["t_start"],
            d["cot"],
            color=controller_color(c),
            marker=".",
            ms=3,
            label=controller_label(c),
        )
    ax.set_xlabel(r"$t_{start}$ (s)")
    ax.set_ylabel("Cost of transport")
    ax.set_title(r"COT from $t_{start}$ to the end of the run")
    ax.set_xlim(min(t_starts), max(t_starts))
    ax.legend(loc="upper right", fontsize=6)
