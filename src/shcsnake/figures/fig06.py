"""Figure 6: SHC weights, forcing terms and joint trajectories (paper §3.1.2–3.1.3).

(A) Kernel activity x of the kernels weighted for the anterior joint (positive cycle
cyan, negative magenta) and the forcing term f_5(x) (Eq. 12) of the lateral-undulation
and anguilliform SHC controllers; (B) the anterior joint angle φ_5 they produce;
(C) weight amplitude per joint (max of row j of w); (D) joint amplitudes against
α_h = 30°; (E) weight phase offsets Δδ^w_j (Eqs. 24–27); (F) weight phase offsets
against the joint phase offsets of the trajectories.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from shcsnake.control.weight_phases import weight_amplitude, weight_phase_offsets_deg
from shcsnake.figures._style import (
    N_KERNELS,
    controller_color,
    controller_label,
    controller_marker,
    controllers_present,
    n_joints,
    new_figure,
    panel_label,
    plot_kernels,
    require_columns,
    style_context,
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

    with style_context():
        fig = new_figure(7.2, 8.2)
        gs = fig.add_gridspec(3, 2, height_ratios=[1.25, 1.0, 1.0])
        gs_a = gs[0, 0].subgridspec(2, 1, hspace=0.05)
        ax_ak = fig.add_subplot(gs_a[0])
        ax_af = fig.add_subplot(gs_a[1], sharex=ax_ak)
        ax_b = fig.add_subplot(gs[0, 1], sharex=ax_ak)
        ax_c = fig.add_subplot(gs[1, 0])
        ax_d = fig.add_subplot(gs[1, 1])
        ax_e = fig.add_subplot(gs[2, 0])
        ax_f = fig.add_subplot(gs[2, 1])

        # --- A: kernels of the anterior joint and f_5(x)
        c0 = forcing_controllers[0]
        s0 = _window(series[ctrl == c0].sort_values("t"), t_window)
        w0 = w_sets.get(c0)
        if w0 is not None:
            row = w0[jn - 1]
            kernels = [k + 1 for k in range(row.size) if row[k] != 0]
        else:
            kernels = list(range(1, N_KERNELS + 1))
        plot_kernels(ax_ak, s0, kernels, lw=0.9)
        ax_ak.set_ylabel("Kernel activity $x$")
        ax_ak.set_ylim(-0.05, 1.45)
        ax_ak.set_yticks([0.0, 0.5, 1.0])
        ax_ak.set_title(f"Kernels of joint {jn} ({controller_label(c0)})")
        ax_ak.legend(loc="upper center", ncol=2, fontsize=6)
        ax_ak.tick_params(labelbottom=False)

        for c, ls in zip(forcing_controllers, ("-", "--"), strict=True):
            s = _window(series[ctrl == c].sort_values("t"), t_window)
            ax_af.plot(
                s["t"],
                s[f"f_{jn}"],
                color=controller_color(c),
                ls=ls,
                label=controller_label(c),
            )
            ax_b.plot(
                s["t"],
                np.degrees(s[f"phi_{jn}"]),
                color=controller_color(c),
                ls=ls,
                label=controller_label(c),
            )
        ax_af.axhline(0.0, color="0.6", lw=0.5, zorder=0)
        ax_af.set_ylabel(f"$f_{jn}(x)$ (rad/s²)")
        ax_af.set_xlabel("Time (s)")
        lo, hi = ax_af.get_ylim()
        ax_af.set_ylim(lo, hi + 0.45 * (hi - lo))
        ax_af.legend(loc="upper center", ncol=2, fontsize=6)
        ax_af.set_xlim(*t_window)
        ax_b.axhline(0.0, color="0.6", lw=0.5, zorder=0)
        ax_b.set_xlabel("Time (s)")
        ax_b.set_ylabel(rf"Anterior joint angle $\phi_{jn}$ (°)")
        ax_b.set_title("Anterior joint trajectory")
        lo, hi = ax_b.get_ylim()
        ax_b.set_ylim(lo, hi + 0.3 * (hi - lo))
        ax_b.legend(loc="upper center", ncol=2, fontsize=6)
        ax_b.tick_params(labelbottom=True)

        # --- C: weight amplitudes
        joints = np.arange(1, jn + 1)
        for name, w in w_sets.items():
            ax_c.plot(
                joints,
                weight_amplitude(w),
                color=controller_color(name),
                marker=controller_marker(name),
                label=controller_label(name),
            )
        _joint_axis(ax_c, jn)
        ax_c.set_ylabel("Weight amplitude (max of row $j$ of $w$)")
        ax_c.set_ylim(bottom=0.0)
        ax_c.legend(loc="lower right", fontsize=6)

        # --- D: joint amplitudes
        rc = runs["controller"].astype(str)
        for c in controllers_present(rc):
            r = runs[rc == c].iloc[0]
            amp = [float(r[f"amp_{j}"]) for j in joints]
            ax_d.plot(
                joints,
                amp,
                color=controller_color(c),
                marker=controller_marker(c),
                label=controller_label(c),
            )
        ax_d.axhline(
            alpha_h_deg,
            color="k",
            ls="--",
            lw=0.8,
            label=rf"$\alpha_h$ = {alpha_h_deg:g}°",
        )
        g = (n_links - joints) / (n_links + 1.0)
        ax_d.plot(
            joints,
            alpha_h_deg * g,
            color="k",
            ls=":",
            lw=0.8,
            label=r"$\alpha_h\,g(i, n)$",
        )
        _joint_axis(ax_d, jn)
        ax_d.set_ylabel("Joint amplitude (°)")
        ax_d.set_ylim(bottom=0.0)
        ax_d.legend(loc="lower left", fontsize=6, ncol=2)

        # --- E: weight phase offsets
        pairs = np.arange(2, jn + 1)
        w_offsets = {}
        dodge = 0.08 * (np.arange(len(w_sets)) - 0.5 * (len(w_sets) - 1))
        for (name, w), dx in zip(w_sets.items(), dodge, strict=True):
            w_offsets[name] = weight_phase_offsets_deg(w)
            ax_e.plot(
                pairs + dx,
                w_offsets[name],
                color=controller_color(name),
                marker=controller_marker(name),
                label=controller_label(name),
            )
        ax_e.axhline(40.0, color="k", ls="--", lw=0.8, label=r"$\delta_h$ = 40°")
        _joint_axis(ax_e, jn, pairs=True)
        ax_e.set_ylabel(r"Weight phase offset $\Delta\delta^w_j$ (°)")
        ax_e.legend(loc="upper left", fontsize=6)

        # --- F: weight vs joint phase offsets
        lims = [np.inf, -np.inf]
        for name, off_w in w_offsets.items():
            r = runs[rc == name]
            if r.empty:
                continue
            off_j = np.array([float(r.iloc[0][f"phase_{j}"]) for j in range(1, jn)])
            ax_f.plot(
                off_w,
                off_j,
                ls="none",
                color=controller_color(name),
                marker=controller_marker(name),
                label=controller_label(name),
            )
            both = np.concatenate([off_w, off_j])
            both = both[np.isfinite(both)]
            if both.size:
                lims = [min(lims[0], both.min()), max(lims[1], both.max())]
        if np.isfinite(lims[0]):
            pad = 0.1 * max(lims[1] - lims[0], 10.0)
            lo, hi = lims[0] - pad, lims[1] + pad
            ax_f.plot(
                [lo, hi], [lo, hi], color="0.5", lw=0.8, ls="--", label="equal offsets"
            )
            ax_f.set_xlim(lo, hi)
            ax_f.set_ylim(lo, hi)
        ax_f.set_aspect("equal", adjustable="box")
        ax_f.set_xlabel(r"Weight phase offset $\Delta\delta^w_j$ (°)")
        ax_f.set_ylabel(r"Joint phase offset $\Delta\delta_j$ (°)")
        ax_f.legend(loc="upper left", fontsize=6)

        for ax, letter in zip(
            (ax_ak, ax_b, ax_c, ax_d, ax_e, ax_f), "ABCDEF", strict=True
        ):
            panel_label(ax, letter)
    return fig
