"""Figure 9: speed and cost of transport against straight-channel width (paper §3.2).

(A) Average velocity v_avg (Eq. 19) and (B) COT (Eq. 20, defined only where the robot
makes net forward progress) against the channel width W for the five study controllers;
solid lines with tactile sensing (+T), dashed without.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from shcsnake.figures._style import (
    controller_color,
    controller_label,
    controller_linestyle,
    controller_marker,
    controllers_present,
    new_figure,
    panel_label,
    require_columns,
    style_context,
)

__all__ = ["plot_fig09"]


def plot_fig09(runs: pd.DataFrame, *, cot_log: bool = True) -> Figure:
    """Figure 9 from the straight-channel run rows.

    Parameters
    ----------
    runs : DataFrame
        Run rows with ``controller, width, v_avg, cot`` (and ``status``); rows with
        ``experiment == "straight"`` are used when an ``experiment`` column exists,
        and only ``status == "ok"`` rows when a ``status`` column exists.
    cot_log : bool
        Logarithmic COT axis (COT diverges as progress goes to zero).

    Returns
    -------
    Figure
        Two axes, panels A (velocity) and B (COT).
    """
    require_columns(runs, ["controller", "width", "v_avg", "cot"], "runs")
    df = runs
    if "experiment" in df.columns:
        df = df[df["experiment"].astype(str) == "straight"]
    if "status" in df.columns:
        df = df[df["status"].astype(str) == "ok"]
    ctrl = df["controller"].astype(str)

    with style_context():
        fig = new_figure(7.2, 3.2)
        ax_a, ax_b = fig.subplots(1, 2, sharex=True)
        for c in controllers_present(ctrl):
            d = df[ctrl == c].sort_values("width")
            w = d["width"].to_numpy(float)
            kw = dict(
                color=controller_color(c),
                ls=controller_linestyle(c),
                marker=controller_marker(c),
                ms=2.5,
                mfc="white" if not c.endswith("_T") else controller_color(c),
                label=controller_label(c),
            )
            ax_a.plot(w, d["v_avg"].to_numpy(float), **kw)
            cot = d["cot"].to_numpy(float)
            cot = np.where(np.isfinite(cot) & (cot > 0), cot, np.nan)
            ax_b.plot(w, cot, **kw)
        ax_a.axhline(0.0, color="0.5", lw=0.6, zorder=0)
        ax_a.set_xlabel("Channel width W (m)")
        ax_a.set_ylabel(r"Average velocity $v_{avg}$ (m/s)")
        ax_a.legend(loc="lower right", fontsize=6)
        ax_b.set_xlabel("Channel width W (m)")
        ax_b.set_ylabel("Cost of transport")
        if cot_log:
            ax_b.set_yscale("log")
        ax_b.set_title("COT where net progress > 0", loc="left")
        panel_label(ax_a, "A")
        panel_label(ax_b, "B")
    return fig
