"""Statistics of the uneven-channel experiment (paper §2.3.3, §3.3, Table 5; SPEC §7).

* :func:`kruskal_wallis` -- Kruskal--Wallis H test per metric (``scipy.stats.kruskal``).
* :func:`dunn_sidak` -- Dunn's post-hoc test with the Šidák adjustment
  (``scikit_posthocs.posthoc_dunn(p_adjust="sidak")``) as a tidy, MATLAB
  ``multcompare(..., "CriticalValueType", "dunn-sidak")``-style pair table.
* :func:`bca_interval`, :func:`bca_by_group` -- bias-corrected and accelerated (BCa)
  bootstrap interval of the mean (``scipy.stats.bootstrap(method="BCa")``).
* :func:`bootstrap_convergence` -- percentile and BCa intervals on prefixes of one
  bootstrap distribution (Supplementary Figures S2--S3), using
  :func:`bca_from_distribution` and :func:`percentile_from_distribution`.
* :func:`anova_sample_size`, :func:`anova_power` -- the G*Power one-way ANOVA
  calculation of §2.3.3 (``statsmodels`` ``FTestAnovaPower``); :func:`power_analysis`
  runs it on the config's ``stats.power_*`` keys and :func:`write_power` writes
  ``power.csv``.
* :func:`bca_mc_error` -- the Monte-Carlo error of each BCa bound over independent
  bootstrap seeds; :func:`supported_decimals`, :func:`round_to_error` and
  :func:`format_with_error` print a bound with no more digits than that error supports.
* :func:`run_stats` -- all of the above for one metric, written to CSV files.

Degenerate input (an empty group, a single value, constant data, NaN values such as an
undefined COT) never raises from inside scipy: the affected numbers are NaN and a
``reason`` string says why. Non-finite values are dropped and counted (``n_dropped``).
A ``reason`` of ``""`` means the result is regular.
"""

from __future__ import annotations

import dataclasses
import math
import os
import warnings
from collections.abc import Hashable, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import NamedTuple

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike, NDArray

from shcsnake import seeds
from shcsnake.io import write_text_atomic

# scipy.stats, scikit-posthocs and statsmodels (~1.1 s to import) are imported by the
# functions that use them: the tables and the scorecard need only the formatting helpers

__all__ = [
    "BCaResult",
    "DunnResult",
    "Interval",
    "KruskalResult",
    "PowerResult",
    "StatsResult",
    "anova_power",
    "anova_sample_size",
    "bca_by_group",
    "bca_from_distribution",
    "bca_interval",
    "bootstrap_convergence",
    "bca_mc_error",
    "compute_stats",
    "dunn_sidak",
    "format_with_error",
    "group_order",
    "group_rng",
    "kruskal_wallis",
    "percentile_from_distribution",
    "power_analysis",
    "round_to_error",
    "run_stats",
    "stable_from",
    "stats_frames",
    "supported_decimals",
    "write_power",
]

BCA_COLUMNS = (
    "group",
    "n",
    "n_dropped",
    "mean",
    "lower",
    "upper",
    "lower_mcse",
    "upper_mcse",
    "mc_replicates",
    "reason",
)
#: Bootstrap seeds of the Monte-Carlo error of the BCa bounds (``shcsnake stats``).
MC_REPLICATES = 20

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


# --------------------------------------------------------------------------- results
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


@dataclass(frozen=True)
class BCaResult:
    """BCa bootstrap confidence interval of one group's mean (Figure 10C-D, Table 5).

    ``lower_mcse`` and ``upper_mcse`` are the Monte-Carlo standard errors of the bounds
    (:func:`bca_mc_error` over ``mc_replicates`` independent bootstrap seeds; NaN when
    not computed).
    """

    group: Hashable
    n: int
    n_dropped: int
    mean: float
    lower: float
    upper: float
    reason: str = ""
    lower_mcse: float = math.nan
    upper_mcse: float = math.nan
    mc_replicates: int = 0


class Interval(NamedTuple):
    """``(lower, upper)`` of a confidence interval."""

    lower: float
    upper: float


@dataclass(frozen=True)
class PowerResult:
    """A priori sample size of a one-way ANOVA (paper §2.3.3).

    ``nobs_total`` is the (fractional) total sample size that reaches ``power``;
    ``n_per_group = ceil(nobs_total / k_groups)``; ``achieved_power`` is the power
    with ``n_per_group * k_groups`` observations.
    """

    effect_size: float
    alpha: float
    power: float
    k_groups: int
    nobs_total: float
    n_per_group: int
    achieved_power: float


