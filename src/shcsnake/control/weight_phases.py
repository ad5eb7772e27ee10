"""Weight amplitudes and phases of an SHC weight matrix w (SPEC §5, Eqs. (24)–(27)).

What Figures 6B, 6E and 7 and the scorecard's weight claims read from a weight matrix
w (joints × K, Eq. (14); :func:`shcsnake.control.shc.weight_matrix` of λ): the
amplitude of each joint's weights, the phase of their distribution over the
counter-clockwise kernels by the centroid method, and the phase offsets between
neighbouring joints. See ``docs/learning.md`` for the sign convention.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
import pandas as pd

from shcsnake.metrics import wrap_deg

__all__ = [
    "weight_amplitude",
    "weight_analysis",
    "weight_phase_deg",
    "weight_phase_offsets_deg",
]


def _validate_w(w: Any) -> np.ndarray:
    arr = np.asarray(w, dtype=np.float64)
    if arr.ndim != 2 or arr.shape[1] < 2 or arr.shape[1] % 2:
        raise ValueError(
            "w must be a joints-by-K weight matrix with K even (e.g. 5-by-18), "
            f"got shape {arr.shape}"
        )
    return arr


def weight_amplitude(w: Any) -> np.ndarray:
    """Weight amplitude of each joint: the maximum of row j of w (SPEC §5, Fig. 7).

    Parameters
    ----------
    w : array_like(float, ndim=2)
        Weight matrix, joints-by-K (5-by-18, Eq. (14)).

    Returns
    -------
    ndarray (joints,)

    >>> weight_amplitude([[0, 3, 7, 7, 3, 0], [1, -5, 0, 0, 0, 0]])
    array([7., 1.])
    """
    return _validate_w(w).max(axis=1)


def weight_phase_deg(w: Any) -> np.ndarray:
    """Phase of each joint's weight distribution by the centroid method, Eqs. (24)–(27).

    Over the first K/2 (counter-clockwise) kernels, δ_k = 360(k − 1)/(K/2) (k = 1 …
    K/2), x = Σ w cos δ_k / Σ w, y = Σ w sin δ_k / Σ w and δ^w = atan2(y, x), in
    degrees, wrapped to (−180, 180]. A row whose first K/2 weights sum to zero (or
    whose centroid is at the origin) gives NaN.

    Convention: the kernels fire in *descending* index order (SPEC §3), so a larger
    kernel index fires earlier and a larger δ^w means an earlier peak: the phase
    leads, as in sin(ω t + δ). With the lateral-undulation weights row i is centred
    on kernel ≈ i + 0.5, so δ^w_i = 40(i − 0.5)° and joint i+1 leads joint i by +40°.

    Parameters
    ----------
    w : array_like(float, ndim=2)
        Weight matrix, joints-by-K, K even (5-by-18).

    Returns
    -------
    ndarray (joints,), degrees

    >>> w = np.zeros((1, 18)); w[0, 2] = 1.0     # kernel k = 3
    >>> weight_phase_deg(w)
    array([80.])
    """
    from shcsnake import _libm  # NumPy's cos, sin, arctan2 are CPU-dispatched

    arr = _validate_w(w)
    half = arr.shape[1] // 2
    ws = arr[:, :half]
    delta = np.deg2rad(360.0 * np.arange(half) / half)  # Eq. (24), k − 1 = 0 … K/2 − 1
    total = ws.sum(axis=1)
    re = (ws * _libm.cos(delta)).sum(axis=1)
    im = (ws * _libm.sin(delta)).sum(axis=1)
    # a zero sum or a centroid at the origin has no phase
    bad = (total == 0.0) | (np.hypot(re, im) <= 1e-12 * np.abs(ws).sum(axis=1))
    with np.errstate(divide="ignore", invalid="ignore"):
        x = re / np.where(bad, 1.0, total)  # Eq. (25)
        y = im / np.where(bad, 1.0, total)  # Eq. (26)
    phase = np.rad2deg(_libm.arctan2(y, x))  # Eq. (27), with atan2
    # round away floating-point dust (e.g. -179.99999999999997 for a 180° centroid)
    phase = wrap_deg(np.round(phase, 9) + 0.0)
    return np.where(bad, np.nan, phase)


def weight_phase_offsets_deg(w: Any) -> np.ndarray:
    """Weight phase offsets Δδ^w_j = δ^w_j − δ^w_{j−1}, j = 2 … joints, in (−180, 180].

    Positive means joint j leads joint j − 1 (see :func:`weight_phase_deg`); the
    lateral-undulation weights give +40° for every pair (Fig. 6E: "peak weights are
    consistently 40° apart").

    Returns
    -------
    ndarray (joints − 1,), degrees
    """
    return wrap_deg(np.diff(weight_phase_deg(w)))


def weight_analysis(weight_sets: Mapping[str, Any]) -> pd.DataFrame:
    """Tidy weight amplitudes and phases for Figures 6E and 7.

    Parameters
    ----------
    weight_sets : dict[str, array_like (joints, K)]
        Named weight matrices w (not λ), e.g. ``{"shc_lu": weight_matrix(lam)}``.

    Returns
    -------
    DataFrame
        One row per (weights, joint): ``weights`` (name, categorical in the dict's
        order), ``joint`` (1 = tail), ``amplitude``, ``phase`` (deg) and
        ``phase_offset`` (deg, δ_j − δ_{j−1}; NaN for joint 1).
    """
    frames = []
    for name, w in weight_sets.items():
        amp = weight_amplitude(w)
        phase = weight_phase_deg(w)
        offs = np.concatenate([[np.nan], weight_phase_offsets_deg(w)])
        frames.append(
            pd.DataFrame(
                {
                    "weights": name,
                    "joint": np.arange(1, amp.size + 1, dtype=np.int64),
                    "amplitude": amp,
                    "phase": phase,
                    "phase_offset": offs,
                }
            )
        )
    cols = ["weights", "joint", "amplitude", "phase", "phase_offset"]
    df = pd.concat(frames, ignore_index=True) if frames else pd.DataFrame(columns=cols)
    df["weights"] = pd.Categorical(df["weights"], categories=list(weight_sets))
    return df[cols]
