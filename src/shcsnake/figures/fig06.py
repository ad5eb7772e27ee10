"""Figure 6: SHC weights, forcing terms and joint trajectories (paper §3.1.2–3.1.3).

(A) Kernel activity x of the kernels weighted for the anterior joint (positive cycle
cyan, negative magenta) and the forcing term f_5(x) (Eq. 12) of the lateral-undulation
and anguilliform SHC controllers; (B) the anterior joint angle φ_5 they produce;
(C) weight amplitude per joint (max of row j of w); (D) joint amplitudes against
α_h = 30°; (E) weight phase offsets Δδ^w_j (Eqs. 24–27); (F) weight phase offsets
against the joint phase offsets of the trajectories.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

import numpy as np
import pandas as pd
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from shcsnake.control.weight_phases import weight_amplitude, weight_phase_offsets_deg
from shcsnake.figures._style import (
    N_KERNELS,
    add_headroom,
    controller_color,
    controller_label,
    controller_look,
    controllers_present,
    kernel_panel,
    n_joints,
    new_figure,
    panel_label,
    require_columns,
    style_context,
    zero_line,
)

__all__ = ["plot_fig06"]


def _joint_axis(ax, n: int, pairs: bool = False) -> None:
    if pairs:
        ticks = np.arange(2, n + 1)
        ax.set_xticks(ticks, [f"{j}–{j - 1}" for j in ticks])
        ax.set_xlabel("Joint pair (head = 5)")
    else:
        ticks = np.arange(1, n + 1)
        ax.set_xticks(ticks, [f"{j}" for j in ticks])
        ax.set_xlabel("Joint (1 = tail, 5 = head)")


def _window(s: pd.DataFrame, t_window: tuple[float, float]) -> pd.DataFrame:
    return s[(s["t"] >= t_window[0] - 1e-9) & (s["t"] <= t_window[1] + 1e-9)]


def plot_fig06(
    series: pd.DataFrame,
    runs: pd.DataFrame,
    weights: Mapping[str, np.ndarray],
    *,
    t_window: tuple[float, float] = (20.0, 27.2),
    alpha_h_deg: float = 30.0,
    n_links: int = 6,
    forcing_controllers: tuple[str, str] = ("shc_lu", "shc_anguilliform"),
) -> Figure:
    """Figure 6 from the open-water series, run rows and weight matrices.

    Parameters
    ----------
    series : DataFrame
        Open-water series: ``controller, t, phi_5, f_5, x_1..x_18``.
    runs : DataFrame
        Run rows (``amp_1..5``, ``phase_1..4``, deg); open-water rows are used when an
        ``experiment`` column is present.
    weights : dict[str, array (5, 18)]
        Weight matrices w (Eq. 14) by controller, e.g. ``shc_lu``,
        ``shc_anguilliform``, ``shc_learned``.
    t_window : (float, float), s
        Time window of panels A–B (default two gait cycles in steady state).
    alpha_h_deg : float, deg
        Reference joint amplitude α_h of panel D.
    n_links : int
        Links n of g(i, n) (Eq. 15), drawn as the anguilliform target in panel D.
    forcing_controllers : (str, str)
        Controllers of panels A–B.

    Returns
    -------
    Figure
        Seven axes: A (kernels, forcing), B, C, D, E, F.
    """
    jn = n_joints(series)  # the anterior joint
    require_columns(series, ["controller", "t", f"phi_{jn}", f"f_{jn}"], "series")
    require_columns(
        runs,
        ["controller"]
        + [f"amp_{j}" for j in range(1, jn + 1)]
        + [f"phase_{j}" for j in range(1, jn)],
        "runs",
    )
    if "experiment" in runs.columns:
        runs = runs[runs["experiment"].astype(str) == "open_water"]
    ctrl = series["controller"].astype(str)
    w_sets = {str(k): np.asarray(v, dtype=float) for k, v in weights.items()}
    windows = [  # (controller, its series in t_window) of panels A-B
        (c, _window(series[ctrl == c].sort_values("t"), t_window))
        for c in forcing_controllers
    ]

    with style_context():
        fig = new_figure(7.2, 8.2)
        ax_ak, ax_af, ax_b, ax_c, ax_d, ax_e, ax_f = _axes(fig)
        c0, s0 = windows[0]
        _panel_kernels(ax_ak, s0, w_sets.get(c0), jn, c0)
        _panel_forcing(ax_af, windows, jn, t_window)
        _panel_trajectory(ax_b, windows, jn)
        _panel_weight_amplitudes(ax_c, w_sets, jn)
        _panel_joint_amplitudes(ax_d, runs, jn, alpha_h_deg, n_links)
        w_offsets = _panel_weight_phases(ax_e, w_sets, jn)
        _panel_phase_match(ax_f, w_offsets, runs, jn)
        for ax, letter in zip(
            (ax_ak, ax_b, ax_c, ax_d, ax_e, ax_f), "ABCDEF", strict=True
        ):
            panel_label(ax, letter)
    return fig


def _axes(fig: Figure) -> tuple[Axes, ...]:
    """A (kernels over forcing), B; C, D; E, F."""
    gs = fig.add_gridspec(3, 2, height_ratios=[1.25, 1.0, 1.0])
    gs_a = gs[0, 0].subgridspec(2, 1, hspace=0.05)
    ax_ak = fig.add_subplot(gs_a[0])
    ax_af = fig.add_subplot(gs_a[1], sharex=ax_ak)
    ax_b = fig.add_subplot(gs[0, 1], sharex=ax_ak)
    ax_c = fig.add_subplot(gs[1, 0])
    ax_d = fig.add_subplot(gs[1, 1])
    ax_e = fig.add_subplot(gs[2, 0])
    ax_f = fig.add_subplot(gs[2, 1])
    return ax_ak, ax_af, ax_b, ax_c, ax_d, ax_e, ax_f


def _panel_kernels(
    ax: Axes, s0: pd.DataFrame, w0: np.ndarray | None, jn: int, c0: str
) -> None:
    """A, top: activity of the kernels ``c0``'s weights give joint ``jn``."""
    if w0 is not None:
        row = w0[jn - 1]
        kernels = [k + 1 for k in range(row.size) if row[k] != 0]
    else:
        kernels = list(range(1, N_KERNELS + 1))
    title = f"Kernels of joint {jn} ({controller_label(c0)})"
    kernel_panel(ax, s0, kernels, lw=0.9, title=title)


