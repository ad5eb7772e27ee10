"""Performance metrics of one run (paper Eqs. 19–20; SPEC §5).

* v_avg = (X_CM(t_end) − X_CM(t_start)) / (t_end − t_start)                       (Eq. 19)
* COT = Σ_{t ≥ t_start} Σ_i |u_i φ̇_i| dt / (G m_total X_CM(t_end))                (Eq. 20)
  with X_CM measured from the start of the run (the default reading, below; the paper's
  Eq. 20 omits dt); NaN where that distance is ≤ 0.
* joint amplitude: half the peak-to-peak of φ_i over the last ``steady_fraction`` of the run;
* phase offset: φ_{i+1} phase minus φ_i phase at the dominant frequency (positive: joint
  i+1 leads), wrapped to (−180°, 180°].

Readings (SPEC §10; ``metrics.v_avg_divisor``, ``metrics.cot_distance``): Eq. (19) as
printed, v_avg = (1/t_max) Σ_{t_start}^{t_max} Ẋ_CM dt, divides the displacement since
t_start by t_max (``t_max``) instead of t_max − t_start (``elapsed``, SPEC). Eq. (20) as
printed divides by G m_total X_CM(t_max), the position measured from the start of the run
(``position``, the default the sensitivity study chose, docs/fidelity.md), instead of the
displacement since t_start (``displacement``, SPEC's first choice). With t_start = 0 the
readings agree.

Both equations are evaluated from a run's :class:`Integrals` (X_CM and the cumulative
energy at the first sample, at t_start and at t_end), which the run rows keep
(:data:`INTEGRAL_COLUMNS`), so a metric reading can be applied to finished runs
(:func:`apply_readings`) without simulating them again.

All functions take the recorded series (``shcsnake.sim.series_columns``): ``energy`` is the
cumulative actuator energy Σ P dt up to each sample, so the integrals do not depend on the
decimation.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

if TYPE_CHECKING:
    import pandas as pd

__all__ = [
    "COT_DISTANCES",
    "INTEGRAL_COLUMNS",
    "V_AVG_DIVISORS",
    "WINDOWS",
    "Integrals",
    "Readings",
    "apply_readings",
    "average_velocity",
    "cost_of_transport",
    "eq19",
    "eq20",
    "integrals",
    "joint_amplitudes_deg",
    "joint_cot",
    "joint_phase_offsets_deg",
    "summarise",
    "wrap_deg",
]

#: Values of ``metrics.v_avg_divisor`` (the first is the default): t_max − t_start (SPEC)
#: or t_max (Eq. 19 printed).
V_AVG_DIVISORS = ("elapsed", "t_max")
#: Values of ``metrics.cot_distance`` (the first is the default): X_CM(t_max) − X_CM(0)
#: (Eq. 20 as printed) or X_CM(t_max) − X_CM(t_start) (SPEC's first choice).
COT_DISTANCES = ("position", "displacement")
#: Values of ``metrics.window`` (the first is the default): the uneven channels' v and
#: COT after the robot has fully entered the uneven section (§2.3.3), or over the whole
#: run from t = 0 (§2.2.6, Eqs. 19-20).
WINDOWS = ("after_entry", "whole_run")


class Readings(NamedTuple):
    """Which reading of Eqs. (19) and (20) to evaluate (SPEC §10)."""

    v_avg_divisor: str = V_AVG_DIVISORS[0]
    cot_distance: str = COT_DISTANCES[0]
    window: str = WINDOWS[0]

    @classmethod
    def from_config(cls, cfg: dict[str, Any]) -> Readings:
        m = cfg["metrics"]
        r = cls(**{k: m.get(k, d) for k, d in cls._field_defaults.items()})
        if (
            r.v_avg_divisor not in V_AVG_DIVISORS
            or r.cot_distance not in COT_DISTANCES
            or r.window not in WINDOWS
        ):
            raise ValueError(f"unknown metric reading {r}")
        return r


#: The default readings (those of config/config.yaml).
DEFAULT_READINGS = Readings()


class Integrals(NamedTuple):
    """X_CM (m), time (s) and cumulative energy (J) at the samples Eqs. (19)–(20) use.

    ``first``: the first sample at or after t_start. NaN everywhere when the run has
    fewer than two samples from t_start on (the metrics are then undefined).
    """

    t_first: float
    t_end: float
    x_origin: float  # X_CM at t = 0
    x_first: float
    x_end: float
    e_first: float
    e_end: float


_NAN_INTEGRALS = Integrals(*([float("nan")] * 7))

#: Run-row columns that keep the integrals: from t_start (Eq. 19, COT) and from the late
#: start of "COT after 1 s" (``_late``).
INTEGRAL_COLUMNS = (
    "t_first", "t_end", "x_cm_origin", "x_cm_first", "x_cm_end", "energy_first",
    "energy_end", "t_late", "x_cm_late", "energy_late",
)  # fmt: skip


def _index_at(t: NDArray[np.float64], t0: float) -> int:
    """First sample at or after t0 (with a 1e-9 s tolerance)."""
    return int(np.searchsorted(t, t0 - 1e-9, side="left"))


def integrals(
    t: NDArray[np.float64],
    x_cm: NDArray[np.float64],
    energy: NDArray[np.float64],
    t_start: float = 0.0,
) -> Integrals:
    """The :class:`Integrals` of a recorded series from ``t_start``."""
    t = np.asarray(t, dtype=float)
    i0 = _index_at(t, t_start)
    if t.size == 0 or i0 >= t.size - 1:
        return _NAN_INTEGRALS
    return Integrals(
        float(t[i0]), float(t[-1]), float(x_cm[0]), float(x_cm[i0]), float(x_cm[-1]),
        float(energy[i0]), float(energy[-1]),
    )  # fmt: skip


def eq19(ig: Integrals, divisor: str = V_AVG_DIVISORS[0]) -> float:
    """Eq. (19): mean forward speed of the CM from t_start (m/s), under ``divisor``."""
    dx = ig.x_end - ig.x_first
    if divisor == "t_max":
        return float(dx / ig.t_end)
    return float(dx / (ig.t_end - ig.t_first))


def eq20(
    ig: Integrals, m_total: float, gravity: float, distance: str = COT_DISTANCES[0]
) -> float:
    """Eq. (20) from the cumulative energy; NaN (not an error) when progress ≤ 0."""
    dx = ig.x_end - (ig.x_origin if distance == "position" else ig.x_first)
    if not dx > 0:
        return float("nan")
    return float((ig.e_end - ig.e_first) / (gravity * m_total * dx))


def joint_cot(
    ig: Integrals,
    joint_energy: list[float],
    m_total: float,
    gravity: float,
    distance: str = COT_DISTANCES[0],
) -> NDArray[np.float64]:
    """Eq. (20) per joint: Σ_t |u_i φ̇_i| dt / (G m_total ΔX_CM) for each joint i.

    ``joint_energy`` is each joint's actuator energy from t = 0 (``Run.summary``); the
    per-joint COTs add up to the scalar COT of a run measured from t = 0. NaN when the
    progress is ≤ 0.
    """
    dx = ig.x_end - (ig.x_origin if distance == "position" else ig.x_first)
    e = np.asarray(joint_energy, dtype=float)
    if not dx > 0:
        return np.full(e.shape, np.nan)
    return e / (gravity * m_total * dx)


def average_velocity(
    t: NDArray[np.float64],
    x_cm: NDArray[np.float64],
    t_start: float = 0.0,
    divisor: str = V_AVG_DIVISORS[0],
) -> float:
    """Eq. (19) of a series: mean forward speed of the CM from t_start (m/s)."""
    return eq19(integrals(t, x_cm, np.zeros(np.size(t)), t_start), divisor)


def cost_of_transport(
    t: NDArray[np.float64],
    x_cm: NDArray[np.float64],
    energy: NDArray[np.float64],
    m_total: float,
    gravity: float = 9.81,
    t_start: float = 0.0,
    distance: str = COT_DISTANCES[0],
) -> float:
    """Eq. (20) of a series; NaN (not an error) when progress ≤ 0."""
    return eq20(integrals(t, x_cm, energy, t_start), m_total, gravity, distance)


def performance(
    first: Integrals,
    late: Integrals,
    readings: Readings,
    m_total: float,
    gravity: float,
) -> dict[str, float]:
    """v_avg, COT and COT after the late start under ``readings``.

    Under the ``whole_run`` window the run's v and COT start at t = 0 (where the
    cumulative energy is 0 and X_CM is ``x_origin``) whatever its t_start.

    >>> ig = Integrals(2.0, 12.0, 0.0, 1.0, 3.0, 5.0, 25.0)
    >>> p = performance(ig, ig, Readings(cot_distance="displacement"), 1.0, 10.0)
    >>> p["v_avg"], p["cot"]  # (3 - 1) / (12 - 2); (25 - 5) / (10 * (3 - 1))
    (0.2, 1.0)
    >>> p = performance(ig, ig, Readings(window="whole_run"), 1.0, 10.0)
    >>> p["v_avg"], p["cot"]  # 3 / 12; 25 / (10 * 3)
    (0.25, 0.8333333333333334)
    """
    if readings.window == "whole_run":
        first = first._replace(t_first=0.0, x_first=first.x_origin, e_first=0.0)
    return {
        "v_avg": eq19(first, readings.v_avg_divisor),
        "cot": eq20(first, m_total, gravity, readings.cot_distance),
        "cot_after_1s": eq20(late, m_total, gravity, readings.cot_distance),
    }


def integral_columns(first: Integrals, late: Integrals) -> dict[str, float]:
    """The run-row columns (:data:`INTEGRAL_COLUMNS`) of two :class:`Integrals`."""
    return dict(
        zip(
            INTEGRAL_COLUMNS,
            (*first, late.t_first, late.x_first, late.e_first),
            strict=True,
        )
    )


def apply_readings(
    runs: pd.DataFrame, cfg: dict[str, Any], m_total: float | None = None
) -> pd.DataFrame:
    """Recompute v_avg, cot and cot_after_1s of finished runs under ``cfg``'s readings.

    Rows without the integral columns (tables written before they existed) and rows
    that did not finish (``diverged``) are left as they are.
    """
    if not set(INTEGRAL_COLUMNS) <= set(runs.columns) or runs.empty:
        return runs
    from shcsnake.robot import Robot

    readings = Readings.from_config(cfg)
    m = Robot.from_config(cfg).total_mass if m_total is None else m_total
    g = cfg["sim"]["gravity"]
    out = runs.copy()
    for i, row in runs.iterrows():
        if row["status"] == "diverged":
            continue
        first = Integrals(*(float(row[c]) for c in INTEGRAL_COLUMNS[:7]))
        late = first._replace(
            t_first=float(row["t_late"]),
            x_first=float(row["x_cm_late"]),
            e_first=float(row["energy_late"]),
        )
        for key, value in performance(first, late, readings, m, g).items():
            out.at[i, key] = value
    return out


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
    from shcsnake import _libm  # NumPy's hanning and angle are CPU-dispatched

    p = p - p.mean(axis=0)
    spec = np.fft.rfft(p * _libm.hanning(p.shape[0])[:, None], axis=0)
    power = (np.abs(spec) ** 2).sum(axis=1)
    power[0] = 0.0
    k = int(np.argmax(power))
    phase = _libm.angle(spec[k])  # phase of cos(ω t + φ)
    return [float(a) for a in wrap_deg(np.degrees(np.diff(phase)))]


def summarise(
    series: pd.DataFrame | dict[str, NDArray[np.float64]],
    *,
    status: str,
    m_total: float,
    gravity: float,
    cot_late_start: float,
    steady_fraction: float,
    contact_fraction: float,
    t_start: float = 0.0,
    readings: Readings = DEFAULT_READINGS,
) -> dict[str, Any]:
    """SPEC §5 summary of one run (v_avg, COT, COT after ``cot_late_start``, amplitudes…)
    with the :data:`INTEGRAL_COLUMNS` they come from. ``series``: the recorded columns
    (a DataFrame, or a mapping of column name to array)."""
    t = np.asarray(series["t"])
    x = np.asarray(series["x_cm"])
    e = np.asarray(series["energy"])
    phi_cols = [
        c for c in series if c.startswith("phi_") and not c.startswith("phi_ref")
    ]
    # column-major like the DataFrame of the recorded block: the FFT of the phases
    # (joint_phase_offsets_deg) is then the same to the last bit either way
    phi = np.asfortranarray(np.column_stack([np.asarray(series[c]) for c in phi_cols]))
    n_joints = len(phi_cols)  # the robot's (links - 1)
    ok = status == "ok"
    nan = float("nan")
    first = integrals(t, x, e, t_start) if ok else _NAN_INTEGRALS
    late = integrals(t, x, e, max(t_start, cot_late_start)) if ok else _NAN_INTEGRALS
    return {
        "status": status,
        "reason": "",
        **performance(first, late, readings, m_total, gravity),
        "joint_amplitude_deg": joint_amplitudes_deg(phi, steady_fraction)
        if ok
        else [nan] * n_joints,
        "joint_phase_offset_deg": (
            joint_phase_offsets_deg(phi, steady_fraction)
            if ok
            else [nan] * (n_joints - 1)
        ),
        "contact_fraction": float(contact_fraction),
        "integrals": integral_columns(first, late),
    }
