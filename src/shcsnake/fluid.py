"""Fluid model (paper §2.3.1; Kelasidi et al. 2014/2017; SPEC §2).

Quiescent water, per link i with tangent t_i = (cos θ_i, sin θ_i) and normal
n_i = (−sin θ_i, cos θ_i):

* linear and quadratic drag  F_t = −c_t (v_t + sgn(v_t) v_t²),  F_n = −c_n (v_n + sgn(v_n) v_n²);
* normal added mass  f_A = −μ_n n nᵀ r̈  (on the left-hand side of the dynamics);
* fluid torque  −λ1 θ̈ − λ2 θ̇ − λ3 θ̇|θ̇|  (λ1, added inertia, on the left-hand side);
* under ``fluid.added_mass_form: kirchhoff`` (a reading of §2.3.1, SPEC §10), the added
  mass's rotational terms, ``μ_n ω (u n + v t)`` on the force and the Munk moment
  ``−μ_n u v`` (:func:`added_mass_rotation`).

The added-mass forms. Per link, with CM velocity ṙ = u t + v n and ω = θ̇ (so ṫ = ω n,
ṅ = −ω t), added masses m_t = 0 along the axis (Kelasidi has none), m_n = μ_n across
it and added inertia λ1, the fluid's impulse is P = m_n v n and its angular impulse
λ1 ω. Kirchhoff's equations of a body in potential flow (Lamb, *Hydrodynamics*, 6th ed.,
ch. VI; Newman, *Marine Hydrodynamics*, ch. 4) give the fluid's force and
moment about the link's centre

    F = −dP/dt = −m_n v̇ n + m_n v ω t,       M = −λ1 ω̇ − ṙ × P = −λ1 ω̇ − (m_n − m_t) u v.

(In the plane the angular impulse λ1 ω ẑ does not turn with the link, so λ1 needs no
rotating-frame term.) The power of (F, M) on the link is −d/dt ½(m_n v² + λ1 ω²): the
fluid's kinetic energy, so body plus fluid conserve energy. Kelasidi's force is
f_A = −μ_n (n·r̈) n with n·r̈ = v̇ + ω u, i.e. −μ_n (v̇ + ω u) n; the difference is

    F − f_A = μ_n ω (u n + v t),      M − (−λ1 ω̇) = −μ_n u v,

both velocity-dependent (no r̈), so they are applied here with the drag, and the
acceleration terms (μ_n n nᵀ r̈, λ1 θ̈) stay on the left-hand side of the dynamics for
both forms. Kelasidi's form alone delivers the spurious power −μ_n ω u v per link.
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
    "added_mass_rotation",
    "added_mass_rotation_numpy",
    "drag_forces",
    "kirchhoff_terms",
    "drag_forces_numpy",
]

#: Values of ``fluid.added_mass_form`` (SPEC §10): Kelasidi's normal-only term, or the
#: potential-flow (Kirchhoff) form, which adds the rotational terms and the Munk moment.
ADDED_MASS_FORMS = ("kelasidi", "kirchhoff")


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
    from shcsnake import _libm  # NumPy's array power is CPU-dispatched

    l = np.asarray(half_length, dtype=float)
    l3, l4 = _libm.power(l, 3.0), _libm.power(l, 4.0)
    rho = density
    c_t = 0.5 * rho * np.pi * C_f * (e1 + e2) / 2.0 * 2.0 * l
    c_n = 0.5 * rho * C_D * 2.0 * e1 * 2.0 * l
    mu_n = rho * np.pi * C_A * e1**2 * 2.0 * l
    lambda1 = rho * np.pi * C_M * (e1**2 - e2**2) ** 2 * l3 / 12.0
    lambda2 = rho * np.pi * C_f * (e1 + e2) * l3 / 6.0
    lambda3 = rho * np.pi * C_f * (e1 + e2) * l4 / 8.0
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
    """The velocity-dependent fluid loads on each link; writes fx, fy (world frame), tau.

    Drag and rotational drag, plus, when ``coef.kirchhoff_links`` is not empty
    (``fluid.added_mass_form: kirchhoff``), the added mass's rotational terms
    (:func:`added_mass_rotation`). cs : (2, n) cos θ, sin θ; vx, vy, thetad : (n,)
    CM velocity (m/s), angular rate (rad/s). coef : a :class:`shcsnake.dynamics.Body`
    (fields c_t, c_n, lambda2, lambda3, mu_n, kirchhoff_links).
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
    if len(coef.kirchhoff_links) > 0:  # a compile-time constant (Body.kirchhoff_links)
        added_mass_rotation(cs, vx, vy, thetad, coef.mu_n, fx, fy, tau)