@dataclass(frozen=True)
class StatsResult:
    """Everything :func:`run_stats` computed and the files it wrote."""

    kruskal: KruskalResult
    dunn: DunnResult
    bca: tuple[BCaResult, ...]
    paths: dict[str, Path]


# --------------------------------------------------------------------------- groups
@dataclass(frozen=True)
class _Groups:
    labels: tuple[Hashable, ...]
    values: tuple[np.ndarray, ...]
    n_dropped: tuple[int, ...]


def group_order(
    df: pd.DataFrame, group: str, order: Sequence[Hashable] | None = None
) -> tuple[Hashable, ...]:
    """The order of the groups of ``df[group]``.

    Parameters
    ----------
    df : pandas.DataFrame
    group : str
        Name of the grouping column.
    order : sequence, optional
        Explicit order. Rows of other groups are ignored by the functions of this
        module; listed groups without rows are empty groups.

    Returns
    -------
    tuple
        ``order`` if given; else the category order of an *ordered* categorical column
        (restricted to the categories that occur); else the order of first appearance.
        Missing group labels are never a group.
    """
    _require_column(df, group, "group")
    if order is not None:
        order = tuple(order)
        if len(set(order)) != len(order):
            raise ValueError(f"order must not repeat a group, got {order!r}")
        return order
    col = df[group]
    present = pd.unique(col.dropna())
    if isinstance(col.dtype, pd.CategoricalDtype) and col.dtype.ordered:
        seen = set(present)
        return tuple(c for c in col.dtype.categories if c in seen)
    return tuple(present)


def group_rng(seed: int, k: int, replicate: int | None = None) -> np.random.Generator:
    """Generator of group ``k``: ``seeds.rng(seed, "bootstrap", k)``, i.e.
    ``default_rng(SeedSequence(seed, spawn_key=(6, k)))``.

    Each group's bootstrap stream depends only on the root ``seed`` and the group's
    index ``k`` in the group order, never on the other groups' data; the bootstrap
    namespace (:mod:`shcsnake.seeds`) keeps it apart from the channel and run streams.
    ``replicate`` r = 1, 2, … gives the independent streams ``spawn_key=(6, k, r)`` of
    the Monte-Carlo error (:func:`bca_mc_error`); the reported interval always uses
    ``(6, k)``.
    """
    ids = (k,) if replicate is None else (k, replicate)
    return seeds.rng(seed, "bootstrap", *ids)


def _require_column(df: pd.DataFrame, name: str, what: str) -> None:
    if not isinstance(df, pd.DataFrame):
        raise TypeError(f"df must be a pandas DataFrame, got {type(df).__name__}")
    if name not in df.columns:
        raise ValueError(
            f"{what} column {name!r} not in the data (columns: {', '.join(map(str, df.columns))})"
        )


def _split_groups(
    df: pd.DataFrame, value: str, group: str, order: Sequence[Hashable] | None
) -> _Groups:
    """Finite values of each group in ``group_order``; non-finite values dropped."""
    _require_column(df, value, "value")
    labels = group_order(df, group, order)
    col = df[value]
    if not pd.api.types.is_numeric_dtype(col) or pd.api.types.is_bool_dtype(col):
        raise ValueError(
            f"value column {value!r} must be numeric, got dtype {col.dtype}"
        )
    x = col.to_numpy(dtype=float, na_value=np.nan)
    g = df[group].to_numpy(dtype=object)
    values, dropped = [], []
    for label in labels:
        xi = x[g == label]
        finite = np.isfinite(xi)
        values.append(xi[finite])
        dropped.append(int(xi.size - finite.sum()))
    return _Groups(labels, tuple(values), tuple(dropped))


def _constant(x: np.ndarray) -> bool:
    return x.size > 0 and bool(np.all(x == x[0]))


# --------------------------------------------------------------------------- Kruskal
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

    gr = _split_groups(df, value, group, order)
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
    elif _constant(np.concatenate(tested)):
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


# --------------------------------------------------------------------------- Dunn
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
    gr = _split_groups(df, value, group, order)
    present = [i for i, v in enumerate(gr.values) if v.size]
    m = len(present) * (len(present) - 1) // 2
    pooled = np.concatenate(gr.values) if gr.values else np.empty(0)
    mean_rank, ties, variance = _rank_summary(gr, pooled)

    reason = ""
    if len(present) < 2:
        reason = f"need at least 2 groups with values, got {len(present)}"
    elif _constant(pooled) or variance <= 0.0:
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


def _rank_summary(gr: _Groups, pooled: np.ndarray) -> tuple[list[float], float, float]:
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


