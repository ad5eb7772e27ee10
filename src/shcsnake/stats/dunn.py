"""Dunn's post-hoc test of all group pairs with the Šidák adjustment (paper §3.3).

* :func:`dunn_sidak` -- ``scikit_posthocs.posthoc_dunn(p_adjust="sidak")``'s p-values
  as a tidy, MATLAB ``multcompare(..., "CriticalValueType", "dunn-sidak")``-style pair
  table with simultaneous intervals.
* :func:`sidak_adjust` -- the Šidák adjustment of m p-values, host independent.
"""

from __future__ import annotations

import math
from collections.abc import Hashable, Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike, NDArray

from shcsnake.stats.groups import Groups, is_constant, split_groups

__all__ = ["DUNN_COLUMNS", "DunnResult", "dunn_sidak", "sidak_adjust"]

DUNN_COLUMNS = (
    "group_a",
    "group_b",
    "n_a",
    "n_b",
    "mean_rank_a",
    "mean_rank_b",
    "mean_rank_diff",
    "se",
    "lower",
    "upper",
    "z",
    "p",
    "p_adj",
    "significant",
    "reason",
)


@dataclass(frozen=True)
class DunnResult:
    """Dunn--Šidák post-hoc comparison of all group pairs (paper §3.3).

    Attributes
    ----------
    table : pandas.DataFrame
        One row per pair (``group_a`` before ``group_b`` in the group order), columns
        ``DUNN_COLUMNS``: sizes, mean ranks, ``mean_rank_diff = mean_rank_a -
        mean_rank_b``, its standard error ``se``, the simultaneous interval
        ``[lower, upper] = mean_rank_diff -/+ z_crit * se``, the signed ``z =
        mean_rank_diff / se``, the unadjusted two-sided ``p`` and the Šidák-adjusted
        ``p_adj`` (both from ``posthoc_dunn``), ``significant = p_adj < alpha``, and a
        per-pair ``reason``.
    alpha : float
        Family-wise significance level.
    m : int
        Number of pairs compared (pairs of groups that have values).
    z_crit : float
        Normal critical value at the Šidák level ``1 - (1 - alpha)**(1/m)``.
    tie_correction : float
        ``sum(t**3 - t) / (12 (N - 1))`` over tie groups of size ``t``.
    n_total : int
        Number of values ranked.
    reason : str
        Why the whole table is NaN or empty, ``""`` otherwise.
    """

    table: pd.DataFrame
    alpha: float
    m: int
    z_crit: float
    tie_correction: float
    n_total: int
    reason: str = ""


def dunn_sidak(
    df: pd.DataFrame,
    value: str,
    group: str,
    order: Sequence[Hashable] | None = None,
    alpha: float = 0.05,
) -> DunnResult:
    """Dunn's test of all group pairs with the Šidák adjustment (paper §3.3).

    The adjusted p-values are those of
    ``scikit_posthocs.posthoc_dunn(..., p_adjust="sidak")``. The interval is MATLAB's
    ``multcompare`` one: ``mean_rank_diff -/+ z_crit * se`` with ``z_crit`` the normal
    quantile ``1 - alpha_s / 2`` at the Šidák level ``alpha_s = 1 - (1 - alpha)**(1/m)``
    over the ``m`` pairs, and

    ``se = sqrt((N (N + 1) / 12 - sum(t**3 - t) / (12 (N - 1))) (1/n_a + 1/n_b))``,

    the tie-corrected standard error of ``posthoc_dunn`` (Glantz 2012; equal to
    MATLAB's ``N (N + 1) / 12 * (1 - sum(t**3 - t) / (N**3 - N))``). Hence the
    interval excludes 0 exactly when ``p_adj < alpha``.

    Parameters
    ----------
    df, value, group, order
        As in :func:`kruskal_wallis`.
    alpha : float, optional
        Family-wise significance level (default 0.05).

    Returns
    -------
    DunnResult
        The pair table and the constants used.

    Examples
    --------
    >>> d = pd.DataFrame({"g": list("aaabbbcc"), "v": [1, 2, 2, 3, 3, 4, 5, 6]})
    >>> t = dunn_sidak(d, "v", "g").table
    >>> t[["group_a", "group_b", "mean_rank_diff"]].values.tolist()
    [['a', 'b', -3.0], ['a', 'c', -5.5], ['b', 'c', -2.5]]
    """
    from scipy import stats

    if not 0.0 < alpha < 1.0:
        raise ValueError(f"alpha must be in (0, 1), got {alpha!r}")
    gr = split_groups(df, value, group, order)
    present = [i for i, v in enumerate(gr.values) if v.size]
    m = len(present) * (len(present) - 1) // 2
    pooled = np.concatenate(gr.values) if gr.values else np.empty(0)
    mean_rank, ties, variance = _rank_summary(gr, pooled)

    reason = ""
    if len(present) < 2:
        reason = f"need at least 2 groups with values, got {len(present)}"
    elif is_constant(pooled) or variance <= 0.0:
        reason = "all values are identical"

    z_crit = math.nan
    p_raw = p_adj = None
    if m and not reason:
        alpha_s = -math.expm1(math.log1p(-alpha) / m)
        z_crit = float(stats.norm.isf(alpha_s / 2.0))
        p_raw, p_adj = _posthoc_dunn(gr, pooled)

    rows = _dunn_rows(gr, mean_rank, variance, z_crit, p_raw, p_adj, alpha, reason)
    return DunnResult(
        table=pd.DataFrame(rows, columns=list(DUNN_COLUMNS)),
        alpha=float(alpha),
        m=m,
        z_crit=z_crit,
        tie_correction=ties,
        n_total=int(pooled.size),
        reason=reason,
    )


