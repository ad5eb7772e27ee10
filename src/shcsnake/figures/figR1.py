"""Figure R1: Table 5 across replicated channel draws (SPEC §11; not in the paper).

One panel per cell kind of Table 5 (valid runs, the three progress categories, the BCa
bounds of COT and velocity): for each study controller, the value of every draw (the
primary draw, the study's own 65 channels, filled; the others open), their 95 %
prediction interval for one more draw (grey bar) and the paper's value (black bar).
It shows how far one draw of channels decides each number of Table 5.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from shcsnake.figures._style import (
    CONTROLLER_SHORT_LABELS,
    controller_color,
    controllers_present,
    new_figure,
    panel_label,
    require_columns,
    style_context,
)

__all__ = ["PANELS", "plot_figR1"]

#: (column of Table 5, axis label), in panel order.
PANELS = (
    ("n_valid", "valid runs"),
    ("continual_pct", "continual (%)"),
    ("intermittent_pct", "intermittent (%)"),
    ("ceased_pct", "ceased (%)"),
    ("cot_lower", "COT, BCa lower"),
    ("cot_upper", "COT, BCa upper"),
    ("v_lower", "v (m/s), BCa lower"),
    ("v_upper", "v (m/s), BCa upper"),
)


def plot_figR1(table5: pd.DataFrame, spread: pd.DataFrame | None = None) -> Figure:
    """Figure R1 from the per-draw Table 5 (``replicates/table5.csv``).

    Parameters
    ----------
    table5 : DataFrame
        One row per draw and controller: ``draw, controller`` and the Table 5 columns
        with their ``<column>_paper`` values (``n_valid`` has none).
    spread : DataFrame, optional
        :func:`shcsnake.replicates.table5_spread` of ``table5`` (computed if absent).
    """
    from shcsnake.replicates import table5_spread

    require_columns(table5, ["draw", "controller"] + [c for c, _ in PANELS], "table5")
    spread = table5_spread(table5) if spread is None else spread
    ctrl = table5["controller"].astype(str)
    controllers = controllers_present(ctrl)
    n_draws = int(table5["draw"].nunique())
    with style_context():
        fig = new_figure(7.2, 4.4)
        axes = fig.subplots(2, 4).ravel()
        for k, (ax, (col, label)) in enumerate(zip(axes, PANELS, strict=True)):
            for i, c in enumerate(controllers):
                d = table5[ctrl == c]
                y = d[col].to_numpy(float)
                primary = d["draw"].to_numpy() == 0
                jitter = np.linspace(-0.15, 0.15, len(y)) if len(y) > 1 else [0.0]
                x = i + np.asarray(jitter)
                color = controller_color(c)
                ax.scatter(x[~primary], y[~primary], s=9, facecolors="white",
                           edgecolors=color, linewidths=0.7, zorder=3)  # fmt: skip
                ax.scatter(x[primary], y[primary], s=12, color=color, zorder=4)
                s = spread[(spread["controller"] == c) & (spread["column"] == col)]
                if len(s) and np.isfinite(s["pi_lower"].iloc[0]):
                    lo, hi = s["pi_lower"].iloc[0], s["pi_upper"].iloc[0]
                    ax.add_patch(_bar(i, lo, hi))
                paper = f"{col}_paper"
                if paper in d and np.isfinite(d[paper].iloc[0]):
                    ax.hlines(d[paper].iloc[0], i - 0.3, i + 0.3, color="black",
                              lw=1.2, zorder=5)  # fmt: skip
            ax.set_xticks(range(len(controllers)))
            ax.set_xticklabels(
                [CONTROLLER_SHORT_LABELS.get(c, c) for c in controllers],
                rotation=60, fontsize=5,
            )  # fmt: skip
            ax.set_title(label, loc="left", fontsize=7)
            ax.set_xlim(-0.6, len(controllers) - 0.4)
            panel_label(ax, "ABCDEFGH"[k], x=-0.3)
        fig.suptitle(
            f"Table 5 over {n_draws} channel draws: draw 0 filled, others open; grey: "
            "95 % prediction interval; black: the paper",
            fontsize=7,
        )
    return fig


def _bar(i: int, lo: float, hi: float):
    from matplotlib.patches import Rectangle

    return Rectangle((i - 0.25, lo), 0.5, hi - lo, color="0.85", zorder=1, lw=0)