@kernel
def added_mass_rotation(cs, vx, vy, thetad, mu_n, fx, fy, tau):
    """Add the potential-flow (Kirchhoff) terms that Kelasidi's added mass lacks.

    Per link (module docstring; Lamb ch. VI, Newman ch. 4): force μ_n ω (u n + v t) and
    Munk moment −(m_n − m_t) u v = −μ_n u v, with u = t·ṙ, v = n·ṙ, ω = θ̇.
    Adds to fx, fy, tau (n,).
    """
    for i in range(thetad.size):
        kx, ky, kt = kirchhoff_terms(cs[0, i], cs[1, i], vx[i], vy[i], thetad[i],
                                     mu_n[i])  # fmt: skip
        fx[i] += kx
        fy[i] += ky
        tau[i] += kt


@kernel
def kirchhoff_terms(c, s, vx, vy, w, mu):
    """One link's terms of :func:`added_mass_rotation`: (F_x, F_y, M) of
    μ_n ω (u n + v t) and −μ_n u v (cos θ, sin θ = c, s; CM velocity vx, vy; ω = w;
    μ_n = mu)."""
    u = c * vx + s * vy
    v = -s * vx + c * vy
    mw = mu * w
    # μ_n ω (u n + v t), n = (−s, c), t = (c, s)
    return mw * (v * c - u * s), mw * (v * s + u * c), -(mu * u * v)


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
    tau = -c.lambda2 * thetad - c.lambda3 * thetad * np.abs(thetad)
    if len(c.kirchhoff_links) > 0:
        dfx, dfy, dtau = added_mass_rotation_numpy(theta, vx, vy, thetad, c.mu_n)
        return f[0] + dfx, f[1] + dfy, tau + dtau
    return f[0], f[1], tau


def added_mass_rotation_numpy(
    theta: NDArray[np.float64],
    vx: NDArray[np.float64],
    vy: NDArray[np.float64],
    thetad: NDArray[np.float64],
    mu_n: NDArray[np.float64],
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Reference of :func:`added_mass_rotation`, from Kirchhoff's force and moment.

    F = −d/dt(μ_n v n) at v̇ = 0 (the v̇ part is on the left-hand side) = μ_n v ω t,
    minus Kelasidi's velocity part −μ_n ω u n; M = −ṙ × (μ_n v n) (Lamb ch. VI).
    Returns the added (fx, fy, tau).
    """
    t = np.stack([np.cos(theta), np.sin(theta)])
    nrm = np.stack([-t[1], t[0]])
    u = t[0] * vx + t[1] * vy
    v = nrm[0] * vx + nrm[1] * vy
    impulse = mu_n * v * nrm  # the fluid's impulse P = m_n v n
    n_dot = -thetad * t  # dn/dt = −ω t
    kirchhoff = -mu_n * v * n_dot  # −dP/dt without its v̇ part
    kelasidi = -mu_n * thetad * u * nrm  # −μ_n (n·r̈) n without its v̇ part
    f = kirchhoff - kelasidi
    moment = -(vx * impulse[1] - vy * impulse[0])  # −ṙ × P
    return f[0], f[1], moment