def _posthoc_dunn(gr: _Groups, pooled: np.ndarray) -> tuple[pd.DataFrame, pd.DataFrame]:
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
    gr: _Groups,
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


# --------------------------------------------------------------------------- bootstrap
def _degenerate_reason(x: np.ndarray) -> str:
    if x.size == 0:
        return "no finite values"
    if x.size == 1:
        return "only one value"
    if _constant(x):
        return "constant data (all values equal)"
    return ""


def _finite(x: ArrayLike, name: str = "x") -> tuple[np.ndarray, int]:
    a = np.asarray(x, dtype=float)
    if a.ndim != 1:
        raise ValueError(f"{name} must be 1-D, got shape {a.shape}")
    keep = np.isfinite(a)
    return a[keep], int(a.size - keep.sum())


def _check_confidence(confidence: float) -> float:
    if not 0.0 < confidence < 1.0:
        raise ValueError(f"confidence must be in (0, 1), got {confidence!r}")
    return float(confidence)


def _check_n_resamples(n_resamples: int) -> int:
    if (
        isinstance(n_resamples, bool)
        or int(n_resamples) != n_resamples
        or n_resamples < 1
    ):
        raise ValueError(f"n_resamples must be a positive integer, got {n_resamples!r}")
    return int(n_resamples)


def bca_interval(
    x: ArrayLike,
    *,
    rng: np.random.Generator,
    n_resamples: int = 10_000,
    confidence: float = 0.95,
    group: Hashable = None,
) -> BCaResult:
    """BCa bootstrap interval of the mean of ``x`` (paper §3.3, Figure 10C-D, Table 5).

    Calls ``scipy.stats.bootstrap((x,), np.mean, method="BCa", n_resamples=...,
    random_state=rng)``.

    Parameters
    ----------
    x : array_like(float, ndim=1)
        Values; NaN and infinite values are dropped and counted.
    rng : numpy.random.Generator
        Seeded generator (see :func:`group_rng`).
    n_resamples : int, optional
        Bootstrap resamples B (paper: 10 000).
    confidence : float, optional
        Two-sided confidence level (default 0.95).
    group : hashable, optional
        Label copied into the result.

    Returns
    -------
    BCaResult
        ``lower`` and ``upper`` are NaN, with a ``reason``, for fewer than two values,
        constant data or a degenerate bootstrap distribution; ``mean`` is NaN only
        without values.
    """
    from scipy import stats

    n_resamples = _check_n_resamples(n_resamples)
    confidence = _check_confidence(confidence)
    x, n_dropped = _finite(x)
    mean = float(x.mean()) if x.size else math.nan
    lower = upper = math.nan
    reason = _degenerate_reason(x)
    if not reason:
        try:
            with warnings.catch_warnings(), np.errstate(all="ignore"):
                warnings.simplefilter("ignore")
                res = stats.bootstrap(
                    (x,),
                    np.mean,
                    method="percentile",
                    n_resamples=n_resamples,
                    confidence_level=confidence,
                    random_state=rng,
                )
                lower, upper = _scipy_bca(x, res.bootstrap_distribution, confidence)
            if not (math.isfinite(lower) and math.isfinite(upper)):
                lower = upper = math.nan
                reason = "BCa interval undefined (degenerate bootstrap distribution)"
        except ValueError as exc:  # defensive: scipy input validation
            reason = f"bootstrap failed: {exc}"
    return BCaResult(
        group=group,
        n=int(x.size),
        n_dropped=n_dropped,
        mean=mean,
        lower=lower,
        upper=upper,
        reason=reason,
    )


def _scipy_bca(
    x: np.ndarray, theta_b: np.ndarray, confidence: float
) -> tuple[float, float]:
    """The interval ``scipy.stats.bootstrap((x,), np.mean, method="BCa")`` returns for
    the bootstrap distribution ``theta_b`` it drew: scipy's ``_bca_interval`` and
    quantiles, its operations in its order (Efron & Tibshirani 1993, §14.3), except
    that the jackknife's Σ U³ takes :func:`shcsnake._libm.power` (libm's ``pow``) where
    scipy takes NumPy's CPU-dispatched ``U**3``. Same resamples, same bytes on every
    host; scipy's own bytes wherever NumPy takes its baseline loops (tested).
    """
    from scipy import special, stats

    from shcsnake import _libm

    alpha = (1 - confidence) / 2
    theta_hat = np.mean(x, axis=-1)
    below = np.count_nonzero(theta_b < theta_hat) + np.count_nonzero(
        theta_b <= theta_hat
    )
    z0 = special.ndtri(np.float64(below) / (2 * theta_b.size))
    n = x.size
    keep = ~np.eye(n, dtype=bool)  # row i leaves observation i out
    theta_i = np.mean(np.broadcast_to(x, (n, n))[keep].reshape(n, n - 1), axis=-1)
    u = (float(n) - 1) * (np.mean(theta_i, axis=-1, keepdims=True) - theta_i)
    num = np.sum(_libm.power(u, 3.0), axis=-1) / float(n * n * n)  # exact, as n**3
    den = np.sum(u**2, axis=-1) / float(n) ** 2
    a_hat = 1 / 6 * num / _libm.power(den, 1.5)
    z_alpha = float(special.ndtri(alpha))
    bounds = []
    for z in (z_alpha, -z_alpha):
        num_z = z0 + z
        bounds.append(special.ndtr(z0 + num_z / (1 - a_hat * num_z)))
    ci = stats.quantile(theta_b, np.stack(bounds, axis=-1), axis=-1)
    return float(ci[0]), float(ci[1])


