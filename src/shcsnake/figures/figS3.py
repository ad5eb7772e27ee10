"""Supplementary Figure S3: convergence of the bootstrapped velocity intervals (§3.3).

As Figure S2 (:func:`shcsnake.figures.figS2.plot_convergence`) for the mean velocity
v_avg over the uneven channels; the dotted lines mark ``results/stats/v_avg/bca.csv``,
the grey bands their Monte-Carlo errors and the ticks where each bound stabilises.
"""

from __future__ import annotations

import pandas as pd
from matplotlib.figure import Figure

from shcsnake.figures.figS2 import plot_convergence

__all__ = ["plot_figS3"]


def plot_figS3(convergence: pd.DataFrame, bca: pd.DataFrame | None = None) -> Figure:
    """Figure S3: convergence of the velocity intervals (uneven channels).

    Parameters
    ----------
    convergence : DataFrame
        :func:`shcsnake.figures.figS2.convergence_by_group` of ``v_avg``.
    bca : DataFrame, optional
        ``results/stats/v_avg/bca.csv``.
    """
    return plot_convergence(
        convergence,
        ylabel=r"Mean velocity $v_{avg}$ (m/s)",
        bca=bca,
        title="Convergence of the bootstrapped 95 % intervals of the mean velocity",
    )
