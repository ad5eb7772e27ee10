"""Progress category of one uneven-channel run (paper §2.3.3, Table 5; SPEC §5).

Definitions, for samples ``(t_i, x_i)`` of the centre of mass ``X_CM(t)``:

* The *window* starting at sample ``i`` is ``[t_i, t_j(i)]`` with ``j(i)`` the first
  sample such that ``t_j >= t_i + stall_time`` -- the shortest sampled window that lasts
  at least ``stall_time``. It does not exist when the run ends earlier.
* The *forward progress* over that window is ``P_i = max(x_i, ..., x_j(i)) - x_i >= 0``:
  the furthest the robot gets beyond where the window starts. Moving backwards is no
  progress. Because ``P`` can only grow with the window, "some window of duration
  ``>= stall_time`` has progress ``< stall_distance``" is the same as ``P_i <
  stall_distance`` for some ``i``.
* A *stall* starts at ``i`` when ``P_i < stall_distance`` (SPEC §5: "progress < 0.1 m over
  >= 7.2 s"). Both boundaries follow the SPEC wording: a window of exactly ``stall_time``
  counts (inclusive), and progress of exactly ``stall_distance`` is *not* a stall
  (exclusive). Comparisons use a tolerance of ``1e-9`` (s or m) so that sampled times
  and positions that are equal on paper stay equal after float round-off.
* Progress *resumes* after a stall at ``i`` when the robot later gets ``stall_distance``
  beyond the stall position, ``max(x_k, k > i) >= x_i + stall_distance``.

The category is ``"ceased"`` if some stall never resumes (equivalently, some suffix of
the run that lasts ``>= stall_time`` has progress ``< stall_distance``), else
``"intermittent"`` if a stall occurs, else ``"continual"``. A run shorter than
``stall_time`` is ``"continual"``.

The run table's side of it, used by Table 5, Figure 10, the statistics and the
scorecard alike: :data:`VALID_UNEVEN_QUERY` / :func:`valid_uneven_runs` select the runs
that count (uneven channels, not excluded; SPEC §5) and :func:`progress_percentages`
gives each controller's share of each category among them.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike, NDArray

from shcsnake import VALID_UNEVEN_QUERY  # re-exported: the runs that count (SPEC §5)

__all__ = [
    "PROGRESS_CATEGORIES",
    "VALID_UNEVEN_QUERY",
    "forward_progress",
    "progress_category",
    "progress_percentages",
    "valid_uneven_runs",
]

PROGRESS_CATEGORIES = ("continual", "intermittent", "ceased")

_TOL = 1e-9  # s and m: float round-off allowance at the boundaries


def _validate_trace(
    t: ArrayLike, x_cm: ArrayLike
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    t = np.ascontiguousarray(t, dtype=np.float64)
    x = np.ascontiguousarray(x_cm, dtype=np.float64)
    if t.ndim != 1 or x.ndim != 1 or t.shape != x.shape:
        raise ValueError(
            f"t and x_cm must be 1-D of equal length, got shapes {t.shape} and {x.shape}"
        )
    if t.size == 0:
        raise ValueError("t and x_cm must hold at least one sample, got 0")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(x))):
        raise ValueError("t and x_cm must be finite (no NaN or inf)")
    if t.size > 1 and not np.all(np.diff(t) > 0):
        raise ValueError("t must be strictly increasing")
    return t, x


def _check_positive(value: float, name: str) -> float:
    if not (np.isfinite(value) and value > 0):
        raise ValueError(f"{name} must be a positive number, got {value!r}")
    return float(value)


def _window_end(t: NDArray[np.float64], window: float) -> NDArray[np.intp]:
    """Index ``j(i)`` of the first sample with ``t_j >= t_i + window`` (``n`` if none)."""
    return np.searchsorted(t, t + (window - _TOL), side="left")


def _range_max(
    x: NDArray[np.float64], lo: NDArray[np.intp], hi: NDArray[np.intp]
) -> NDArray[np.float64]:
    """``max(x[lo:hi + 1])`` for each pair, by a sparse table (O(n log n)).

    ``table[k, i] = max(x[i : i + 2**k])``; a query of length ``L`` takes the maximum of
    two overlapping blocks of length ``2**floor(log2 L)``.
    """
    n = x.size
    levels = max(int(n).bit_length(), 1)
    table = np.full((levels, n), -np.inf)
    table[0] = x
    for k in range(1, levels):
        half = 1 << (k - 1)
        width = n - (1 << k) + 1
        table[k, :width] = np.maximum(
            table[k - 1, :width], table[k - 1, half : half + width]
        )
    length = hi - lo + 1
    k = np.frexp(length.astype(np.float64))[1] - 1  # floor(log2(length)), exact
    return np.maximum(table[k, lo], table[k, hi - (1 << k) + 1])


def forward_progress(
    t: ArrayLike, x_cm: ArrayLike, window: float
) -> NDArray[np.float64]:
    """Forward progress over the window starting at each sample (SPEC §5).

    Parameters
    ----------
    t : array_like(float, ndim=1)
        Sample times, strictly increasing (s).
    x_cm : array_like(float, ndim=1)
        Centre-of-mass position along the channel, X_CM (m).
    window : float
        Minimum window duration (s).

    Returns
    -------
    progress : (n,) float, m
        ``max(x[i..j(i)]) - x[i]`` with ``j(i)`` the first sample at least ``window``
        after ``t[i]`` (tolerance 1e-9 s); NaN where the run ends before that.

    Examples
    --------
    >>> forward_progress([0, 1, 2, 3], [0.0, 0.5, 0.2, 0.3], window=1.0)
    array([0.5, 0. , 0.1, nan])
    """
    t, x = _validate_trace(t, x_cm)
    window = _check_positive(window, "window")
    j = _window_end(t, window)
    out = np.full(t.size, np.nan)
    ok = j < t.size
    if np.any(ok):
        lo = np.flatnonzero(ok)
        out[ok] = _range_max(x, lo, j[ok]) - x[ok]
    return out


def progress_category(
    t: ArrayLike,
    x_cm: ArrayLike,
    stall_distance: float = 0.1,
    stall_time: float = 7.2,
) -> str:
    """Progress category of one run: ``"continual"``, ``"intermittent"`` or ``"ceased"``.

    Paper §2.3.3 ("progress has ceased if the robot does not move forward by more than
    0.1 m for at least 7.2 s"), SPEC §5 and the module docstring for the exact
    definition: a stall is a window of duration ``>= stall_time`` with forward progress
    ``< stall_distance``; ``"ceased"`` if a stall never resumes, ``"intermittent"`` if
    every stall resumes, ``"continual"`` without a stall.

    Parameters
    ----------
    t : array_like(float, ndim=1)
        Sample times, strictly increasing (s); for uneven channels from ``t_start`` on.
    x_cm : array_like(float, ndim=1)
        X_CM at those times (m).
    stall_distance : float, optional
        Progress below this is a stall (m; config ``uneven.stall_distance``).
    stall_time : float, optional
        Minimum stall duration (s; config ``uneven.stall_time``, two gait cycles).

    Returns
    -------
    str
        One of :data:`PROGRESS_CATEGORIES`.

    Notes
    -----
    Vectorised: one ``searchsorted`` and a sparse-table range maximum, O(n log n); a
    6000-sample run takes well under a millisecond.

    Examples
    --------
    >>> t = np.arange(0, 30, 0.1)
    >>> progress_category(t, 0.05 * t)
    'continual'
    >>> progress_category(t, np.minimum(0.05 * t, 0.5))
    'ceased'
    """
    t, x = _validate_trace(t, x_cm)
    d = _check_positive(stall_distance, "stall_distance")
    stall_time = _check_positive(stall_time, "stall_time")
    progress = forward_progress(t, x, stall_time)
    with np.errstate(invalid="ignore"):
        stalled = progress < d - _TOL  # NaN (no full window) is never a stall
    if not np.any(stalled):
        return "continual"
    suffix_max = np.maximum.accumulate(x[::-1])[::-1]
    never_resumes = stalled & (suffix_max - x < d - _TOL)
    return "ceased" if np.any(never_resumes) else "intermittent"


# ------------------------------------------------------------------ the run table


def valid_uneven_runs(runs: pd.DataFrame) -> pd.DataFrame:
    """The rows of :data:`VALID_UNEVEN_QUERY`: uneven-channel runs with status ``ok``.

    A missing ``experiment`` or ``status`` column selects nothing by it (rows that are
    all uneven runs, or that carry no exclusion, are kept as they are).

    Examples
    --------
    >>> runs = pd.DataFrame({"experiment": ["uneven", "uneven", "straight"],
    ...                      "status": ["ok", "excluded", "ok"]})
    >>> valid_uneven_runs(runs).index.tolist()
    [0]
    """
    keep = pd.Series(True, index=runs.index)
    if "experiment" in runs.columns:
        keep &= runs["experiment"].astype(str) == "uneven"
    if "status" in runs.columns:
        keep &= runs["status"].astype(str) == "ok"
    return runs[keep]


def progress_percentages(
    runs: pd.DataFrame, controllers: Sequence[str] | None = None
) -> pd.DataFrame:
    """Share of each progress category among each controller's valid uneven runs (%).

    Parameters
    ----------
    runs : DataFrame
        Run rows with ``controller`` and ``progress`` (filtered by
        :func:`valid_uneven_runs` here).
    controllers : sequence of str, optional
        Rows of the result, in this order (default: the controllers of the valid runs,
        in order of appearance). A controller without valid runs has ``n = 0`` and NaN
        percentages.

    Returns
    -------
    DataFrame
        Index ``controller``; columns :data:`PROGRESS_CATEGORIES` (percent of ``n``)
        and ``n`` (valid runs).

    Examples
    --------
    >>> runs = pd.DataFrame({"experiment": "uneven", "status": "ok",
    ...                      "controller": ["a", "a", "a", "a", "b"],
    ...                      "progress": ["continual", "ceased", "ceased", "ceased",
    ...                                   "intermittent"]})
    >>> progress_percentages(runs).to_dict("index")["a"]
    {'continual': 25.0, 'intermittent': 0.0, 'ceased': 75.0, 'n': 4}
    """
    valid = valid_uneven_runs(runs)
    ctrl = valid["controller"].astype(str)
    progress = valid["progress"].astype(str)
    if controllers is None:
        controllers = [str(c) for c in pd.unique(ctrl)]
    rows = {}
    for c in controllers:
        p = progress[ctrl == c]
        n = int(p.size)
        rows[c] = {k: 100.0 * float((p == k).mean()) if n else np.nan
                   for k in PROGRESS_CATEGORIES} | {"n": n}  # fmt: skip
    out = pd.DataFrame.from_dict(rows, orient="index")
    out = out.reindex(index=list(controllers), columns=[*PROGRESS_CATEGORIES, "n"])
    out.index.name = "controller"
    return out
