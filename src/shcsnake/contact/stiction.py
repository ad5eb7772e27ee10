"""The stiction update (``contact.stiction``, a reading of §3.2): the ramp's damping.

Eq. (23)'s ramp |F_t| = (|v_T|/v0) F_S has the slope c = μ_s F_N / v0 (800 F_N
N s/m with Table 3's values), a viscous damper far too stiff for an explicit 1 ms
step: a stuck point's tangential force flips sign from step to step (the paper's
"frictional forces are overestimated such that the robot slows abruptly", §3.2).
``explicit`` (SPEC's first choice) evaluates Eq. (23) at the step's velocity.
``implicit`` (the default: it converges in time) keeps that force and also returns,
per link, the damping matrix of the ramp points, C_i = Σ_p c_p a_p a_pᵀ with
a_p = (t_x, t_y, r_x t_y − r_y t_x) (so v_T = a_p · (v_x, v_y, ω) and the point's
force and moment are −c_p v_T a_p; :func:`add_ramp_damping`).
:func:`add_stiction_damping` adds h Σ_i A_iᵀ C_i A_i to the mass matrix (A_i: link
i's (v_x, v_y, ω) per q̇), so the step solves (M + h D) Δq̇ = h f(q̇): a linearised
backward-Euler step of the ramp (Eq. 23 is linear there, so it is the exact
backward-Euler step of the ramp with F_N and t frozen over the step). For one point
the effective mass is the inverse of w = a_pᵀ A M⁻¹ Aᵀ a_p, the tangential velocity
change per unit tangential impulse at the point; for a lone rigid link
1/w = 1 / (1/m + (r × t)²/J). Its tangential velocity then relaxes by 1/(1 + h c w)
per step instead of (1 − h c w): no overshoot, no sign change, whatever c. A stuck
point under a steady push P creeps at P/c as with fine steps (the force is f at q̇,
unchanged). The blend and Coulomb parts (|v_T| > v0) stay explicit (the blend's
slope is negative). As h → 0 both forms converge to the same motion.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from shcsnake._fixed import fixed_matmul
from shcsnake._jit import kernel
from shcsnake.contact.law import friction_slope_eq23

__all__ = [
    "STICTION_MODES",
    "add_ramp_damping",
    "add_stiction_damping",
    "ramp_damping_numpy",
    "stiction_damping_numpy",
    "stiction_mode",
]

#: ``contact.stiction``: how the Eq. (23) ramp enters the step (module docstring).
STICTION_MODES = ("explicit", "implicit")


def stiction_mode(contact: Mapping[str, Any]) -> int:
    """``config["contact"]["stiction"]`` as the loop's flag: 0 explicit, 1 implicit."""
    mode = contact.get("stiction", "implicit")
    if mode not in STICTION_MODES:
        raise ValueError(
            f"contact.stiction must be one of {STICTION_MODES}, got {mode!r}"
        )
    return STICTION_MODES.index(mode)


@kernel
def add_ramp_damping(damp, i, v_t, f_n, p, inv_v0, tx, ty, rx, ry):
    """For an outline point on Eq. (23)'s stiction ramp (slope c, F_N = ``f_n``,
    tangent t, arm r from link i's centre): damp[i] += c a aᵀ with
    a = (t_x, t_y, r × t), as (xx, xy, xω, yy, yω, ωω) (the ``implicit`` step)."""
    cp = friction_slope_eq23(abs(v_t), p.mu_s * f_n, p.v0, inv_v0)
    if cp > 0.0:
        aw = rx * ty - ry * tx
        damp[i, 0] += cp * tx * tx
        damp[i, 1] += cp * tx * ty
        damp[i, 2] += cp * tx * aw
        damp[i, 3] += cp * ty * ty
        damp[i, 4] += cp * ty * aw
        damp[i, 5] += cp * aw * aw


@kernel
def _link_jacobian(i, j, n, kl, cs):
    """Column j of A_i: d(v_x, v_y, ω) of link i per q̇_j, q = [θ, p_x, p_y]."""
    if j < n:
        return -kl[i, j] * cs[1, j], kl[i, j] * cs[0, j], 1.0 if i == j else 0.0
    if j == n:
        return 1.0, 0.0, 0.0
    return 0.0, 1.0, 0.0


@kernel
def add_stiction_damping(mm, cs, kl, damp, h):
    """mm += h Σ_i A_iᵀ C_i A_i: the ``implicit`` stiction step (module docstring).

    mm : (n+2, n+2) mass matrix (:func:`shcsnake.dynamics.mass_system`); cs : (2, n)
    cos θ, sin θ; kl : (n, n) KL; damp : (n, 6) the C_i of the wall kernels
    (:func:`shcsnake.contact.wall_forces`); h : the step (s). Links without ramp
    points add nothing.
    """
    n = kl.shape[0]
    for i in range(n):
        cxx = damp[i, 0]
        cxy = damp[i, 1]
        cxw = damp[i, 2]
        cyy = damp[i, 3]
        cyw = damp[i, 4]
        cww = damp[i, 5]
        if cxx == 0.0 and cyy == 0.0 and cww == 0.0:
            continue
        for j in range(n + 2):
            ax, ay, aw = _link_jacobian(i, j, n, kl, cs)
            bx = h * (cxx * ax + cxy * ay + cxw * aw)
            by = h * (cxy * ax + cyy * ay + cyw * aw)
            bw = h * (cxw * ax + cyw * ay + cww * aw)
            for k in range(j + 1):  # symmetric: the lower triangle, mirrored
                gx, gy, gw = _link_jacobian(i, k, n, kl, cs)
                d = bx * gx + by * gy + bw * gw
                mm[j, k] += d
                if k != j:
                    mm[k, j] += d


# --------------------------------------------------------------------------- NumPy


def ramp_damping_numpy(cp, tx, ty, rx, ry):
    """Reference of :func:`add_ramp_damping` summed over one link's points (slopes
    ``cp``, 0 off the ramp): its (6,) row (xx, xy, xω, yy, yω, ωω) of ``damp``."""
    aw = rx * ty - ry * tx
    pairs = ((tx, tx), (tx, ty), (tx, aw), (ty, ty), (ty, aw), (aw, aw))
    return np.array([(cp * u * w).sum() for u, w in pairs])


def stiction_damping_numpy(theta, kl, damp, h):
    """Reference of :func:`add_stiction_damping`: h Σ_i A_iᵀ C_i A_i, (n+2, n+2)."""
    theta, kl, damp = (np.asarray(a, dtype=np.float64) for a in (theta, kl, damp))
    n = theta.size
    out = np.zeros((n + 2, n + 2))
    for i in range(n):
        a = np.zeros((3, n + 2))
        a[0, :n] = -kl[i] * np.sin(theta)
        a[1, :n] = kl[i] * np.cos(theta)
        a[2, i] = 1.0
        a[0, n] = a[1, n + 1] = 1.0
        xx, xy, xw, yy, yw, ww = damp[i]
        c = np.array([[xx, xy, xw], [xy, yy, yw], [xw, yw, ww]])
        out += h * fixed_matmul(fixed_matmul(a.T, c), a)
    return out
