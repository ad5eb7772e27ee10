"""The sensitivity study's heatmap: every claim of the paper × every reading (SPEC §10).

One row per claim (the scorecard's order, sections separated and named), one column
per reading; a cell is coloured by that reading's verdict (holds, fails, n/a, absent).
Rows whose verdict depends on the reading are marked at the right, and each column is
headed by its number of claims held. Built from :func:`shcsnake.sensitivity.claims_matrix`
and saved by :func:`shcsnake.figures._style.save_figure` (deterministic metadata).
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from matplotlib.colors import ListedColormap
from matplotlib.figure import Figure
from matplotlib.patches import Patch

from shcsnake.figures._style import new_figure, require_columns, style_context

__all__ = ["VERDICT_COLORS", "plot_sensitivity"]

#: Paul Tol's colour-blind-safe "bright" blue / red, grey for n/a, white for absent.
VERDICT_COLORS = {
    "holds": "#4477AA",
    "fails": "#EE6677",
    "n/a": "#BBBBBB",
    "absent": "#FFFFFF",
}


def plot_sensitivity(
    claims: pd.DataFrame, summary: pd.DataFrame | None = None
) -> Figure:
    """Claims × readings heatmap of the verdicts.

    Parameters
    ----------
    claims : DataFrame
        :func:`shcsnake.sensitivity.claims_matrix` (``id, section, reading, verdict``).
    summary : DataFrame, optional
        :func:`shcsnake.sensitivity.summary`; only its reading order is used (default:
        the order of ``claims``).

    Returns
    -------
    Figure
        One axis; x: readings, y: claims.
    """
    from shcsnake.sensitivity import verdict_table

    require_columns(claims, ["id", "section", "reading", "verdict"], "claims")
    verdicts = verdict_table(claims)
    if summary is not None:
        verdicts = verdicts[list(summary["reading"])]
    names = list(verdicts.columns)
    keys = list(VERDICT_COLORS)
    codes = verdicts.apply(lambda col: col.map(keys.index)).fillna(keys.index("absent"))
    sections = (
        claims.drop_duplicates("id").set_index("id").loc[verdicts.index, "section"]
    )
    n_rows, n_cols = verdicts.shape
    # fixed margins (inches): claim ids left, section names right, readings on top
    left, right, top, bottom, cell_w, cell_h = 1.3, 1.8, 0.75, 0.5, 0.42, 0.062
    width, height = left + right + cell_w * n_cols, top + bottom + cell_h * n_rows
    with style_context():
        fig = new_figure(width, height, layout=None)
        fig.subplots_adjust(left=left / width, right=1 - right / width,
                            top=1 - top / height, bottom=bottom / height)  # fmt: skip
        ax = fig.add_subplot()
        ax.imshow(codes.to_numpy(int), aspect="auto", interpolation="nearest",
                  cmap=ListedColormap(list(VERDICT_COLORS.values())), vmin=0,
                  vmax=len(keys) - 1)  # fmt: skip
        held = (verdicts == "holds").sum()
        ax.set_xticks(np.arange(n_cols), [f"{n}\n{held[n]} hold" for n in names],
                      rotation=60, ha="left", fontsize=5.5)  # fmt: skip
        ax.xaxis.tick_top()
        ax.set_yticks(np.arange(n_rows), list(verdicts.index), fontsize=3.2)
        ax.tick_params(axis="both", length=0, pad=1.5)
        _mark_sections(ax, sections, n_cols)
        flips = np.flatnonzero(verdicts.nunique(axis=1).to_numpy() > 1)
        ax.plot(np.full(flips.size, n_cols - 0.3), flips, ls="none", marker="<",
                ms=2.2, color="k", clip_on=False)  # fmt: skip
        ax.set_xlim(-0.5, n_cols - 0.5)
        handles = [Patch(color=VERDICT_COLORS[k], label=k) for k in keys[:3]]
        handles.append(
            Patch(facecolor="white", edgecolor="0.6", lw=0.4, label="not listed")
        )
        fig.legend(handles=handles, loc="lower center", ncol=4, fontsize=5.5,
                   frameon=False, bbox_to_anchor=(0.5, 0.0),
                   title=f"◀ verdict depends on the reading ({flips.size} claims)",
                   title_fontsize=5.5)  # fmt: skip
    return fig


def _mark_sections(ax, sections: pd.Series, n_cols: int) -> None:
    """White rules between sections and each section's name at the right."""
    values = sections.to_numpy()
    starts = [0] + [i for i in range(1, len(values)) if values[i] != values[i - 1]]
    ends = starts[1:] + [len(values)]
    for a, b in zip(starts, ends, strict=True):
        if a:
            ax.axhline(a - 0.5, color="white", lw=1.2)
        ax.text(n_cols - 0.5 + 0.6, (a + b - 1) / 2, str(values[a]), fontsize=5,
                va="center", ha="left", clip_on=False)  # fmt: skip