def _rank_summary(gr: Groups, pooled: np.ndarray) -> tuple[list[float], float, float]:
    """Mean rank of each group in the pooled ranking, the tie correction
    ``sum(t**3 - t) / (12 (N - 1))`` and the rank variance ``N (N + 1) / 12 - ties``."""
    from scipy import stats

    n_total = int(pooled.size)
    ranks = stats.rankdata(pooled) if n_total else pooled
    bounds = np.cumsum([0] + [v.size for v in gr.values])
    mean_rank = [
        float(ranks[a:b].mean()) if b > a else math.nan
        for a, b in zip(bounds[:-1], bounds[1:], strict=True)
    ]
    _, t = np.unique(pooled, return_counts=True)
    t = t.astype(np.int64)  # t³ − t in integers: exact, as the float power is for them
    ties = float(np.sum(t * t * t - t)) / (12.0 * (n_total - 1)) if n_total > 1 else 0.0
    return mean_rank, ties, n_total * (n_total + 1) / 12.0 - ties


def _posthoc_dunn(gr: Groups, pooled: np.ndarray) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Unadjusted and Šidák-adjusted p of ``scikit_posthocs.posthoc_dunn``, indexed by
    the group's position."""
    import scikit_posthocs as sp

    long = pd.DataFrame(
        {
            "value": pooled,
            "group": np.repeat(np.arange(len(gr.labels)), [v.size for v in gr.values]),
        }
    )
    p_raw = sp.posthoc_dunn(long, val_col="value", group_col="group", p_adjust=None)
    # p_adjust="sidak" would apply statsmodels' -expm1(m log1p(-p)) with NumPy's
    # CPU-dispatched expm1/log1p (other last bits on AVX-512 hosts): the same formula
    # with the fixed ufuncs, over the same m = k(k-1)/2 pairs of the upper triangle
    vs = p_raw.to_numpy(dtype=float, copy=True)
    upper = np.triu_indices(vs.shape[0], 1)
    vs[upper] = sidak_adjust(vs[upper])
    lower = np.tril_indices(vs.shape[0], -1)
    vs[lower] = vs.T[lower]
    p_adj = pd.DataFrame(vs, index=p_raw.index, columns=p_raw.columns)
    return p_raw, p_adj


def sidak_adjust(p: ArrayLike) -> NDArray[np.float64]:
    """Šidák-adjusted p of m tests, ``1 - (1 - p)**m``, as statsmodels' ``multipletests(p,
    method="sidak")`` computes it: ``-expm1(m log1p(-p))`` clipped at 1, with the
    host-independent ufuncs of :mod:`shcsnake._libm`.

    >>> [round(float(v), 6) for v in sidak_adjust([0.01, 0.5])]
    [0.0199, 0.75]
    """
    from shcsnake import _libm

    p = np.asarray(p, dtype=np.float64)
    adj = -_libm.expm1(p.size * _libm.log1p(-p))
    return np.minimum(adj, 1.0)


def _dunn_rows(
    gr: Groups,
    mean_rank: list[float],
    variance: float,
    z_crit: float,
    p_raw: pd.DataFrame | None,
    p_adj: pd.DataFrame | None,
    alpha: float,
    reason: str,
) -> list[dict]:
    """One row of :data:`DUNN_COLUMNS` per pair ``i < j`` in group order."""
    rows = []
    n = [v.size for v in gr.values]
    for i in range(len(gr.labels)):
        for j in range(i + 1, len(gr.labels)):
            row = {
                "group_a": gr.labels[i],
                "group_b": gr.labels[j],
                "n_a": n[i],
                "n_b": n[j],
                "mean_rank_a": mean_rank[i],
                "mean_rank_b": mean_rank[j],
                "mean_rank_diff": mean_rank[i] - mean_rank[j],
                "se": math.nan,
                "lower": math.nan,
                "upper": math.nan,
                "z": math.nan,
                "p": math.nan,
                "p_adj": math.nan,
                "significant": False,
                "reason": reason,
            }
            if not n[i] or not n[j]:
                missing = gr.labels[i] if not n[i] else gr.labels[j]
                row["reason"] = f"no finite values in group {missing!r}"
            elif p_adj is not None:
                se = math.sqrt(variance * (1.0 / n[i] + 1.0 / n[j]))
                d = row["mean_rank_diff"]
                row.update(
                    se=se,
                    lower=d - z_crit * se,
                    upper=d + z_crit * se,
                    z=d / se,
                    p=float(p_raw.loc[i, j]),
                    p_adj=float(p_adj.loc[i, j]),
                )
                row["significant"] = bool(row["p_adj"] < alpha)
            rows.append(row)
    return rows