Windows = list[tuple[str, pd.DataFrame]]  # panels A-B: (controller, series in t_window)


def _pair_lines(ax: Axes, windows: Windows, column: str, scale: Callable) -> None:
    """``scale(column)`` over time of the two controllers, solid then dashed."""
    for (c, s), ls in zip(windows, ("-", "--"), strict=True):
        ax.plot(
            s["t"],
            scale(s[column]),
            color=controller_color(c),
            ls=ls,
            label=controller_label(c),
        )


def _panel_forcing(
    ax: Axes,
    windows: Windows,
    jn: int,
    t_window: tuple[float, float],
) -> None:
    """A, bottom: the forcing term f_jn(x) (Eq. 12) of the two controllers."""
    _pair_lines(ax, windows, f"f_{jn}", lambda v: v)
    zero_line(ax)
    ax.set_ylabel(f"$f_{jn}(x)$ (rad/s²)")
    ax.set_xlabel("Time (s)")
    add_headroom(ax, 0.45)
    ax.legend(loc="upper center", ncol=2, fontsize=6)
    ax.set_xlim(*t_window)


def _panel_trajectory(ax: Axes, windows: Windows, jn: int) -> None:
    """B: the anterior joint angle φ_jn the two controllers produce."""
    _pair_lines(ax, windows, f"phi_{jn}", np.degrees)
    zero_line(ax)
    ax.set_xlabel("Time (s)")
    ax.set_ylabel(rf"Anterior joint angle $\phi_{jn}$ (°)")
    ax.set_title("Anterior joint trajectory")
    add_headroom(ax, 0.3)
    ax.legend(loc="upper center", ncol=2, fontsize=6)
    ax.tick_params(labelbottom=True)


