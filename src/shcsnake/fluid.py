"""Fluid model (paper §2.3.1; Kelasidi et al. 2014/2017; SPEC §2).

Quiescent water, per link i with tangent t_i = (cos θ_i, sin θ_i) and normal
n_i = (−sin θ_i, cos θ_i):

* linear and quadratic drag  F_t = −c_t (v_t + sgn(v_t) v_t²),  F_n = −c_n (v_n + sgn(v_n) v_n²);
* normal added mass  f_A = −μ_n n nᵀ r̈  (on the left-hand side of the dynamics);
* fluid torque  −λ1 θ̈ − λ2 θ̇ − λ3 θ̇|θ̇|  (λ1, added inertia, on the left-hand side).
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from shcsnake._jit import kernel

__all__ = [
    "FluidCoefficients",
    "coefficients",
    "coefficients_from_config",
    "drag_forces",
    "drag_forces_numpy",
]


class FluidCoefficients(NamedTuple):
    """Per-link fluid coefficients, each (n,)."""

    c_t: NDArray[np.float64]  # tangential drag (N s/m and N s²/m²)
    c_n: NDArray[np.float64]  # normal drag
    mu_n: NDArray[np.float64]  # normal added mass (kg)
    lambda1: NDArray[np.float64]  # added inertia (kg m²)
    lambda2: NDArray[np.float64]  # linear rotational drag (N m s)
    lambda3: NDArray[np.float64]  # quadratic rotational drag (N m s²)


def coefficients(
    half_length: NDArray[np.float64],
    e1: float,
    e2: float,
    density: float = 1000.0,
    C_f: float = 0.03,
    C_D: float = 2.0,
    C_A: float = 1.0,
    C_M: float = 1.0,
) -> FluidCoefficients:
    """Kelasidi et al. (2014) coefficients for links of half-length ``l`` (SPEC §2).

    >>> c = coefficients(np.array([0.09]), 0.09, 0.035)
    >>> round(float(c.c_n[0]), 2), round(float(c.mu_n[0]), 3)
    (32.4, 4.58)
    """
    l = np.asarray(half_length, dtype=float)
    rho = density
    c_t = 0.5 * rho * np.pi * C_f * (e1 + e2) / 2.0 * 2.0 * l
    c_n = 0.5 * rho * C_D * 2.0 * e1 * 2.0 * l
    mu_n = rho * np.pi * C_A * e1**2 * 2.0 * l
    lambda1 = rho * np.pi * C_M * (e1**2 - e2**2) ** 2 * l**3 / 12.0
    lambda2 = rho * np.pi * C_f * (e1 + e2) * l**3 / 6.0
    lambda3 = rho * np.pi * C_f * (e1 + e2) * l**4 / 8.0
    return FluidCoefficients(c_t, c_n, mu_n, lambda1, lambda2, lambda3)


def coefficients_from_config(cfg: dict[str, Any]) -> FluidCoefficients:
    f, r = cfg["fluid"], cfg["robot"]
    c = coefficients(
        np.asarray(r["half_length"], dtype=float),
        r["e1"],
        r["e2"],
        f["density"],
        f["C_f"],
        f["C_D"],
        f["C_A"],
        f["C_M"],
    )
    if not f["added_mass"]:
        c = c._replace(mu_n=np.zeros_like(c.mu_n))
    return c


@kernel
def drag_forces(cs, vx, vy, thetad, coef, fx, fy, tau):
    """Drag force (world frame) and rotational drag torque on each link; writes fx, fy, tau.

    cs : (2, n) cos θ, sin θ; vx, vy, thetad : (n,) CM velocity (m/s), angular rate (rad/s).
    coef : a record with (n,) fields c_t, c_n, lambda2, lambda3 (:class:`FluidCoefficients`
    or :class:`shcsnake.dynamics.Body`).
    """
    c_t = coef.c_t
    c_n = coef.c_n
    lambda2 = coef.lambda2
    lambda3 = coef.lambda3
    for i in range(thetad.size):
        c = cs[0, i]
        s = cs[1, i]
        vt = c * vx[i] + s * vy[i]
        vn = -s * vx[i] + c * vy[i]
        ft = -c_t[i] * (vt + np.abs(vt) * vt)
        fn = -c_n[i] * (vn + np.abs(vn) * vn)
        fx[i] = ft * c - fn * s
        fy[i] = ft * s + fn * c
        w = thetad[i]
        tau[i] = -lambda2[i] * w - lambda3[i] * w * np.abs(w)


def drag_forces_numpy(
    theta: NDArray[np.float64],
    vx: NDArray[np.float64],
    vy: NDArray[np.float64],
    thetad: NDArray[np.float64],
    c: FluidCoefficients,
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Reference of :func:`drag_forces`: (fx, fy, tau), vectorised over links."""
    t = np.stack([np.cos(theta), np.sin(theta)])
    nrm = np.stack([-t[1], t[0]])
    vt = t[0] * vx + t[1] * vy
    vn = nrm[0] * vx + nrm[1] * vy
    ft = -c.c_t * (vt + np.sign(vt) * vt**2)
    fn = -c.c_n * (vn + np.sign(vn) * vn**2)
    f = ft * t + fn * nrm
    return f[0], f[1], -c.lambda2 * thetad - c.lambda3 * thetad * np.abs(thetad)
