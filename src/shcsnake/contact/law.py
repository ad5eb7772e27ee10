"""The point law: each outline point's normal force and Eq. (23) friction (§2.3.2).

Each outline point p of a link (:mod:`shcsnake.contact.outline`), with velocity
v_p = v_c + θ̇ ẑ × r (r = p − r_c), that lies inside a wall (how the walls find its
nearest segment: :mod:`shcsnake.contact.monotone`, :mod:`shcsnake.contact.polyline`)
feels

* the normal force F_N = max(0, k_wall d_N + c_wall v_N) · Δs along the inward wall
  normal n (Δs: the point's *Force factor*, :mod:`shcsnake.contact.outline`). Here
  d_N > 0 is the penetration along the nearest wall segment's normal and
  v_N = −v_p · n is the penetration rate (positive moving deeper).
* the friction of Eq. (23) along the segment tangent t, *opposing* the tangential
  velocity v_T = v_p · t (SPEC §4). With F_S = μ_s F_N and F_C = μ_k F_N,
  |F_t| = (|v_T|/v0) F_S for |v_T| ≤ v0, F_S − (|v_T| − v0)/(v1 − v0) (F_S − F_C) for
  v0 < |v_T| < v1, and F_C for |v_T| ≥ v1. The stiction ramp's slope F_S / v0
  (:func:`friction_slope_eq23`) is what the ``implicit`` step treats implicitly
  (:mod:`shcsnake.contact.stiction`).

With ``load``, each touching point's load is also split for :mod:`shcsnake.energy`
(:func:`add_point_energy`).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from shcsnake._jit import kernel
from shcsnake.contact.records import ContactParams

__all__ = [
    "NO_PARTS",
    "N_PARTS",
    "PointLaw",
    "add_point_energy",
    "friction_eq23",
    "friction_eq23_numpy",
    "friction_slope_eq23",
    "friction_slope_eq23_numpy",
    "point_energy_numpy",
    "point_law",
    "point_load",
    "point_load_numpy",
    "seg_d2_dn",
    "store_point_energy",
]

#: The columns of a link's row of ``load`` (:func:`add_point_energy`).
N_PARTS = 10
#: A link's contact load parts before any point touches (:func:`add_point_energy`).
NO_PARTS = (0.0,) * N_PARTS


class PointLaw(NamedTuple):
    """:class:`ContactParams` and Eq. (23)'s reciprocals 1/v0 and 1/(v1 − v0),
    hoisted out of the point loop (:func:`point_law`, once per kernel call)."""

    p: ContactParams
    inv_v0: float
    inv_dv: float


@kernel
def point_law(p):
    """The :class:`PointLaw` of ``p`` (a :class:`ContactParams`)."""
    return PointLaw(p, 1.0 / p.v0, 1.0 / (p.v1 - p.v0))


@kernel
def friction_eq23(vt_abs, f_s, f_c, v0, v1, inv_v0, inv_dv):
    """Magnitude of the friction force of Eq. (23) at tangential speed ``vt_abs``.

    Linear ramp to the stiction force ``f_s`` at ``v0``, linear blend to the Coulomb
    force ``f_c`` at ``v1``, then constant (Marques et al. 2016). ``inv_v0`` = 1/v0 and
    ``inv_dv`` = 1/(v1 − v0) are hoisted by the caller. The direction opposes the
    tangential velocity (SPEC §4) and is applied by the caller.
    """
    if vt_abs <= v0:
        return vt_abs * inv_v0 * f_s
    if vt_abs < v1:
        return f_s - (vt_abs - v0) * inv_dv * (f_s - f_c)
    return f_c


@kernel
def friction_slope_eq23(vt_abs, f_s, v0, inv_v0):
    """d|F_t|/d|v_T| of Eq. (23) on its stiction ramp, F_S / v0 (N s/m), else 0.

    The slope the ``implicit`` stiction step treats implicitly
    (:mod:`shcsnake.contact.stiction`); the blend's negative slope and the Coulomb
    part are left explicit.
    """
    if vt_abs <= v0:
        return f_s * inv_v0
    return 0.0


@kernel
def seg_d2_dn(px, py, xa, ya, xb, yb, tx, ty, s0, s1, side):
    """Squared distance from p to a segment and penetration d_N along its normal.

    Points of the segment are a + s t for s in [s0, s1]. A clamped foot is replaced
    by the vertex itself, so two segments sharing the nearest vertex tie exactly. The
    inward normal is n = side · (−ty, tx): up for the lower x-monotone wall and every
    polyline (side = +1), down for the upper x-monotone wall (side = −1).
    """
    s = (px - xa) * tx + (py - ya) * ty
    if s <= s0:
        ex = px - xa
        ey = py - ya
    elif s >= s1:
        ex = px - xb
        ey = py - yb
    else:
        ex = px - xa - s * tx
        ey = py - ya - s * ty
    d_n = side * ((px - xa) * ty - (py - ya) * tx)
    return ex * ex + ey * ey, d_n


@kernel
def point_load(d_n, tx, ty, vx, vy, ds, side, law):
    """Normal force plus Eq. (23) friction on one outline point (§2.3.2, SPEC §4).

    F_N = max(0, k_wall d_N + c_wall v_N) · ds along n = side (−t_y, t_x), and
    friction along t opposing v_T. Returns (F_x, F_y), F_N (N), v_T (m/s) and the
    signed friction F_t (N, along t).
    """
    p = law.p
    nx = -side * ty
    ny = side * tx
    v_n = -(vx * nx + vy * ny)
    f_n = p.k_wall * d_n + p.c_wall * v_n
    if f_n < 0.0:
        f_n = 0.0
    f_n *= ds
    v_t = vx * tx + vy * ty
    va = abs(v_t)
    f_t = friction_eq23(
        va, p.mu_s * f_n, p.mu_k * f_n, p.v0, p.v1, law.inv_v0, law.inv_dv
    )
    if v_t > 0.0:
        f_t = -f_t
    elif v_t == 0.0:
        f_t = 0.0
    return f_n * nx + f_t * tx, f_n * ny + f_t * ty, f_n, v_t, f_t


@kernel
def add_point_energy(parts, d_n, tx, ty, side, ds, f_t, v_t, p, rx, ry):
    """``parts`` plus one touching point's load, split for the energy accounts.

    ``parts`` (10-tuple, from :data:`NO_PARTS`), per link, each as (F_x, F_y, τ)
    about the link CM: 0–2 the spring part k_wall d_N Δs n of F_N, 3–5 the friction
    F_t t on Eq. (23)'s stiction ramp (|v_T| ≤ v0), 6–8 the friction off it (blend
    and Coulomb); 9 the elastic energy ½ k_wall d_N² Δs (J). The rest of the link's
    contact load is the walls' damping, (F_N − k_wall d_N Δs) n, which is
    −k_wall d_N Δs n where the damping clips F_N to 0 (the wall cannot pull: the
    spring stays ideal and the damping absorbs what it would return);
    :func:`shcsnake.energy.step_work` takes it as the contact load less these parts.
    The kernels keep the tuple in registers over a link's points and write it to the
    link's ``load`` row once (:func:`store_point_energy`).
    """
    f_s = p.k_wall * d_n * ds
    sx = -side * ty * f_s  # f_s n, n = side (−t_y, t_x)
    sy = side * tx * f_s
    fx = f_t * tx
    fy = f_t * ty
    ft = rx * fy - ry * fx
    # on the ramp or off it, without a branch (which way a point goes is not
    # predictable)
    r = 1.0 if abs(v_t) <= p.v0 else 0.0
    k = 1.0 - r
    return (
        parts[0] + sx, parts[1] + sy, parts[2] + (rx * sy - ry * sx),
        parts[3] + r * fx, parts[4] + r * fy, parts[5] + r * ft,
        parts[6] + k * fx, parts[7] + k * fy, parts[8] + k * ft,
        parts[9] + 0.5 * f_s * d_n,
    )  # fmt: skip


@kernel
def store_point_energy(load, i, parts):
    """Write a link's accumulated parts (:func:`add_point_energy`) into ``load[i]``."""
    for k in range(N_PARTS):
        load[i, k] = parts[k]


