"""The claims' metrics of obstacle-free swimming (paper §3.1, Table 4): the open-water
runs' velocities, costs of transport and joint amplitudes and phases (the lateral
undulation, anguilliform and learned gaits), and the SHC weight matrices behind them
(Eqs. 13–17, 27).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from shcsnake._fixed import line_slope
from shcsnake.claim_metrics.core import (
    Inputs,
    Missing,
    Ours,
    as_str,
    experiment_runs,
    format_list,
    metric,
    relative_pct,
)


def _ow(inp: Inputs, c: str) -> pd.Series:
    ow = experiment_runs(inp, "open_water")
    r = ow[as_str(ow["controller"]) == c]
    if r.empty:
        raise Missing(f"no open-water run of {c}")
    return r.iloc[0]


def _ow_val(inp: Inputs, c: str, col: str) -> float:
    row = _ow(inp, c)
    if col not in row.index:
        raise Missing(f"runs.parquet has no '{col}' column")
    return float(row[col])


def _ow_vec(inp: Inputs, c: str, prefix: str, n: int) -> np.ndarray:
    return np.array([_ow_val(inp, c, f"{prefix}_{i}") for i in range(1, n + 1)])


def _weights(inp: Inputs, which: str) -> np.ndarray:
    """The SHC weight matrix w of the LU, anguilliform or learned gait (Eqs. 13–17)."""
    from shcsnake.control.shc import anguilliform_scale, lu_lambda, weight_matrix

    if which == "lu":
        return weight_matrix(lu_lambda(inp.config))
    if which == "anguilliform":
        n = len(inp.config["robot"]["half_length"])
        return weight_matrix(lu_lambda(inp.config) * anguilliform_scale(n)[:, None])
    if which == "learned":
        return weight_matrix(inp.learned_lambda())
    raise ValueError(f"unknown weights {which!r} (lu, anguilliform, learned)")


@metric
def open_water(inp: Inputs, controller: str, column: str) -> float:
    """``column`` of the open-water run of ``controller`` (Table 4)."""
    return _ow_val(inp, controller, column)


@metric
def percent_change(
    inp: Inputs, a: str, b: str, column: str, column_b: str | None = None
) -> float:
    """Open water: 100 (a/b − 1) of ``column`` (of ``b``'s ``column_b`` if given)."""
    return relative_pct(_ow_val(inp, a, column), _ow_val(inp, b, column_b or column))


@metric
def percent_reduction(inp: Inputs, a: str, b: str, column: str) -> float:
    """Open water: how much lower ``a``'s ``column`` is than ``b``'s, in % of ``b``'s."""
    return -relative_pct(_ow_val(inp, a, column), _ow_val(inp, b, column))


@metric
def percent_ratio(inp: Inputs, a: str, b: str, column: str) -> float:
    """Open water: 100 a/b of ``column``."""
    return 100.0 * _ow_val(inp, a, column) / _ow_val(inp, b, column)


@metric
def mean_amplitude(inp: Inputs, controller: str) -> float:
    """Mean of the five joint amplitudes in open water (deg)."""
    return float(np.mean(_ow_vec(inp, controller, "amp", 5)))


@metric
def mean_amplitude_change(inp: Inputs, a: str, b: str) -> float:
    """100 (a/b − 1) of the mean joint amplitude in open water."""
    return relative_pct(mean_amplitude(inp, a), mean_amplitude(inp, b))


@metric
def amplitudes_decrease(inp: Inputs, controller: str) -> Ours:
    """Whether the joint amplitudes fall at every step from tail to head."""
    amp = _ow_vec(inp, controller, "amp", 5)
    steps = int(np.sum(np.diff(amp) < 0))
    return Ours(f"{steps}/4 steps down", steps == 4, f"amplitudes {format_list(amp)}°")


@metric
def amplitude_slope(inp: Inputs, controller: str) -> Ours:
    """Least-squares slope of the joint amplitudes over joints 1…5 (deg per joint)."""
    amp = _ow_vec(inp, controller, "amp", 5)
    slope = line_slope(np.arange(1, 6), amp)  # fixed order, no LAPACK (_fixed)
    return Ours(slope, None, f"amplitudes {format_list(amp)}° (deg per joint)")


@metric
def weight_amplitude_ratio(
    inp: Inputs, weights: str, reference: str, joint: int
) -> float:
    """100 × weight amplitude of ``joint`` (max of its row of w) over the reference's."""
    w, ref = _weights(inp, weights), _weights(inp, reference)
    return 100.0 * float(w[joint - 1].max() / ref[joint - 1].max())


@metric
def weight_phase_offsets(
    inp: Inputs, weights: str, target: float, tolerance: float
) -> Ours:
    """Mean weight phase offset Δδ^w (deg); ok when every offset is within tolerance."""
    from shcsnake.control.weight_phases import weight_phase_offsets_deg

    offs = weight_phase_offsets_deg(_weights(inp, weights))
    ok = bool(np.all(np.abs(offs - target) <= tolerance))
    return Ours(float(np.mean(offs)), ok, f"offsets {format_list(offs)}°")


@metric
def median_weight_phase_offset(inp: Inputs, weights: str) -> Ours:
    """Median weight phase offset Δδ^w (deg)."""
    from shcsnake.control.weight_phases import weight_phase_offsets_deg

    offs = weight_phase_offsets_deg(_weights(inp, weights))
    return Ours(float(np.median(offs)), None, f"median of {format_list(offs)}°")


@metric
def phase_prediction(inp: Inputs, controller: str, weights: str) -> Ours:
    """Mean |joint phase offset − weight phase offset| in open water (deg)."""
    from shcsnake.control.weight_phases import weight_phase_offsets_deg
    from shcsnake.metrics import wrap_deg

    wo = weight_phase_offsets_deg(_weights(inp, weights))
    jo = _ow_vec(inp, controller, "phase", 4)
    dev = np.abs(wrap_deg(jo - wo))
    return Ours(
        float(np.mean(dev)),
        None,
        f"joint {format_list(jo)}° vs weights {format_list(wo)}°",
    )


@metric
def learned_weight_amplitudes(inp: Inputs) -> Ours:
    """Learned minus LU weight amplitude at the posterior (1–2) and anterior (4–5) joints."""
    from shcsnake.control.weight_phases import weight_amplitude

    wl = weight_amplitude(_weights(inp, "learned"))
    wu = weight_amplitude(_weights(inp, "lu"))
    post, ant = float(np.mean(wl[:2] - wu[:2])), float(np.mean(wl[3:] - wu[3:]))
    return Ours(
        f"posterior {post:+.3g}, anterior {ant:+.3g}",
        post > 0 and ant < 0,
        f"learned {format_list(wl)} vs LU {format_list(wu)}",
    )


@metric
def anguilliform_proportional(inp: Inputs) -> Ours:
    """Max |anguilliform/LU joint amplitude ratio − g(i, n)| (pp)."""
    from shcsnake.control.shc import anguilliform_scale

    n = len(inp.config["robot"]["half_length"])
    g = anguilliform_scale(n)
    ratio = _ow_vec(inp, "shc_anguilliform", "amp", 5) / _ow_vec(
        inp, "shc_lu", "amp", 5
    )
    return Ours(
        float(100.0 * np.max(np.abs(ratio - g))),
        None,
        f"ratios {format_list(100 * ratio)} % vs g {format_list(100 * g)} %",
    )
