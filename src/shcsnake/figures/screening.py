"""The screening study's figure (SPEC §12): what moves Table 5's levels.

(A, B) mu* of every parameter for the velocity level and the COT level (ours over the
paper's, averaged over the five controllers), with mu*'s bootstrap interval and the
channel sample's noise floor of an elementary effect (dashed); (C) mu* of every
parameter for every quantity, each column scaled by its largest mu*. Built from
:func:`shcsnake.screening.morris_indices` and saved by
:func:`shcsnake.figures._style.save_figure` (deterministic metadata).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from shcsnake.figures._style import (
    new_figure,
    panel_label,
    require_columns,
    style_context,
)

__all__ = ["plot_screening"]

#: Paul Tol's "bright" blue (velocity) and red (COT).
LEVEL_COLORS = {"v_ratio": "#4477AA", "cot_ratio": "#EE6677"}


def plot_screening(morris: pd.DataFrame, cfg: Mapping[str, Any]) -> Figure:
    """mu* bars for the two levels and a parameter × quantity map of scaled mu*.

    Parameters
    ----------
    morris : DataFrame
        ``morris.csv`` (:func:`shcsnake.screening.morris_indices`).
    cfg : mapping
        The config; its ``screening.parameters`` give the rows' order.
    """
    require_columns(
        morris,
        ["quantity", "parameter", "mu_star", "mu_star_conf", "noise_ee"],
        "morris",
    )
    keys = [str(p["key"]) for p in cfg["screening"]["parameters"]]
    quantities = list(pd.unique(morris["quantity"]))
    with style_context():
        fig = new_figure(10.0, 0.28 * len(keys) + 2.2)
        grid = fig.add_gridspec(1, 3, width_ratios=[1.0, 1.0, 2.2])
        for j, q in enumerate(("v_ratio", "cot_ratio")):
            ax = fig.add_subplot(grid[0, j])
            m = morris[morris["quantity"] == f"level.{q}"].set_index("parameter")
            m = m.reindex(keys)
            y = np.arange(len(keys))
            ax.barh(
                y,
                m["mu_star"].to_numpy(float),
                xerr=m["mu_star_conf"].to_numpy(float),
                color=LEVEL_COLORS[q],
                error_kw={"lw": 0.6, "capsize": 1.5},
            )
            noise = m["noise_ee"].dropna()
            if len(noise):
                ax.axvline(float(noise.iloc[0]), color="0.3", lw=0.7, ls="--")
            ax.set_yticks(y, keys if j == 0 else [""] * len(keys), fontsize=6)
            ax.invert_yaxis()
            title = "velocity level" if q == "v_ratio" else "COT level"
            ax.set_title(f"{title} (ours / paper)", fontsize=8)
            ax.set_xlabel("mu* (per whole range)", fontsize=7)
            ax.tick_params(axis="x", labelsize=6)
            panel_label(ax, "AB"[j], x=-0.1 if j else -0.75)
        ax = fig.add_subplot(grid[0, 2])
        table = morris.pivot_table(
            index="parameter", columns="quantity", values="mu_star", sort=False
        ).reindex(index=keys, columns=quantities)
        scaled = table / table.max(axis=0).replace(0.0, np.nan)
        ax.imshow(scaled.to_numpy(float), aspect="auto", cmap="viridis", vmin=0,
                  vmax=1, interpolation="nearest")  # fmt: skip
        ax.set_yticks(np.arange(len(keys)), [""] * len(keys))
        ax.set_xticks(np.arange(len(quantities)), quantities, rotation=90, fontsize=5)
        ax.set_title("mu* / largest mu* of the quantity", fontsize=8)
        panel_label(ax, "C", x=-0.02)
    return fig
