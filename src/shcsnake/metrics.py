"""Performance metrics of one run (paper Eqs. 19–20; SPEC §5).

* v_avg = (X_CM(t_end) − X_CM(t_start)) / (t_end − t_start)                       (Eq. 19)
* COT = Σ_t Σ_i |u_i φ̇_i| dt / (G m_total (X_CM(t_end) − X_CM(t_start)))         (Eq. 20)
  (the paper's Eq. 20 omits dt); NaN where the net progress is ≤ 0.
* joint amplitude: half the peak-to-peak of φ_i over the last ``steady_fraction`` of the run;
* phase offset: φ_{i+1} phase minus φ_i phase at the dominant frequency (positive: joint
  i+1 leads), wrapped to (−180°, 180°].

All functions take the recorded series (``shcsnake.sim.series_columns``): ``energy`` is the
cumulative actuator energy Σ P dt up to each sample, so the integrals do not depend on the
decimation.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd
from numpy.typing import NDArray

__all__ = [
    "cost_of_transport",
    "average_velocity",
    "joint_amplitudes_deg",
    "joint_phase_offsets_deg",
    "summarise",
    "wrap_deg",
]


def _index_at(t: NDArray[np.float64], t0: float) -> int:
    """First sample at or after t0 (with a 1e-9 s tolerance)."""
    return int(np.searchsorted(t, t0 - 1e-9, side="left"))


def average_velocity(
    t: NDArray[np.float64], x_cm: NDArray[np.float64], t_start: float = 0.0
) -> float:
    """Eq. (19): mean forward speed of the CM from t_start to the last sample (m/s)."""
    t = np.asarray(t, dtype=float)
    i0 = _index_at(t, t_start)
    if t.size == 0 or i0 >= t.size - 1:
        return float("nan")
    return float((x_cm[-1] - x_cm[i0]) / (t[-1] - t[i0]))


def cost_of_transport(
    t: NDArray[np.float64],
    x_cm: NDArray[np.float64],
    energy: NDArray[np.float64],
    m_total: float,
    gravity: float = 9.81,
    t_start: float = 0.0,
) -> float:
    """Eq. (20) from the cumulative energy; NaN (not an error) when progress ≤ 0."""
    t = np.asarray(t, dtype=float)
    i0 = _index_at(t, t_start)
    if t.size == 0 or i0 >= t.size - 1:
        return float("nan")
    dx = x_cm[-1] - x_cm[i0]
    if not dx > 0:
        return float("nan")
    return float((energy[-1] - energy[i0]) / (gravity * m_total * dx))


def wrap_deg(a: NDArray[np.float64]) -> NDArray[np.float64]:
    """Wrap angles (deg) to (−180, 180]."""
    return 180.0 - np.mod(180.0 - np.asarray(a, dtype=float), 360.0)


def _steady(phi: NDArray[np.float64], steady_fraction: float) -> NDArray[np.float64]:
    n = phi.shape[0]
    return phi[int(np.floor(n * (1.0 - steady_fraction))) :]


def joint_amplitudes_deg(
    phi: NDArray[np.float64], steady_fraction: float = 0.5
) -> list[float]:
    """Half the peak-to-peak of each joint angle (columns of ``phi``) in steady state (deg)."""
    p = _steady(np.asarray(phi, dtype=float), steady_fraction)
    if p.shape[0] < 2:
        return [float("nan")] * phi.shape[1]
    return [float(a) for a in np.degrees(0.5 * (p.max(axis=0) - p.min(axis=0)))]


def joint_phase_offsets_deg(
    phi: NDArray[np.float64], steady_fraction: float = 0.5
) -> list[float]:
    """Phase of joint i+1 minus joint i at the dominant frequency (deg, >0: i+1 leads)."""
    p = _steady(np.asarray(phi, dtype=float), steady_fraction)
    nj = phi.shape[1]
    if p.shape[0] < 8:
        return [float("nan")] * (nj - 1)
    p = p - p.mean(axis=0)
    spec = np.fft.rfft(p * np.hanning(p.shape[0])[:, None], axis=0)
    power = (np.abs(spec) ** 2).sum(axis=1)
    power[0] = 0.0
    k = int(np.argmax(power))
    phase = np.angle(spec[k])  # phase of cos(ω t + φ)
    return [float(a) for a in wrap_deg(np.degrees(np.diff(phase)))]


def summarise(
    series: pd.DataFrame,
    *,
    status: str,
    m_total: float,
    gravity: float,
    cot_late_start: float,
    steady_fraction: float,
    contact_fraction: float,
    t_start: float = 0.0,
) -> dict[str, Any]:
    """SPEC §5 summary of one run (v_avg, COT, COT after ``cot_late_start``, amplitudes…)."""
    t = series["t"].to_numpy()
    x = series["x_cm"].to_numpy()
    e = series["energy"].to_numpy()
    phi_cols = [
        c
        for c in series.columns
        if c.startswith("phi_") and not c.startswith("phi_ref")
    ]
    phi = series[phi_cols].to_numpy()
    ok = status == "ok"
    nan = float("nan")
    return {
        "status": status,
        "reason": "",
        "v_avg": average_velocity(t, x, t_start) if ok else nan,
        "cot": cost_of_transport(t, x, e, m_total, gravity, t_start) if ok else nan,
        "cot_after_1s": (
            cost_of_transport(t, x, e, m_total, gravity, max(t_start, cot_late_start))
            if ok
            else nan
        ),
        "joint_amplitude_deg": joint_amplitudes_deg(phi, steady_fraction)
        if ok
        else [nan] * 5,
        "joint_phase_offset_deg": (
            joint_phase_offsets_deg(phi, steady_fraction) if ok else [nan] * 4
        ),
        "contact_fraction": float(contact_fraction),
    }
