"""Supplementary Figure S1: learning curves of the SHC weight optimisation (§2.2.6).

(A) Average velocity and (B) cost of transport of the 10 s open-water evaluation at each
gradient-descent iteration (SPEC §6); both stabilise as λ converges.
"""

from __future__ import annotations

import pandas as pd
from matplotlib.figure import Figure

from shcsnake.figures._style import (
    controller_color,
    new_figure,
    panel_label,
    require_columns,
    style_context,
)

__all__ = ["plot_figS1"]


def plot_figS1(
    iterations: pd.DataFrame, *, controller: str = "shc_learned_T"
) -> Figure:
    """Figure S1 from ``results/learning/iterations.parquet``.

    Parameters
    ----------
    iterations : DataFrame
        One row per iteration: ``iteration, v_avg, cot`` (and ``cost``).
    controller : str
        Controller whose colour the curves take.

    Returns
    -------
    Figure
        Two axes: A (velocity), B (COT).
    """
    require_columns(iterations, ["iteration", "v_avg", "cot"], "iterations")
    it = iterations.sort_values("iteration")
    col = controller_color(controller)
    with style_context():
        fig = new_figure(7.2, 2.8)
        ax_a, ax_b = fig.subplots(1, 2, sharex=True)
        ax_a.plot(it["iteration"], it["v_avg"], color=col, marker=".", ms=3)
        ax_a.set_ylabel(r"Average velocity $v_{avg}$ (m/s)")
        ax_b.plot(it["iteration"], it["cot"], color=col, marker=".", ms=3)
        ax_b.set_ylabel("Cost of transport")
        for ax in (ax_a, ax_b):
            ax.set_xlabel("Iteration")
            ax.grid(True, lw=0.3, color="0.85")
        n = len(it)
        ax_a.set_title(f"Gradient descent, {n} iteration{'s' * (n != 1)}", loc="left")
        panel_label(ax_a, "A")
        panel_label(ax_b, "B")
    return fig
