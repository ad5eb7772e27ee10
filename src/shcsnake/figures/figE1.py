"""Figure E1: where the motors' work goes, per controller and experiment (not in the
paper; issue 31 §2).

One panel per experiment (open water, straight channels over every width, uneven
channels): for each controller, the motors' positive work per run as mean power (W),
stacked by where it goes (:mod:`shcsnake.energy`): the fluid's drag, the walls'
damping, friction on Eq. (23)'s stiction ramp (with the implicit step's share) and off
it, the motors' own negative work, and the rest (the body's and the water's kinetic
energy and the walls' elastic energy at the end, and the difference between Eq. (20)'s
pairing of the motor work and the balance's). Diamonds: Eq. (20)'s numerator Σ |u φ̇|
per second of the COT window (open, ours) and the power COT · G · m_total · v that the
paper's Tables 4 and 5 imply (black), so a bar shows which sink would have to grow for
our motors to do the paper's work.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from shcsnake.figures._style import (
    CONTROLLER_SHORT_LABELS,
    ENERGY_SINK_COLORS,
    new_figure,
    panel_label,
    require_columns,
    style_context,
)

__all__ = ["SINKS", "plot_figE1"]

#: Each stacked sink (:data:`ENERGY_SINK_COLORS`) and the accounts (mean powers of
#: :func:`shcsnake.tables.energy_table`) it is minus the sum of; the last is the rest.
SINKS = {
    "drag": ("e_drag_w",),
    "wall damping": ("e_wall_damping_w",),
    "stiction": ("e_stiction_w", "e_stiction_implicit_w"),
    "kinetic friction": ("e_kinetic_friction_w",),
    "motors' negative work": ("e_motor_neg_w",),
}
_REST = "kinetic and elastic energy, quadrature"
_PAPER = "paper COT·G·m·v"
_TITLES = {"open_water": "Open water", "straight": "Straight channels",
           "uneven": "Uneven channels"}  # fmt: skip


def _sinks(row: pd.Series) -> dict[str, float]:
    """The stacked powers of one table row (W, positive: energy taken)."""
    out = {name: -float(sum(row[c] for c in cols)) for name, cols in SINKS.items()}
    out[_REST] = float(row["e_motor_pos_w"]) - sum(out.values())
    return out


def plot_figE1(runs: pd.DataFrame) -> Figure:
    """Figure E1 from the run rows (with the energy accounts' columns).

    Parameters
    ----------
    runs : DataFrame
        ``runs.parquet``: the rows with ``status == "ok"`` of each experiment.

    Returns
    -------
    Figure
        One axes per experiment present, in the table's order.
    """
    from shcsnake.tables import energy_table

    require_columns(runs, ["experiment", "controller", "status"], "runs")
    table = energy_table(runs)
    if table.empty:
        raise ValueError("runs has no run with status ok")
    experiments = list(dict.fromkeys(table["experiment"]))
    with style_context():
        fig = new_figure(7.2, 3.0)
        axes = np.atleast_1d(fig.subplots(1, len(experiments), sharey=False))
        for k, (ax, exp) in enumerate(zip(axes, experiments, strict=True)):
            t = table[table["experiment"] == exp].reset_index(drop=True)
            x = np.arange(len(t))
            bottom = np.zeros(len(t))
            for name, color in ENERGY_SINK_COLORS.items():
                h = np.array([_sinks(row)[name] for _, row in t.iterrows()])
                ax.bar(x, h, 0.7, bottom=bottom, color=color, lw=0,
                       label=name if k == 0 else None)  # fmt: skip
                bottom = bottom + h
            ax.plot(x, t["e_eq20_window_w"], "D", ms=3.5, mfc="white", mec="black",
                    mew=0.7, label="Σ|uφ̇| (Eq. 20)" if k == 0 else None)  # fmt: skip
            paper = t["paper_eq20_implied_w"].to_numpy(float)
            if np.isfinite(paper).any():
                ax.plot(x, paper, "D", ms=3.5, color="black", label=_PAPER)
            ax.set_xticks(x)
            ax.set_xticklabels(
                [CONTROLLER_SHORT_LABELS.get(c, c) for c in t["controller"]],
                fontsize=6,
            )
            ax.set_title(_TITLES.get(exp, exp), loc="left")
            ax.axhline(0.0, color="0.5", lw=0.6, zorder=0)
            panel_label(ax, "ABCDEFGH"[k])
        axes[0].set_ylabel("mean power per run (W)")
        legend = {}  # label -> handle, each label once
        for ax in axes:
            for h, lab in zip(*ax.get_legend_handles_labels(), strict=True):
                legend.setdefault(lab, h)
        fig.legend(legend.values(), legend.keys(), loc="outside lower center", ncol=4,
                   fontsize=6)  # fmt: skip
    return fig