# --------------------------------------------------------------------------- NumPy


def friction_eq23_numpy(vt_abs, f_s, f_c, v0, v1):
    """Vectorised Eq. (23) magnitude (reference for :func:`friction_eq23`), as printed."""
    vt_abs, f_s, f_c = np.broadcast_arrays(*map(np.asarray, (vt_abs, f_s, f_c)))
    ramp = vt_abs / v0 * f_s
    blend = f_s - (vt_abs - v0) / (v1 - v0) * (f_s - f_c)
    return np.where(vt_abs <= v0, ramp, np.where(vt_abs < v1, blend, f_c))


def friction_slope_eq23_numpy(vt_abs, f_s, v0):
    """Vectorised :func:`friction_slope_eq23`: F_S / v0 on the ramp, else 0."""
    vt_abs, f_s = np.broadcast_arrays(np.asarray(vt_abs), np.asarray(f_s))
    return np.where(vt_abs <= v0, f_s / v0, 0.0)


def point_load_numpy(d_n, tx, ty, vx, vy, ds, side, hit, params):
    """Vectorised :func:`point_load` for points with penetration ``d_n`` along
    tangents (tx, ty), where ``hit`` (0 elsewhere). Returns the force (g_x, g_y),
    the ramp's slope c (:func:`shcsnake.contact.stiction.friction_slope_eq23`, 0 off
    it) and the parts (n_x, n_y, d_N, F_N, F_t, v_T, Δs) of
    :func:`point_energy_numpy`."""
    k_wall, c_wall, mu_s, mu_k, v0, v1 = params[:6]
    nx, ny = -side * ty, side * tx
    v_n = -(vx * nx + vy * ny)
    f_n = np.maximum(0.0, k_wall * d_n + c_wall * v_n) * ds * hit
    v_t = vx * tx + vy * ty
    f_t = -np.sign(v_t) * friction_eq23_numpy(
        np.abs(v_t), mu_s * f_n, mu_k * f_n, v0, v1
    )
    slope = friction_slope_eq23_numpy(np.abs(v_t), mu_s * f_n, v0) * hit
    parts = (nx, ny, d_n * hit, f_n, f_t, v_t, ds * hit)
    return f_n * nx + f_t * tx, f_n * ny + f_t * ty, slope, parts


def point_energy_numpy(rx, ry, tx, ty, parts, params):
    """Reference of :func:`add_point_energy`, summed over one link's points: the
    (N_PARTS,) row of ``load``. ``parts`` = (nx, ny, d_N, F_N, F_t, v_T, Δs) per
    point (0 where a point does not touch)."""
    nx, ny, d_n, f_n, f_t, v_t, ds = parts
    f_s = params.k_wall * d_n * ds
    ramp = np.abs(v_t) <= params.v0
    rows = []
    for mag, ex, ey in ((f_s, nx, ny), (f_t * ramp, tx, ty), (f_t * ~ramp, tx, ty)):
        gx, gy = mag * ex, mag * ey
        rows += [gx.sum(), gy.sum(), (rx * gy - ry * gx).sum()]
    return np.array(rows + [(0.5 * f_s * d_n).sum()])
