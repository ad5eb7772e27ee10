"""The Kruskal--Wallis H test of one metric across groups (paper §3.3, Table 5).

* :func:`kruskal_wallis` -- the test (``scipy.stats.kruskal``'s H and p, host
  independent: :func:`_kruskal_h`), its degenerate cases as a ``reason``.
"""

from __future__ import annotations

import math
from collections.abc import Hashable, Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from shcsnake.stats.groups import is_constant, split_groups

__all__ = ["KruskalResult", "kruskal_wallis"]


@dataclass(frozen=True)
class KruskalResult:
    """Kruskal--Wallis H test of one metric across groups (paper §3.3).

    ``H`` and ``p`` are NaN (and ``reason`` says why) when fewer than two groups have
    values or when every value is identical. Groups without finite values are left
    out of the test (``df`` counts the groups tested) and named in ``reason``.
    """

    H: float
    p: float
    df: int
    groups: tuple[Hashable, ...]
    n: tuple[int, ...]
    n_dropped: tuple[int, ...]
    n_total: int
    reason: str = ""

    @property
    def statistic(self) -> float:
        """Alias of ``H``."""
        return self.H

    @property
    def pvalue(self) -> float:
        """Alias of ``p``."""
        return self.p


def kruskal_wallis(
    df: pd.DataFrame,
    value: str,
    group: str,
    order: Sequence[Hashable] | None = None,
) -> KruskalResult:
    """Kruskal--Wallis H test of ``df[value]`` across ``df[group]`` (paper §3.3).

    Parameters
    ----------
    df : pandas.DataFrame
        One row per run.
    value : str
        Numeric metric column (``v_avg``, ``cot``); NaN and infinite values are dropped
        and counted in ``n_dropped``.
    group : str
        Grouping column (``controller``).
    order : sequence, optional
        Group order, see :func:`group_order`.

    Returns
    -------
    KruskalResult
        ``H`` (tie-corrected), ``p`` (chi-squared, ``df = k - 1``), group sizes.

    Examples
    --------
    >>> d = pd.DataFrame({"g": list("aaabbbcc"), "v": [1, 2, 2, 3, 3, 4, 5, 6]})
    >>> round(kruskal_wallis(d, "v", "g").H, 6)
    6.402439
    """

    gr = split_groups(df, value, group, order)
    n = tuple(int(v.size) for v in gr.values)
    tested = [v for v in gr.values if v.size]
    empty = [lab for lab, v in zip(gr.labels, gr.values, strict=True) if not v.size]
    k = len(tested)
    n_total = int(sum(n))
    reasons = []
    if empty:
        reasons.append(
            f"no finite values in group(s) {', '.join(map(repr, empty))}; "
            f"tested the other {k}"
        )
    H = p = math.nan
    if k < 2:
        reasons.append(f"need at least 2 groups with values, got {k}")
    elif is_constant(np.concatenate(tested)):
        reasons.append("all values are identical")
    else:
        H, p = _kruskal_h(tested)
    return KruskalResult(
        H=H,
        p=p,
        df=max(k - 1, 0),
        groups=gr.labels,
        n=n,
        n_dropped=gr.n_dropped,
        n_total=n_total,
        reason="; ".join(reasons),
    )


def _kruskal_h(samples: Sequence[np.ndarray]) -> tuple[float, float]:
    """H and p of ``scipy.stats.kruskal(*samples)``, its operations in its order, with
    the tie sum Σ(t³ − t) taken in integers.

    scipy raises the tie counts to the third power as floats with NumPy's CPU-dispatched
    ``power`` (an SVML loop on AVX-512 hosts); for integers the exact product is what a
    correctly rounded power gives, so H is scipy's on every host. p is χ²_{k−1}'s
    survival function (``scipy.special.chdtrc``, as scipy takes it).
    """
    from scipy import special, stats

    n = [int(v.size) for v in samples]
    total = sum(n)
    alldata = np.concatenate([np.asarray(v, dtype=np.float64) for v in samples])
    ranked = stats.rankdata(alldata)
    _, t = np.unique(alldata, return_counts=True)
    t = t.astype(np.int64)
    ties = 1 - float(np.sum(t * t * t - t)) / (total * total * total - total)
    bounds = np.cumsum([0, *n])
    ssbn = sum(
        float(np.sum(ranked[a:b])) ** 2 / k
        for a, b, k in zip(bounds[:-1], bounds[1:], n, strict=True)
    )
    h = (12.0 / (total * (total + 1)) * ssbn - 3 * (total + 1)) / ties
    return float(h), float(special.chdtrc(len(samples) - 1, h))