def _panel_weight_amplitudes(
    ax: Axes, w_sets: Mapping[str, np.ndarray], jn: int
) -> None:
    """C: the weight amplitude of each joint (max of row j of w)."""
    joints = np.arange(1, jn + 1)
    for name, w in w_sets.items():
        ax.plot(joints, weight_amplitude(w), **controller_look(name))
    _joint_axis(ax, jn)
    ax.set_ylabel("Weight amplitude (max of row $j$ of $w$)")
    ax.set_ylim(bottom=0.0)
    ax.legend(loc="lower right", fontsize=6)


def _panel_joint_amplitudes(
    ax: Axes, runs: pd.DataFrame, jn: int, alpha_h_deg: float, n_links: int
) -> None:
    """D: the joint amplitudes of the runs against α_h and α_h g(i, n) (Eq. 15)."""
    joints = np.arange(1, jn + 1)
    rc = runs["controller"].astype(str)
    for c in controllers_present(rc):
        r = runs[rc == c].iloc[0]
        amp = [float(r[f"amp_{j}"]) for j in joints]
        ax.plot(joints, amp, **controller_look(c))
    ax.axhline(
        alpha_h_deg,
        color="k",
        ls="--",
        lw=0.8,
        label=rf"$\alpha_h$ = {alpha_h_deg:g}°",
    )
    g = (n_links - joints) / (n_links + 1.0)
    ax.plot(
        joints,
        alpha_h_deg * g,
        color="k",
        ls=":",
        lw=0.8,
        label=r"$\alpha_h\,g(i, n)$",
    )
    _joint_axis(ax, jn)
    ax.set_ylabel("Joint amplitude (°)")
    ax.set_ylim(bottom=0.0)
    ax.legend(loc="lower left", fontsize=6, ncol=2)


def _panel_weight_phases(
    ax: Axes, w_sets: Mapping[str, np.ndarray], jn: int
) -> dict[str, np.ndarray]:
    """E: the weight phase offsets Δδ^w_j (Eqs. 24–27); returns them by controller."""
    pairs = np.arange(2, jn + 1)
    w_offsets = {}
    dodge = 0.08 * (np.arange(len(w_sets)) - 0.5 * (len(w_sets) - 1))
    for (name, w), dx in zip(w_sets.items(), dodge, strict=True):
        w_offsets[name] = weight_phase_offsets_deg(w)
        ax.plot(pairs + dx, w_offsets[name], **controller_look(name))
    ax.axhline(40.0, color="k", ls="--", lw=0.8, label=r"$\delta_h$ = 40°")
    _joint_axis(ax, jn, pairs=True)
    ax.set_ylabel(r"Weight phase offset $\Delta\delta^w_j$ (°)")
    ax.legend(loc="upper left", fontsize=6)
    return w_offsets


def _panel_phase_match(
    ax: Axes, w_offsets: Mapping[str, np.ndarray], runs: pd.DataFrame, jn: int
) -> None:
    """F: each controller's weight phase offsets against its joint phase offsets."""
    rc = runs["controller"].astype(str)
    lims = [np.inf, -np.inf]
    for name, off_w in w_offsets.items():
        r = runs[rc == name]
        if r.empty:
            continue
        off_j = np.array([float(r.iloc[0][f"phase_{j}"]) for j in range(1, jn)])
        ax.plot(off_w, off_j, ls="none", **controller_look(name))
        both = np.concatenate([off_w, off_j])
        both = both[np.isfinite(both)]
        if both.size:
            lims = [min(lims[0], both.min()), max(lims[1], both.max())]
    if np.isfinite(lims[0]):
        pad = 0.1 * max(lims[1] - lims[0], 10.0)
        lo, hi = lims[0] - pad, lims[1] + pad
        ax.plot([lo, hi], [lo, hi], color="0.5", lw=0.8, ls="--", label="equal offsets")
        ax.set_xlim(lo, hi)
        ax.set_ylim(lo, hi)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel(r"Weight phase offset $\Delta\delta^w_j$ (°)")
    ax.set_ylabel(r"Joint phase offset $\Delta\delta_j$ (°)")
    ax.legend(loc="upper left", fontsize=6)
