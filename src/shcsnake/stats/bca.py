"""Bias-corrected and accelerated (BCa) bootstrap intervals of a mean (paper §3.3,
Figure 10C-D, Table 5, Supplementary Figures S2--S3).

* :func:`bca_interval`, :func:`bca_by_group` -- the interval of the mean
  (``scipy.stats.bootstrap(method="BCa")``, host independent: :func:`_scipy_bca`).
* :func:`bca_mc_error` -- the Monte-Carlo error of each bound over independent
  bootstrap seeds.
* :func:`bootstrap_convergence` -- percentile and BCa intervals on prefixes of one
  bootstrap distribution, using :func:`bca_from_distribution` and
  :func:`percentile_from_distribution`.
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from collections.abc import Hashable, Sequence
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike

from shcsnake.stats.groups import group_rng, is_constant, split_groups

__all__ = [
    "BCA_COLUMNS",
    "MC_REPLICATES",
    "BCaResult",
    "Interval",
    "bca_by_group",
    "bca_from_distribution",
    "bca_interval",
    "bca_mc_error",
    "bootstrap_convergence",
    "percentile_from_distribution",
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


def _degenerate_reason(x: np.ndarray) -> str:
    if x.size == 0:
        return "no finite values"
    if x.size == 1:
        return "only one value"
    if is_constant(x):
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
    gr = split_groups(df, value, group, order)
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
