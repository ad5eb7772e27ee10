"""Heading control shared by both controller families (paper Eqs. 2–4 and the PID in Eq. 12).

ψ = mean(θ) (Eq. 2), ψ_ref = −atan(Y_CM/Δ) (Eq. 3); the error e = ψ_ref − ψ and its first two
derivatives feed the serpenoid PI law (Eq. 4) and the SHC steering term P(z_ref − z).
ψ̇ = mean θ̇ and ψ̈ = mean θ̈ (from the previous dynamics solve) are exact; the derivatives of
ψ_ref are backward differences (SPEC §3).

:func:`heading_error` and :func:`advance` are the compiled kernels the time loop calls;
:func:`heading_error_numpy` and :func:`advance_numpy` are their plain-NumPy twins.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numba
import numpy as np
from numpy.typing import NDArray

from shcsnake import control
from shcsnake._jit import kernel

__all__ = [
    "SteeringParams",
    "SteeringState",
    "advance",
    "advance_numpy",
    "heading_error",
    "heading_error_numpy",
    "init_state",
    "pack",
]


class SteeringParams(NamedTuple):
    """Heading control: on/off (off in the uneven channels, SPEC §3) and Δ of Eq. (3) (m)."""

    on: bool
    delta: float


class SteeringState(NamedTuple):
    """Memory of the heading control; every field is a (1,) float64 array."""

    psi_ref: NDArray[np.float64]  # ψ_ref at the previous step (rad)
    psi_ref_d: NDArray[np.float64]  # dψ_ref/dt at the previous step (rad/s)
    psi_dd: NDArray[np.float64]  # ψ̈ from the previous dynamics solve (rad/s²)
    steps: NDArray[np.float64]  # steps taken so far (0, 1, 2, ...)
    integral: NDArray[np.float64]  # ∫ e dt (rad s), the serpenoid's PI integral


def pack(cfg: dict[str, Any], family: str, on: bool) -> SteeringParams:
    """Steering parameters of ``family`` from its config section (``serpenoid``, ``shc``;
    :func:`shcsnake.control.section`).

    A family without a ``steering`` section can only run with steering off.
    """
    section = cfg.get(control.section(family), {}).get("steering")
    if section is None:
        if on:
            raise ValueError(f"family '{family}' has no steering section: steering off")
        return SteeringParams(False, float("nan"))
    return SteeringParams(bool(on), float(section["delta"]))


@numba.njit(cache=True)
def init_state() -> SteeringState:
    """A fresh steering state (the robot starts at rest, straight, on the x axis)."""
    return SteeringState(
        np.zeros(1), np.zeros(1), np.zeros(1), np.zeros(1), np.zeros(1)
    )


@kernel
def heading_error(p, s, theta, thetad, y_cm, dt, err):
    """err = (e, ė, ë), e = ψ_ref − ψ (Eqs. 2–3); updates the backward differences.

    With steering off err is zero and the state is left alone (SPEC §3: φ0 ≡ 0, P ≡ 0).
    theta, thetad : (n,) link angles and rates; y_cm : Y_CM (m); err : (3,) out.
    """
    if not p.on:
        err[0] = 0.0
        err[1] = 0.0
        err[2] = 0.0
        return
    n = theta.size
    psi = 0.0
    psid = 0.0
    for i in range(n):
        psi += theta[i]
        psid += thetad[i]
    psi /= n  # Eq. (2)
    psid /= n
    psi_ref = -np.arctan(y_cm / p.delta)  # Eq. (3)
    psi_ref_d = 0.0
    psi_ref_dd = 0.0
    if s.steps[0] >= 1.0:
        psi_ref_d = (psi_ref - s.psi_ref[0]) / dt
    if s.steps[0] >= 2.0:
        psi_ref_dd = (psi_ref_d - s.psi_ref_d[0]) / dt
    err[0] = psi_ref - psi
    err[1] = psi_ref_d - psid
    err[2] = psi_ref_dd - s.psi_dd[0]
    s.psi_ref[0] = psi_ref
    s.psi_ref_d[0] = psi_ref_d
    s.steps[0] += 1.0


@kernel
def advance(s, err, qdd, n, dt):
    """After the plant step: ψ̈ = mean θ̈ of the new solve and ∫ e dt += e dt."""
    psidd = 0.0
    for i in range(n):
        psidd += qdd[i]
    s.psi_dd[0] = psidd / n
    s.integral[0] += err[0] * dt


# --------------------------------------------------------------------------- NumPy


def heading_error_numpy(
    p: SteeringParams,
    s: SteeringState,
    theta: NDArray[np.float64],
    thetad: NDArray[np.float64],
    y_cm: float,
    dt: float,
) -> NDArray[np.float64]:
    """Reference of :func:`heading_error`; returns err and updates ``s`` the same way."""
    if not p.on:
        return np.zeros(3)
    psi = np.mean(theta)
    psid = np.mean(thetad)
    psi_ref = -np.arctan(y_cm / p.delta)
    psi_ref_d = (psi_ref - s.psi_ref[0]) / dt if s.steps[0] >= 1 else 0.0
    psi_ref_dd = (psi_ref_d - s.psi_ref_d[0]) / dt if s.steps[0] >= 2 else 0.0
    err = np.array([psi_ref - psi, psi_ref_d - psid, psi_ref_dd - s.psi_dd[0]])
    s.psi_ref[0], s.psi_ref_d[0] = psi_ref, psi_ref_d
    s.steps[0] += 1
    return err


def advance_numpy(
    s: SteeringState,
    err: NDArray[np.float64],
    qdd: NDArray[np.float64],
    n: int,
    dt: float,
) -> None:
    """Reference of :func:`advance`."""
    s.psi_dd[0] = np.mean(qdd[:n])
    s.integral[0] += err[0] * dt
