"""How many digits a Monte-Carlo error supports (Table 5; Supplementary Figures
S2--S3).

* :func:`supported_decimals`, :func:`round_to_error`, :func:`format_with_error` -- a
  bound printed with no more digits than its Monte-Carlo error
  (:func:`shcsnake.stats.bca_mc_error`) supports.
* :func:`stable_from` -- where a bound stabilises on the prefixes of its bootstrap
  distribution.

Light: the tables and the scorecard import these (NumPy only).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

__all__ = ["format_with_error", "round_to_error", "stable_from", "supported_decimals"]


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