def bca_by_group(
    df: pd.DataFrame,
    value: str,
    group: str,
    *,
    seed: int,
    n_resamples: int = 10_000,
    confidence: float = 0.95,
    order: Sequence[Hashable] | None = None,
    mc_replicates: int = 0,
) -> tuple[BCaResult, ...]:
    """:func:`bca_interval` of every group, group ``k`` drawing from ``group_rng(seed, k)``.

    Parameters
    ----------
    df, value, group, order
        As in :func:`kruskal_wallis`.
    seed : int
        Root seed.
    n_resamples, confidence
        As in :func:`bca_interval`.
    mc_replicates : int, optional
        Bootstrap seeds of the Monte-Carlo error of the bounds (:func:`bca_mc_error`);
        0 or 1: not computed (NaN).

    Returns
    -------
    tuple of BCaResult
        In group order; ``n_dropped`` counts the group's non-finite values.
    """
    gr = _split_groups(df, value, group, order)
    out = []
    for k, (label, x, dropped) in enumerate(
        zip(gr.labels, gr.values, gr.n_dropped, strict=True)
    ):
        kw = {"n_resamples": n_resamples, "confidence": confidence}
        r = bca_interval(x, rng=group_rng(seed, k), group=label, **kw)
        se = bca_mc_error(x, seed=seed, k=k, replicates=mc_replicates, **kw)
        out.append(
            dataclasses.replace(
                r,
                n_dropped=dropped,
                lower_mcse=se.lower,
                upper_mcse=se.upper,
                mc_replicates=mc_replicates,
            )
        )
    return tuple(out)


def bca_mc_error(
    x: ArrayLike,
    *,
    seed: int,
    k: int,
    replicates: int,
    n_resamples: int = 10_000,
    confidence: float = 0.95,
) -> Interval:
    """Monte-Carlo standard error of each BCa bound of group ``k``'s mean.

    The interval of ``x`` is recomputed with ``replicates`` independent bootstrap
    streams, ``group_rng(seed, k, r)`` for r = 1 … R, each with ``n_resamples``
    resamples; the standard deviation (ddof = 1) of the R lower and of the R upper
    bounds is the Monte-Carlo error of one bound computed with that many resamples —
    such as the reported one, from ``group_rng(seed, k)``.

    Returns
    -------
    Interval
        ``(lower, upper)`` standard errors; NaN for fewer than 2 replicates or a
        degenerate sample.

    Examples
    --------
    >>> x = np.random.default_rng(1).lognormal(0.0, 1.0, 40)
    >>> se = bca_mc_error(x, seed=7, k=0, replicates=5, n_resamples=2000)
    >>> bool(0 < se.lower < 0.1 and 0 < se.upper < 0.2)
    True
    """
    if replicates < 2:
        return Interval(math.nan, math.nan)
    bounds = []
    for r in range(1, replicates + 1):
        rep = bca_interval(
            x, rng=group_rng(seed, k, r), n_resamples=n_resamples, confidence=confidence
        )
        bounds.append((rep.lower, rep.upper))
    bounds = np.array(bounds)
    if not np.all(np.isfinite(bounds)):
        return Interval(math.nan, math.nan)
    lo, hi = bounds.std(axis=0, ddof=1)
    return Interval(float(lo), float(hi))


def percentile_from_distribution(
    theta_b: ArrayLike, confidence: float = 0.95
) -> Interval:
    """Percentile interval from a bootstrap distribution ``theta_b`` (Efron & Tibshirani 1993, §13.3).

    The ``(1 -/+ confidence) / 2`` quantiles of ``theta_b`` (linear interpolation, as
    ``scipy.stats.bootstrap``).
    """
    confidence = _check_confidence(confidence)
    tb = np.asarray(theta_b, dtype=float)
    if tb.size == 0 or not np.all(np.isfinite(tb)):
        return Interval(math.nan, math.nan)
    alpha = (1.0 - confidence) / 2.0
    lo, hi = np.quantile(tb, [alpha, 1.0 - alpha])
    return Interval(float(lo), float(hi))


