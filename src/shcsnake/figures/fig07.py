"""Figure 7: SHC weight matrices and weight amplitudes (paper §3.1.2–3.1.3).

(A) The 5 × 18 weight matrices w = [w^s, −w^s] (Eqs. 13–14, 17) of the
lateral-undulation, anguilliform and learned SHC controllers: joints (tail 1 … head 5)
against kernels (1–9 the positive cycle, 10–18 the negative one); (B) the weight
amplitude of each joint, the maximum of row j of w.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.colors import TwoSlopeNorm
from matplotlib.figure import Figure

from shcsnake.control.weight_phases import weight_amplitude
from shcsnake.figures._style import (
    controller_color,
    controller_label,
    new_figure,
    panel_label,
    style_context,
)

__all__ = ["plot_fig07"]

_MARKERS = ("o", "^", "D", "s", "v")


def plot_fig07(weights: Mapping[str, np.ndarray], *, annotate: bool = True) -> Figure:
    """Figure 7 from named weight matrices.

    Parameters
    ----------
    weights : dict[str, array (joints, K)]
        Weight matrices w by controller name, in plotting order (e.g. ``shc_lu``,
        ``shc_anguilliform``, ``shc_learned``; from
        ``weight_matrix(controller_weights(cfg, c))``).
    annotate : bool
        Print each non-zero weight in its cell.

    Returns
    -------
    Figure
        One heatmap axis per matrix, a colour bar and the weight-amplitude axis (B).
    """
    if not weights:
        raise ValueError("weights must name at least one weight matrix")
    w_sets = {}
    for name, w in weights.items():
        arr = np.asarray(w, dtype=float)
        if arr.ndim != 2 or arr.shape[1] % 2:
            raise ValueError(
                f"weights[{name!r}] must be a joints-by-K matrix with K even, "
                f"got shape {arr.shape}"
            )
        w_sets[str(name)] = arr

    with style_context():
        fig = new_figure(7.2, 1.35 * len(w_sets) + 1.4)
        gs = fig.add_gridspec(len(w_sets), 2, width_ratios=[2.3, 1.0])
        heat_axes = _panel_heatmaps(fig, gs, w_sets, annotate)
        ax_b = fig.add_subplot(gs[:, 1])
        _panel_amplitudes(ax_b, w_sets)
        panel_label(heat_axes[0], "A", x=-0.06)
        panel_label(ax_b, "B")
    return fig


def _panel_heatmaps(
    fig: Figure, gs: Any, w_sets: Mapping[str, np.ndarray], annotate: bool
) -> list[Axes]:
    """A: one heatmap per weight matrix on one diverging scale, and its colour bar;
    returns the heatmap axes."""
    vmax = max(float(np.nanmax(np.abs(w))) for w in w_sets.values()) or 1.0
    norm = TwoSlopeNorm(vcenter=0.0, vmin=-vmax, vmax=vmax)
    n = len(w_sets)
    heat_axes = []
    im = None
    for i, (name, w) in enumerate(w_sets.items()):
        ax = fig.add_subplot(gs[i, 0])
        nj, k = w.shape
        im = ax.imshow(
            w,
            origin="lower",
            cmap="RdBu_r",
            norm=norm,
            aspect="auto",
            extent=(0.5, k + 0.5, 0.5, nj + 0.5),
            interpolation="nearest",
        )
        ax.axvline(k / 2 + 0.5, color="k", lw=0.8)
        if annotate:
            _annotate(ax, w, vmax)
        ax.set_xticks(np.arange(1, k + 1))
        ax.set_yticks(np.arange(1, nj + 1))
        ax.tick_params(axis="x", labelsize=6)
        ax.set_ylabel("Joint $j$")
        ax.set_title(controller_label(name), loc="left")
        for side in ("top", "right"):
            ax.spines[side].set_visible(True)
        if i == n - 1:
            ax.set_xlabel("Kernel $k$ (1–9 positive cycle, 10–18 negative cycle)")
        heat_axes.append(ax)
    cbar = fig.colorbar(im, ax=heat_axes, location="right", shrink=0.9, pad=0.02)
    cbar.set_label("Weight $w_{jk}$")
    return heat_axes


def _annotate(ax: Axes, w: np.ndarray, vmax: float) -> None:
    """Each non-zero weight printed in its cell (white on the dark ones)."""
    nj, k = w.shape
    for j in range(nj):
        for kk in range(k):
            v = w[j, kk]
            if v == 0 or not np.isfinite(v):
                continue
            ax.text(
                kk + 1,
                j + 1,
                f"{v:.1f}",
                ha="center",
                va="center",
                fontsize=4.5,
                color="white" if abs(v) > 0.6 * vmax else "black",
            )


def _panel_amplitudes(ax: Axes, w_sets: Mapping[str, np.ndarray]) -> None:
    """B: the weight amplitude of each joint, max_k w_jk, one line per matrix."""
    for i, (name, w) in enumerate(w_sets.items()):
        amp = weight_amplitude(w)
        ax.plot(
            np.arange(1, amp.size + 1),
            amp,
            color=controller_color(name),
            marker=_MARKERS[i % len(_MARKERS)],
            label=controller_label(name),
        )
    nj = next(iter(w_sets.values())).shape[0]
    ax.set_xticks(np.arange(1, nj + 1))
    ax.set_xlabel("Joint $j$ (1 = tail, 5 = head)")
    ax.set_ylabel("Weight amplitude $\\max_k w_{jk}$")
    ax.set_ylim(bottom=0.0)
    ax.legend(loc="lower left", fontsize=6)
    ax.set_title("Weight amplitude per joint", loc="left")