def _acceleration(x: np.ndarray) -> float:
    """Jackknife acceleration ``a = sum(d**3) / (6 sum(d**2)**1.5)`` of the mean."""
    from shcsnake import _libm

    jack = (x.sum() - x) / (x.size - 1)  # leave-one-out means
    d = jack.mean() - jack
    den = 6.0 * float(np.sum(d**2)) ** 1.5
    return float(np.sum(_libm.power(d, 3.0))) / den if den > 0 else math.nan


def bca_from_distribution(
    x: ArrayLike, theta_b: ArrayLike, confidence: float = 0.95
) -> Interval:
    """BCa interval of the mean of ``x`` from a given bootstrap distribution.

    Efron & Tibshirani (1993), §14.3, Eqs. (14.9)--(14.15), as in
    ``scipy.stats.bootstrap``:

    * ``z0 = Phi^-1(p0)``, ``p0`` the fraction of ``theta_b`` below ``mean(x)``, ties
      counting one half;
    * ``a = sum(d**3) / (6 sum(d**2)**1.5)``, ``d_i = mean(theta_(.)) - theta_(i)``
      over the jackknife (leave-one-out) means ``theta_(i)``;
    * ``alpha_1,2 = Phi(z0 + (z0 + z) / (1 - a (z0 + z)))`` with ``z = -/+
      Phi^-1((1 + confidence) / 2)``; the interval is the ``alpha_1``, ``alpha_2``
      quantiles of ``theta_b`` (linear interpolation).

    Parameters
    ----------
    x : array_like(float, ndim=1)
        The sample (finite values).
    theta_b : array_like(float, ndim=1)
        Bootstrap means of ``x``.
    confidence : float, optional
        Two-sided confidence level.

    Returns
    -------
    Interval
        NaN bounds when the interval is undefined (fewer than 2 values, constant data,
        ``p0`` of 0 or 1).
    """
    confidence = _check_confidence(confidence)
    x = np.asarray(x, dtype=float)
    tb = np.asarray(theta_b, dtype=float)
    if x.ndim != 1 or tb.ndim != 1:
        raise ValueError(f"x and theta_b must be 1-D, got shapes {x.shape}, {tb.shape}")
    if _degenerate_reason(x) or tb.size == 0 or not np.all(np.isfinite(tb)):
        return Interval(math.nan, math.nan)
    theta_hat = x.mean()
    p0 = (np.count_nonzero(tb < theta_hat) + np.count_nonzero(tb <= theta_hat)) / (
        2.0 * tb.size
    )
    a = _acceleration(x)
    return _bca_quantiles(tb, p0, a, confidence)


def _bca_quantiles(tb: np.ndarray, p0: float, a: float, confidence: float) -> Interval:
    from scipy import special

    z0 = special.ndtri(p0)
    z = special.ndtri((1.0 - confidence) / 2.0)
    with np.errstate(all="ignore"):
        n1, n2 = z0 + z, z0 - z
        a1 = special.ndtr(z0 + n1 / (1.0 - a * n1))
        a2 = special.ndtr(z0 + n2 / (1.0 - a * n2))
    if not (np.isfinite(a1) and np.isfinite(a2)):
        return Interval(math.nan, math.nan)
    lo, hi = np.quantile(tb, [a1, a2])
    return Interval(float(lo), float(hi))


def bootstrap_convergence(
    x: ArrayLike,
    *,
    rng: np.random.Generator,
    n_resamples: int = 10_000,
    step: int = 100,
    confidence: float = 0.95,
) -> pd.DataFrame:
    """Percentile and BCa intervals on prefixes of one bootstrap distribution.

    Supplementary Figures S2--S3: one distribution of ``n_resamples`` bootstrap means
    is drawn (``scipy.stats.bootstrap`` with ``random_state=rng``, so with the same
    generator its last BCa row equals :func:`bca_interval`), then the intervals of its
    first ``step, 2 step, ...`` resamples are computed with
    :func:`percentile_from_distribution` and :func:`bca_from_distribution`.

    Parameters
    ----------
    x : array_like(float, ndim=1)
        Values; non-finite values are dropped.
    rng : numpy.random.Generator
        Seeded generator.
    n_resamples : int, optional
        Length B of the distribution; always the last prefix.
    step : int, optional
        Prefix increment.
    confidence : float, optional
        Two-sided confidence level.

    Returns
    -------
    pandas.DataFrame
        Tidy: columns ``n_resamples``, ``method`` (``"percentile"`` | ``"BCa"``),
        ``lower``, ``upper``, ``reason``; NaN bounds for degenerate data.
    """
    from scipy import stats

    n_resamples = _check_n_resamples(n_resamples)
    step = _check_n_resamples(step)
    confidence = _check_confidence(confidence)
    x, _ = _finite(x)
    sizes = np.arange(step, n_resamples + 1, step)
    if sizes.size == 0 or sizes[-1] != n_resamples:
        sizes = np.append(sizes, n_resamples)
    reason = _degenerate_reason(x)
    rows = []
    if reason:
        for b in sizes:
            for method in ("percentile", "BCa"):
                rows.append((int(b), method, math.nan, math.nan, reason))
        return pd.DataFrame(
            rows, columns=["n_resamples", "method", "lower", "upper", "reason"]
        )
    res = stats.bootstrap(
        (x,), np.mean, method="percentile", n_resamples=n_resamples, random_state=rng
    )
    tb = np.asarray(res.bootstrap_distribution, dtype=float)
    theta_hat = x.mean()
    below = np.cumsum(tb < theta_hat)
    at_or_below = np.cumsum(tb <= theta_hat)
    a = _acceleration(x)
    for b in sizes:
        prefix = tb[:b]
        p0 = (below[b - 1] + at_or_below[b - 1]) / (2.0 * b)
        pct = percentile_from_distribution(prefix, confidence)
        bca = _bca_quantiles(prefix, p0, a, confidence)
        rows.append((int(b), "percentile", pct.lower, pct.upper, ""))
        why = (
            "" if math.isfinite(bca.lower) else "BCa interval undefined for this prefix"
        )
        rows.append((int(b), "BCa", bca.lower, bca.upper, why))
    return pd.DataFrame(
        rows, columns=["n_resamples", "method", "lower", "upper", "reason"]
    )


# --------------------------------------------------------------------------- precision
def supported_decimals(error: float) -> int | None:
    """Decimal places a Monte-Carlo error supports: those of its first significant digit.

    The error is first rounded to one significant digit (0.0096 → 0.01); negative
    results round to tens, hundreds, …. ``None`` when the error is unknown (NaN) or
    zero.

    Examples
    --------
    >>> supported_decimals(0.072), supported_decimals(0.0096), supported_decimals(23.0)
    (2, 2, -1)
    """
    if not (math.isfinite(error) and error > 0):
        return None
    return -math.floor(math.log10(float(f"{error:.1g}")))


def round_to_error(value: float, error: float) -> float:
    """``value`` rounded to the decimals its error supports (unchanged if unknown).

    Examples
    --------
    >>> round_to_error(369.21, 23.0), round_to_error(1.5780, 0.085)
    (370.0, 1.58)
    """
    d = supported_decimals(error)
    if d is None or not math.isfinite(value):
        return value
    return float(round(value, d))


def format_with_error(value: float, error: float, fallback: str = ".4g") -> str:
    """``"value ± error"`` with as many digits as the error supports.

    Without a usable error, ``value`` in the ``fallback`` format; NaN reads ``—``.

    Examples
    --------
    >>> format_with_error(15.3351, 0.072), format_with_error(369.21, 23.0)
    ('15.34 ± 0.07', '370 ± 20')
    >>> format_with_error(0.41718, float("nan"))
    '0.4172'
    """
    if not math.isfinite(value):
        return "—"
    d = supported_decimals(error)
    if d is None:
        return f"{value:{fallback}}"
    e = float(f"{error:.1g}")
    if d <= 0:
        return f"{round(value, d):.0f} ± {e:.0f}"
    return f"{value:.{d}f} ± {e:.{d}f}"


def stable_from(
    n_resamples: ArrayLike, bound: ArrayLike, reported: float, error: float
) -> int | None:
    """Where a bound stabilises on the prefixes of its bootstrap distribution (S2–S3).

    The smallest prefix length B from which on every prefix bound lies within the
    reported bound's Monte-Carlo error, ``|bound(B') − reported| ≤ error`` for all
    B' ≥ B: adding resamples beyond it moves the bound by less than the bound's own
    seed-to-seed uncertainty. ``None`` when the error is unknown or no prefix
    qualifies (not even the last).

    Examples
    --------
    >>> stable_from([100, 200, 300, 400], [1.5, 1.2, 1.31, 1.29], 1.3, 0.05)
    300
    """
    b = np.asarray(bound, dtype=float)
    sizes = np.asarray(n_resamples)
    if not (math.isfinite(error) and math.isfinite(reported)) or b.size == 0:
        return None
    inside = np.abs(b - reported) <= error
    if not inside[-1]:
        return None
    outside = np.flatnonzero(~inside)
    first = 0 if outside.size == 0 else int(outside[-1]) + 1
    return int(sizes[first])


# --------------------------------------------------------------------------- power
def anova_power(
    nobs_total: float,
    effect_size: float = 0.25,
    alpha: float = 0.05,
    k_groups: int = 5,
) -> float:
    """Power of a one-way ANOVA with ``nobs_total`` observations (paper §2.3.3).

    ``statsmodels`` ``FTestAnovaPower().power``; Cohen's ``f = effect_size``.

    Examples
    --------
    >>> round(anova_power(305), 3)
    0.952
    """
    from statsmodels.stats.power import FTestAnovaPower

    return float(
        FTestAnovaPower().power(
            effect_size=effect_size, nobs=nobs_total, alpha=alpha, k_groups=k_groups
        )
    )


def anova_sample_size(
    effect_size: float = 0.25,
    alpha: float = 0.05,
    power: float = 0.95,
    k_groups: int = 5,
) -> PowerResult:
    """Sample size of a one-way ANOVA, the paper's G*Power calculation (§2.3.3).

    ``FTestAnovaPower().solve_power(effect_size, alpha=alpha, power=power,
    k_groups=k_groups)`` gives the total; the paper's n_channels,min is its per-group
    ceiling.

    Examples
    --------
    >>> r = anova_sample_size()
    >>> round(r.nobs_total, 1), r.n_per_group, round(r.achieved_power, 3)
    (301.9, 61, 0.952)
    """
    import warnings

    import statsmodels.tools.sm_exceptions  # noqa: F401  (sets its filters at import)
    from statsmodels.stats.power import FTestAnovaPower

    with warnings.catch_warnings():  # a failed root search is reported below
        warnings.simplefilter("ignore")
        nobs = float(
            FTestAnovaPower().solve_power(
                effect_size=effect_size,
                nobs=None,
                alpha=alpha,
                power=power,
                k_groups=k_groups,
            )
        )
    if not math.isfinite(nobs):  # statsmodels' root finder gave up
        raise ValueError(
            f"the power analysis has no finite sample size for effect size "
            f"{effect_size:g}, alpha {alpha:g} and power {power:g}"
        )
    per_group = math.ceil(nobs / k_groups)
    return PowerResult(
        effect_size=float(effect_size),
        alpha=float(alpha),
        power=float(power),
        k_groups=int(k_groups),
        nobs_total=nobs,
        n_per_group=per_group,
        achieved_power=anova_power(per_group * k_groups, effect_size, alpha, k_groups),
    )


#: Columns of ``power.csv`` (:func:`write_power`).
POWER_COLUMNS = (
    "effect_size",
    "alpha",
    "power",
    "k_groups",
    "nobs_total",
    "n_per_group",
    "achieved_power",
    "n_channels",
    "power_at_n_channels",
)


def power_analysis(cfg: dict) -> dict[str, float | int]:
    """The a priori sample size of §2.3.3 from the config, beside the design's.

    Cohen's ``f = stats.power_effect_size``, ``alpha = stats.power_alpha``, target
    power ``stats.power_target``, one group per controller of ``uneven.controllers``
    (:func:`anova_sample_size`); plus the power that ``uneven.n_channels`` channels
    per group actually give (:func:`anova_power`).

    Returns
    -------
    dict
        The keys of :data:`POWER_COLUMNS`.

    Examples
    --------
    >>> from shcsnake.config import load_config
    >>> r = power_analysis(load_config())
    >>> r["n_per_group"], round(r["achieved_power"], 3), r["n_channels"]
    (61, 0.952, 65)
    """
    st = cfg["stats"]
    k = len(cfg["uneven"]["controllers"])
    res = anova_sample_size(
        effect_size=st["power_effect_size"],
        alpha=st["power_alpha"],
        power=st["power_target"],
        k_groups=k,
    )
    n_channels = int(cfg["uneven"]["n_channels"])
    return asdict(res) | {
        "n_channels": n_channels,
        "power_at_n_channels": anova_power(
            n_channels * k, res.effect_size, res.alpha, k
        ),
    }


def write_power(result: dict[str, float | int], path: str | os.PathLike[str]) -> Path:
    """Write :func:`power_analysis`'s result as a one-row CSV, atomically."""
    path = Path(path)  # its directory is made by the atomic write (and not left)
    _write_csv_atomic(pd.DataFrame([result], columns=list(POWER_COLUMNS)), path)
    return path


# --------------------------------------------------------------------------- files
def _write_csv_atomic(frame: pd.DataFrame, path: Path) -> None:
    """Write ``frame`` to ``path`` via a temporary file in the same directory."""
    write_text_atomic(path, frame.to_csv(index=False, lineterminator="\n"))


def _kruskal_row(kw: KruskalResult) -> dict:
    """The row of ``kruskal.csv``."""
    return {
        "H": kw.H,
        "p": kw.p,
        "df": kw.df,
        "n_total": kw.n_total,
        "n_groups": len(kw.groups),
        "n_dropped": sum(kw.n_dropped),
        "reason": kw.reason,
    }


def run_stats(
    df: pd.DataFrame,
    value: str,
    group: str,
    out_dir: str | os.PathLike[str],
    seed: int,
    n_resamples: int,
    confidence: float = 0.95,
    alpha: float = 0.05,
    order: Sequence[Hashable] | None = None,
    mc_replicates: int = MC_REPLICATES,
) -> StatsResult:
    """Kruskal--Wallis, Dunn--Šidák and BCa intervals of one metric, written as CSV.

    Paper §3.3 and Table 5; SPEC §7, §9. Writes, each atomically:

    * ``out_dir/kruskal.csv``: one row, ``H, p, df, n_total, n_groups, n_dropped,
      reason``;
    * ``out_dir/dunn.csv``: one row per pair, the columns of :class:`DunnResult`;
    * ``out_dir/bca.csv``: one row per group, :data:`BCA_COLUMNS` (``group, n,
      n_dropped, mean, lower, upper``, the Monte-Carlo errors ``lower_mcse,
      upper_mcse`` over ``mc_replicates`` bootstrap seeds, ``reason``).

    Parameters
    ----------
    df : pandas.DataFrame
        Run rows, already filtered (e.g. uneven channels with status ``ok``).
    value, group, order
        As in :func:`kruskal_wallis`.
    out_dir : path
        Output directory, created if needed.
    seed : int
        Root seed; group ``k`` bootstraps with :func:`group_rng` ``(seed, k)``.
    n_resamples : int
        Bootstrap resamples.
    confidence : float, optional
        Level of the BCa intervals.
    alpha : float, optional
        Family-wise level of the Dunn intervals.
    mc_replicates : int, optional
        Bootstrap seeds of the Monte-Carlo error of each BCa bound
        (:func:`bca_mc_error`; default :data:`MC_REPLICATES`; 0: not computed, NaN).

    Returns
    -------
    StatsResult
    """
    res = compute_stats(
        df, value, group, seed=seed, n_resamples=n_resamples, confidence=confidence,
        alpha=alpha, order=order, mc_replicates=mc_replicates,
    )  # fmt: skip
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = {name: out / f"{name}.csv" for name in STATS_TABLES}
    for name, frame in stats_frames(res).items():
        _write_csv_atomic(frame, paths[name])
    return StatsResult(kruskal=res.kruskal, dunn=res.dunn, bca=res.bca, paths=paths)


#: The tables of one metric's statistics (``stats/<metric>/<name>.csv``).
STATS_TABLES = ("kruskal", "dunn", "bca")


def compute_stats(
    df: pd.DataFrame,
    value: str,
    group: str,
    *,
    seed: int,
    n_resamples: int,
    confidence: float = 0.95,
    alpha: float = 0.05,
    order: Sequence[Hashable] | None = None,
    mc_replicates: int = MC_REPLICATES,
) -> StatsResult:
    """:func:`run_stats` without writing: the results (``paths`` empty)."""
    order = group_order(df, group, order)
    kw = kruskal_wallis(df, value, group, order)
    dunn = dunn_sidak(df, value, group, order, alpha=alpha)
    bca = bca_by_group(
        df,
        value,
        group,
        seed=seed,
        n_resamples=n_resamples,
        confidence=confidence,
        order=order,
        mc_replicates=mc_replicates,
    )
    return StatsResult(kruskal=kw, dunn=dunn, bca=bca, paths={})


def stats_frames(res: StatsResult) -> dict[str, pd.DataFrame]:
    """The tables of ``kruskal.csv``, ``dunn.csv`` and ``bca.csv`` (:data:`STATS_TABLES`)."""
    return {
        "kruskal": pd.DataFrame([_kruskal_row(res.kruskal)]),
        "dunn": res.dunn.table,
        "bca": pd.DataFrame([asdict(r) for r in res.bca], columns=list(BCA_COLUMNS)),
    }
