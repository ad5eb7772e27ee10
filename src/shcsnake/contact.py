"""Wall contact: penalty normal force and friction with stiction (§2.3.2, Eq. (23)).

Each link i is a 2 l_i × 2 e1 rectangle in plan view (SPEC §1), centred on its CM and
with long axis t_i = (cos θ_i, sin θ_i). Its outline is sampled every ``dx_segment``
(§2.3.2; SPEC §4 sets 0.01 m). Each point p with velocity v_p = v_c + θ̇ ẑ × r
(r = p − r_c) that lies inside an obstacle (y < y_lower(x) or y > y_upper(x)) feels

* the normal force F_N = max(0, k_wall d_N + c_wall v_N) · Δs along the inward wall
  normal n (Δs: see *Force factor* below). Here d_N > 0 is the penetration along the nearest wall segment's normal
  and v_N = −v_p · n is the penetration rate (positive moving deeper).
* the friction of Eq. (23) along the segment tangent t, *opposing* the tangential
  velocity v_T = v_p · t (SPEC §4). With F_S = μ_s F_N and F_C = μ_k F_N,
  |F_t| = (|v_T|/v0) F_S for |v_T| ≤ v0, F_S − (|v_T| − v0)/(v1 − v0) (F_S − F_C) for
  v0 < |v_T| < v1, and F_C for |v_T| ≥ v1.

The kernel sums these forces per link and also sums their moments about the link CM,
τ = r × F (z-component).

Point sampling
    Each side of the rectangle is split into ``ceil(side / dx_segment)`` equal intervals
    (spacing h ≤ dx_segment). The points are the interval ends, corners included once.
    They run counter-clockwise from the body-frame corner (−l, −e1). A point stands for
    the outline length Δs around it: h on a side and the mean of the two spacings at a
    corner. With the default geometry (2l = 0.18, 0.22 m; 2e1 = 0.18 m;
    dx_segment = 0.01 m) every spacing equals dx_segment, so Δs = dx_segment exactly
    as in §2.3.2. The Δs add up to the perimeter, so the force per unit length of
    outline does not depend on dx_segment (SPEC §4).
Force factor (a reading, SPEC §10)
    §2.3.2 writes "points spaced dx_segment = 0.001 m apart" and "F_N = (k_wall·d_N +
    c_wall·v_N)·dx_segment", while Table 3 gives "dx_segment 0.01 m". With
    ``force_factor = "spacing"`` (SPEC's default) the factor is each point's Δs, i.e.
    a force per unit length of outline. With a number the factor is that length for
    every point whatever the spacing: ``dx_segment = 0.001`` with ``force_factor =
    0.01`` reads the text and Table 3 literally (walls 10× stiffer per length).
Nearest segment
    The candidates are the segment under the point (found by bisection on the wall x,
    or by one step from the previous point's segment) and its two neighbours. Past
    the wall ends the candidates are the flat extensions, treated as rays. The
    nearest by Euclidean distance wins. Distances to a clamped end are measured to
    the vertex itself, so segments that share the nearest vertex tie exactly; such a
    tie (a point under a valley vertex) goes to the larger d_N, then to the segment
    under the point. A neighbour is skipped when its x-gap alone is already farther.
    d_N is the signed distance to the winner's line, and a point with d_N ≤ 0 exerts
    no force. Each wall is tested on its own.
Contact count
    The kernel returns the number of points with d_N > 0, whether or not the damping
    clips F_N to zero, and writes each link's share. The caller sets z_T = 1 when it
    is positive.
Sensors
    What a controller senses of the walls is one :class:`Sensors` record, written by
    :func:`sense` after each step and read by the family's ``advance`` on the next:
    z_T, and per link whether it touched and the contact force on it.
Fast bound
    Each link's axis-aligned bounding box is tested against the highest lower-wall
    point and the lowest upper-wall point over its x-interval (found by bisection plus
    a short scan). A link that cannot reach a wall costs about 40 ns. Within a link, a
    point beyond that bound skips the wall lookup, and because a point's height is
    affine along a side, the run of such points at either end of a side is not
    visited at all (:func:`_side_span`, with a margin far above rounding).

Stiction update (``contact.stiction``, a reading of §3.2)
    Eq. (23)'s ramp |F_t| = (|v_T|/v0) F_S has the slope c = μ_s F_N / v0 (800 F_N
    N s/m with Table 3's values), a viscous damper far too stiff for an explicit
    1 ms step: a stuck point's tangential force flips sign from step to step (the
    paper's "frictional forces are overestimated such that the robot slows
    abruptly", §3.2). ``explicit`` (SPEC's first choice) evaluates Eq. (23) at the
    step's velocity. ``implicit`` (the default: it converges in time) keeps that force and also returns, per link, the
    damping matrix of the ramp points, C_i = Σ_p c_p a_p a_pᵀ with
    a_p = (t_x, t_y, r_x t_y − r_y t_x) (so v_T = a_p · (v_x, v_y, ω) and the point's
    force and moment are −c_p v_T a_p). :func:`add_stiction_damping` adds
    h Σ_i A_iᵀ C_i A_i to the mass matrix (A_i: link i's (v_x, v_y, ω) per q̇), so the
    step solves (M + h D) Δq̇ = h f(q̇): a linearised backward-Euler step of the
    ramp (Eq. 23 is linear there, so it is the exact backward-Euler step of the
    ramp with F_N and t frozen over the step). For one point the effective mass is
    the inverse of w = a_pᵀ A M⁻¹ Aᵀ a_p, the tangential velocity change per unit
    tangential impulse at the point; for a lone rigid link 1/w = 1 / (1/m + (r × t)²/J).
    Its tangential velocity then relaxes by 1/(1 + h c w) per step instead of
    (1 − h c w): no overshoot, no sign change, whatever c. A stuck point under a
    steady push P creeps at P/c as with fine steps (the force is f at q̇, unchanged).
    The blend and Coulomb parts (|v_T| > v0) stay explicit (the blend's slope is
    negative). As h → 0 both forms converge to the same motion.

Notes
-----
Benchmarks (``benchmarks/bench_contact.py``, one core, numba 0.68, called from jitted
code). A 6-link robot pressed flat 0.5 mm into the wall of a 0.25 m straight channel
(118 contact points) takes ≈ 2.0 µs per call. Resting on a wall of seeded uneven
channel 0 (12–15 points) it takes ≈ 1.1–1.2 µs, and free in a 0.7 m channel ≈ 0.1 µs.
A call from Python adds ≈ 1 µs of dispatch. The NumPy reference takes ≈ 1 ms.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any, NamedTuple

import numba
import numpy as np
from numba import types
from numba.extending import overload
from numpy.typing import NDArray

from shcsnake._fixed import fixed_matmul
from shcsnake._jit import kernel

__all__ = [
    "ContactForces",
    "ContactParams",
    "Sensors",
    "NO_PARTS",
    "N_PARTS",
    "add_point_energy",
    "add_ramp_damping",
    "add_stiction_damping",
    "clear_outputs",
    "contact_forces",
    "contact_forces_numpy",
    "feel",
    "friction_eq23",
    "friction_eq23_numpy",
    "friction_slope_eq23",
    "friction_slope_eq23_numpy",
    "init_sensors",
    "init_sensors_numpy",
    "link_contact_forces",
    "link_outline",
    "wall_forces",
    "wall_forces_numpy",
    "pack",
    "point_energy_numpy",
    "register_walls",
    "sense",
    "sense_numpy",
    "stiction_damping_numpy",
    "store_point_energy",
    "stiction_mode",
]

#: ``contact.stiction``: how the Eq. (23) ramp enters the step (module docstring).
STICTION_MODES = ("explicit", "implicit")

_PAD = 1e-9  # m, widens the bounding box against rounding


class ContactForces(NamedTuple):
    """Per-link contact load. fx, fy : (n,) N; tau : (n,) N m about the link CM."""

    fx: np.ndarray
    fy: np.ndarray
    tau: np.ndarray
    n_contact: int


class Sensors(NamedTuple):
    """What the controller senses of the walls, from the last finished step.

    Every field is a float64 array, written in place by :func:`sense`
    (:func:`init_sensors` makes a blank record: nothing touched).
    """

    z_t: NDArray[np.float64]  # (1,) z_T: 1 if any link touched a wall, else 0
    touch: NDArray[np.float64]  # (n,) 1 if link i touched a wall, else 0
    fx: NDArray[np.float64]  # (n,) contact force on link i, last sub-step (N)
    fy: NDArray[np.float64]


class ContactParams(NamedTuple):
    """Wall contact (§2.3.2, Eq. 23, Table 3); built by :func:`pack`."""

    k_wall: float  # N/m (per unit length of outline under the "spacing" factor)
    c_wall: float  # N s/m
    mu_s: float  # static friction coefficient
    mu_k: float  # kinetic friction coefficient
    v0: float  # m/s, speed of maximum static friction
    v1: float  # m/s, speed from which friction is kinetic only
    dx_segment: float  # m, spacing of the outline points
    force_factor: float  # m, the factor in F_N; 0 means each point's Δs ("spacing")


def pack(contact: Mapping[str, Any]) -> ContactParams:
    """:class:`ContactParams` from ``config["contact"]``, validated.

    ``force_factor`` is ``"spacing"`` (or absent: SPEC's force per unit length) or a
    length in m (see the module docstring).
    """
    try:
        values = {k: contact[k] for k in ContactParams._fields if k != "force_factor"}
    except KeyError as exc:
        raise ValueError(f"contact config lacks key {exc.args[0]!r}") from None
    factor = contact.get("force_factor", "spacing")
    values["force_factor"] = 0.0 if factor == "spacing" else factor
    try:
        p = ContactParams(**{k: float(v) for k, v in values.items()})
    except (TypeError, ValueError):
        raise ValueError(f"contact parameters must be numbers, got {values}") from None
    _validate_params(p)
    return p


def _validate_params(p: ContactParams) -> None:
    if not np.isfinite(np.array(p)).all():
        raise ValueError(f"contact parameters must be finite, got {p}")
    if p.k_wall < 0 or p.c_wall < 0 or p.mu_s < 0 or p.mu_k < 0:
        raise ValueError(f"k_wall, c_wall, mu_s, mu_k must be >= 0, got {p}")
    if not (0 < p.v0 < p.v1):
        raise ValueError(f"need 0 < v0 < v1, got v0={p.v0}, v1={p.v1}")
    if not p.dx_segment > 0:
        raise ValueError(f"dx_segment must be positive, got {p.dx_segment}")
    if p.force_factor < 0:
        raise ValueError(
            f"force_factor must be 'spacing' or >= 0, got {p.force_factor}"
        )


# --------------------------------------------------------------------------- kernel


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

    The slope the ``implicit`` stiction step treats implicitly (module docstring);
    the blend's negative slope and the Coulomb part are left explicit.
    """
    if vt_abs <= v0:
        return f_s * inv_v0
    return 0.0


@kernel
def _n_intervals(side, dx):
    """Number of equal intervals of length <= dx on a side (tolerant to rounding)."""
    r = side / dx
    n = int(math.ceil(r - 1e-9 * max(1.0, r)))
    return max(n, 1)


@kernel
def _bisect(wx, x, lo, hi):
    """Largest k in [lo, hi) with wx[k] <= x, given wx[lo] <= x < wx[hi].

    Index −1 stands for −inf and ``wx.size`` for +inf, so k = −1 means left of the
    first vertex and k = m − 1 right of the last (the flat extensions).
    """
    while hi - lo > 1:
        mid = (lo + hi) >> 1
        if wx[mid] <= x:
            lo = mid
        else:
            hi = mid
    return lo


@kernel
def _locate(wx, x, k, k0, k1):
    """Segment under x, known to lie in [k0, k1]: a neighbour of the previous
    segment k when x has just crossed one vertex (the usual case along an outline
    side), otherwise bisection. k = −2 means no previous segment.
    """
    m = wx.size
    if k >= -1:
        if k + 1 < m and x >= wx[k + 1] and (k + 2 >= m or x < wx[k + 2]):
            return k + 1
        if k >= 0 and x < wx[k] and (k == 0 or x >= wx[k - 1]):
            return k - 1
    return _bisect(wx, x, k0, k1 + 1)


@kernel
def _vertex_pair(j, m):
    """Start and end vertex of segment j; the end rays j = −1, m − 1 have one vertex."""
    if j < 0:
        return 0, 0
    if j >= m - 1:
        return m - 1, m - 1
    return j, j + 1


@kernel
def _seg_geom(j, m, xa, ya, xb, yb):
    """Unit tangent (tx, ty), parameter range [s0, s1] and slope of segment j.

    Points of the segment are a + s t. The flat extension left of the first vertex
    (j = −1) has s in [−inf, 0] and a = b = that vertex. The extension right of the
    last vertex (j = m − 1) has s in [0, inf].
    """
    if j < 0:
        return 1.0, 0.0, -np.inf, 0.0, 0.0
    if j >= m - 1:
        return 1.0, 0.0, 0.0, np.inf, 0.0
    dx = xb - xa
    dy = yb - ya
    L = math.sqrt(dx * dx + dy * dy)
    return dx / L, dy / L, 0.0, L, dy / dx


@kernel
def _seg_d2_dn(px, py, xa, ya, xb, yb, tx, ty, s0, s1, side):
    """Squared distance from p to a segment and penetration d_N along its normal.

    A clamped foot is replaced by the vertex itself, so two segments sharing the
    nearest vertex tie exactly. The inward normal is n = side · (−ty, tx): up for
    the lower wall (side = +1) and down for the upper one (side = −1).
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
def _nearer(j, m, xa, ya, xb, yb, px, py, side, best, d_n, tx, ty):
    """Keep (best d², d_N, tangent) or take segment j's if nearer (tie: larger d_N)."""
    gx, gy, g0, g1, _ = _seg_geom(j, m, xa, ya, xb, yb)
    d2, dn2 = _seg_d2_dn(px, py, xa, ya, xb, yb, gx, gy, g0, g1, side)
    if d2 < best or (d2 == best and dn2 > d_n):
        return d2, dn2, gx, gy
    return best, d_n, tx, ty


@kernel
def _point_force(d_n, tx, ty, vx, vy, ds, side, p, inv_v0, inv_dv):
    """Normal force plus Eq. (23) friction on one outline point (§2.3.2, SPEC §4).

    F_N = max(0, k_wall d_N + c_wall v_N) · ds along n, and friction along t opposing
    v_T. The reciprocals 1/v0 and 1/(v1 − v0) are hoisted by the caller.
    Returns (F_x, F_y); :func:`_point_load` also returns F_N, v_T and F_t.
    """
    f_x, f_y, _, _, _ = _point_load(d_n, tx, ty, vx, vy, ds, side, p, inv_v0, inv_dv)
    return f_x, f_y


@kernel
def _point_load(d_n, tx, ty, vx, vy, ds, side, p, inv_v0, inv_dv):
    """:func:`_point_force` and the point's F_N (N), v_T (m/s) and signed friction
    F_t (N, along t)."""
    nx = -side * ty
    ny = side * tx
    v_n = -(vx * nx + vy * ny)
    f_n = p.k_wall * d_n + p.c_wall * v_n
    if f_n < 0.0:
        f_n = 0.0
    f_n *= ds
    v_t = vx * tx + vy * ty
    va = abs(v_t)
    f_t = friction_eq23(va, p.mu_s * f_n, p.mu_k * f_n, p.v0, p.v1, inv_v0, inv_dv)
    if v_t > 0.0:
        f_t = -f_t
    elif v_t == 0.0:
        f_t = 0.0
    return f_n * nx + f_t * tx, f_n * ny + f_t * ty, f_n, v_t, f_t


#: The columns of a link's row of ``load`` (:func:`add_point_energy`).
N_PARTS = 10
#: A link's contact load parts before any point touches (:func:`add_point_energy`).
NO_PARTS = (0.0,) * N_PARTS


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


@kernel
def _side(side, l, e1, n_l, n_s, h_l, h_s):
    """Side ``side`` of the outline: start corner, step per point, points, spacing.

    Counter-clockwise from the body-frame corner (−l, −e1).
    """
    if side == 0:
        return -l, -e1, 2.0 * l / n_l, 0.0, n_l, h_l
    if side == 1:
        return l, -e1, 0.0, 2.0 * e1 / n_s, n_s, h_s
    if side == 2:
        return l, e1, -2.0 * l / n_l, 0.0, n_l, h_l
    return -l, e1, 0.0, -2.0 * e1 / n_s, n_s, h_s


@kernel
def _side_span(a1, b1, sa, sb, ns, c, s, yc, bound, sgn):
    """Points j0 ≤ j < j1 of a side that may lie short of the wall's extreme ``bound``.

    A point's height y_c + (a1 + j sa) s + (b1 + j sb) c is affine in j, so the points
    that are beyond the bound by more than _PAD (far more than rounding) form a prefix
    or a suffix of the side: they are skipped, exactly as the per-point test would
    skip them. A non-finite state keeps the whole side.
    """
    g0 = sgn * (bound - (yc + (a1 * s + b1 * c)))  # > 0: point 0 is short of it
    dg = -sgn * (sa * s + sb * c)  # its change per point
    if g0 != g0 or dg != dg:
        return 0, ns
    if dg > 0.0:  # points short of the bound from j > t on
        t = (-_PAD - g0) / dg
        if t < 0.0:
            return 0, ns
        if t >= ns:
            return ns, ns
        return int(t), ns
    if dg < 0.0:  # up to j < t
        t = (-_PAD - g0) / dg
        if t <= 0.0:
            return 0, 0
        if t >= ns:
            return 0, ns
        return 0, int(t) + 1
    if g0 > -_PAD:
        return 0, ns
    return 0, 0


@kernel
def _wall_at(k, m, x, wx, wy):
    """Wall ordinate at x on segment k (flat outside the vertices, like np.interp)."""
    if k < 0:
        return wy[0]
    if k >= m - 1:
        return wy[m - 1]
    slope = (wy[k + 1] - wy[k]) / (wx[k + 1] - wx[k])
    return slope * (x - wx[k]) + wy[k]


@kernel
def contact_forces(
    xc,
    yc,
    theta,
    vxc,
    vyc,
    thetad,
    half_length,
    half_width,
    wall_x,
    wall_lo,
    wall_hi,
    params,
    fx,
    fy,
    tau,
    counts,
    damp=None,
    load=None,
):
    """Wall contact force and moment on every link (§2.3.2, Eq. (23), SPEC §4).

    Allocation-free; skips validation. See the module docstring for the model.

    Parameters
    ----------
    xc, yc : (n,) float64, m
        Link CM positions.
    theta : (n,) float64, rad
        Absolute link angles.
    vxc, vyc : (n,) float64, m/s
        Link CM velocities.
    thetad : (n,) float64, rad/s
        Link angular velocities.
    half_length : (n,) float64, m
        Link half-lengths l_i.
    half_width : float, m
        e1; each link is a 2 l_i × 2 e1 rectangle.
    wall_x, wall_lo, wall_hi : (m,) float64, m
        :class:`shcsnake.channels.Walls` arrays; ``m == 0`` is open water.
    params : ContactParams
        See :func:`pack`.
    fx, fy, tau : (n,) float64, out
        Overwritten with the total contact force (N) and its moment about the link
        CM (N m, z-component of r × F).
    counts : (n,) float64, out
        Overwritten with each link's number of outline points in contact.
    damp : (n, 6) float64, out, optional
        The ``implicit`` stiction step's damping matrix C_i of each link's ramp
        points (module docstring), entries (xx, xy, xω, yy, yω, ωω) in N s/m, N s,
        N m s. Omitted (None, the ``explicit`` step), this kernel is compiled
        without it.
    load : (n, N_PARTS) float64, out, optional
        Each link's contact load split for the energy accounts
        (:func:`add_point_energy`), written for the links with points in contact
        (``counts`` > 0) and left as it was for the others (so open water costs
        nothing); omitted (None), compiled without it.

    Returns
    -------
    int
        Number of outline points in contact (d_N > 0).
    """
    n = xc.size
    clear_outputs(fx, fy, tau, counts, damp)
    if wall_x.size == 0:
        return 0
    inv_v0 = 1.0 / params.v0
    inv_dv = 1.0 / (params.v1 - params.v0)
    count = 0
    for i in range(n):
        l = half_length[i]
        c = math.cos(theta[i])
        s = math.sin(theta[i])
        k0, k1, lo_max, hi_min = _reach(
            xc[i], l, half_width, c, s, wall_x, wall_lo, wall_hi
        )
        ey = l * abs(s) + half_width * abs(c) + _PAD
        f_x = 0.0
        f_y = 0.0
        t_z = 0.0
        n_i = 0
        parts = NO_PARTS  # the energy accounts' split, with ``load``
        if yc[i] - ey < lo_max:  # the lower wall is within reach
            f_x, f_y, t_z, cnt, parts = _wall_contact(
                xc[i], yc[i], vxc[i], vyc[i], thetad[i], l, half_width, c, s,
                wall_x, wall_lo, 1.0, lo_max, k0, k1, params, inv_v0, inv_dv,
                f_x, f_y, t_z, damp, i, load, parts,
            )  # fmt: skip
            n_i += cnt
        if yc[i] + ey > hi_min:  # the upper wall
            f_x, f_y, t_z, cnt, parts = _wall_contact(
                xc[i], yc[i], vxc[i], vyc[i], thetad[i], l, half_width, c, s,
                wall_x, wall_hi, -1.0, hi_min, k0, k1, params, inv_v0, inv_dv,
                f_x, f_y, t_z, damp, i, load, parts,
            )  # fmt: skip
            n_i += cnt
        if load is not None and n_i > 0:
            store_point_energy(load, i, parts)
        fx[i] = f_x
        fy[i] = f_y
        tau[i] = t_z
        counts[i] = n_i
        count += n_i
    return count


@numba.njit(cache=True)
def init_sensors(n):
    """A blank :class:`Sensors` record for ``n`` links (nothing touched yet)."""
    return Sensors(np.zeros(1), np.zeros(n), np.zeros(n), np.zeros(n))


@kernel
def feel(counts, touch):
    """Mark the links with points in contact (``counts``, one sub-step) in ``touch``."""
    for i in range(counts.size):
        if counts[i] > 0.0:
            touch[i] = 1.0


@kernel
def sense(sensors, touch, fx, fy):
    """Write the step's :class:`Sensors` (z_T, per-link touch and contact force from
    ``touch``, ``fx``, ``fy``) and clear ``touch`` for the next step."""
    z_t = 0.0
    for i in range(touch.size):
        sensors.touch[i] = touch[i]
        sensors.fx[i] = fx[i]
        sensors.fy[i] = fy[i]
        if touch[i] > 0.0:
            z_t = 1.0
        touch[i] = 0.0
    sensors.z_t[0] = z_t


@kernel
def _reach(x, l, e1, c, s, wall_x, wall_lo, wall_hi):
    """The fast bound of one link: its bounding box's span of wall segments [k0, k1]
    and the highest lower-wall and lowest upper-wall point over it."""
    m = wall_x.size
    ex = l * abs(c) + e1 * abs(s) + _PAD
    x0 = x - ex
    x1 = x + ex
    k0 = _bisect(wall_x, x0, -1, m)
    k1 = _bisect(wall_x, x1, k0, m)
    lo_max = max(_wall_at(k0, m, x0, wall_x, wall_lo),
                 _wall_at(k1, m, x1, wall_x, wall_lo))  # fmt: skip
    hi_min = min(_wall_at(k0, m, x0, wall_x, wall_hi),
                 _wall_at(k1, m, x1, wall_x, wall_hi))  # fmt: skip
    for j in range(k0 + 1, k1 + 1):
        lo_max = max(lo_max, wall_lo[j])
        hi_min = min(hi_min, wall_hi[j])
    return k0, k1, lo_max, hi_min


@kernel
def _nearest(px, py, kc, m, xa, ya, xb, yb, tx, ty, s0, s1, sgn, wall_x, wy):
    """d_N and tangent of the nearest of segments kc, kc − 1, kc + 1 (ties: larger
    d_N). A neighbour lies beyond a vertex, so its x-gap bounds its distance."""
    best, d_n = _seg_d2_dn(px, py, xa, ya, xb, yb, tx, ty, s0, s1, sgn)
    ntx = tx
    nty = ty
    if kc >= 0 and (px - xa) * (px - xa) <= best:
        ja, jb = _vertex_pair(kc - 1, m)
        best, d_n, ntx, nty = _nearer(
            kc - 1, m, wall_x[ja], wy[ja], wall_x[jb], wy[jb],
            px, py, sgn, best, d_n, ntx, nty,
        )  # fmt: skip
    if kc + 1 <= m - 1 and (xb - px) * (xb - px) <= best:
        ja, jb = _vertex_pair(kc + 1, m)
        best, d_n, ntx, nty = _nearer(
            kc + 1, m, wall_x[ja], wy[ja], wall_x[jb], wy[jb],
            px, py, sgn, best, d_n, ntx, nty,
        )  # fmt: skip
    return d_n, ntx, nty


@kernel
def _wall_contact(  # noqa: PLR0913
    xc, yc, vxc, vyc, om, l, e1, c, s, wall_x, wy, sgn, bound, k0, k1, p,
    inv_v0, inv_dv, f_x, f_y, t_z, damp, i, load, parts,
):  # fmt: skip
    """One link's outline points against one wall (sgn +1 lower, −1 upper).

    Adds each touching point's force and moment to (f_x, f_y, t_z) in outline order;
    returns them, the number of points touching and ``parts``. With ``damp`` (not
    None), adds each ramp point's c a aᵀ to row i (the ``implicit`` stiction step);
    with ``load`` (not None), each point's parts for the energy accounts to ``parts``
    (:func:`add_point_energy`).
    """
    m = wall_x.size
    n_l = _n_intervals(2.0 * l, p.dx_segment)
    n_s = _n_intervals(2.0 * e1, p.dx_segment)
    h_l = 2.0 * l / n_l
    h_s = 2.0 * e1 / n_s
    h_c = 0.5 * (h_l + h_s)
    count = 0
    # segment under the previous point, reused while the points stay on it
    kc = -2
    x_lo = x_hi = xa = ya = xb = yb = tx = ty = s0 = s1 = slope = 0.0
    geom = False
    for side in range(4):
        a1, b1, sa, sb, ns, h = _side(side, l, e1, n_l, n_s, h_l, h_s)
        j0, j1 = _side_span(a1, b1, sa, sb, ns, c, s, yc, bound, sgn)
        for j in range(j0, j1):
            a = a1 + j * sa
            b = b1 + j * sb
            rx = a * c - b * s
            ry = a * s + b * c
            py = yc + ry
            if sgn * (bound - py) <= 0.0:  # beyond the wall's extreme
                continue
            px = xc + rx
            if kc == -2 or not (x_lo <= px < x_hi):
                kc = _locate(wall_x, px, kc, k0, k1)
                ia, ib = _vertex_pair(kc, m)
                xa, ya, xb, yb = wall_x[ia], wy[ia], wall_x[ib], wy[ib]
                inner = 0 <= kc < m - 1
                slope = (yb - ya) / (xb - xa) if inner else 0.0
                x_lo = xa if kc >= 0 else -np.inf
                x_hi = xb if kc < m - 1 else np.inf
                geom = False  # tangent computed on the first contact only
            if sgn * (slope * (px - xa) + ya - py) <= 0.0:  # not inside
                continue
            if not geom:
                tx, ty, s0, s1, _ = _seg_geom(kc, m, xa, ya, xb, yb)
                geom = True
            d_n, ntx, nty = _nearest(
                px, py, kc, m, xa, ya, xb, yb, tx, ty, s0, s1, sgn, wall_x, wy
            )
            if not d_n > 0.0:
                continue
            vx = vxc - om * ry
            vy = vyc + om * rx
            if p.force_factor > 0.0:
                ds = p.force_factor
            else:
                ds = h_c if j == 0 else h
            fpx, fpy, f_n, v_t, f_t = _point_load(
                d_n, ntx, nty, vx, vy, ds, sgn, p, inv_v0, inv_dv
            )
            count += 1
            f_x += fpx
            f_y += fpy
            t_z += rx * fpy - ry * fpx
            if damp is not None:
                add_ramp_damping(damp, i, v_t, f_n, p, inv_v0, ntx, nty, rx, ry)
            if load is not None:
                parts = add_point_energy(
                    parts, d_n, ntx, nty, sgn, ds, f_t, v_t, p, rx, ry
                )
    return f_x, f_y, t_z, count, parts


@kernel
def clear_outputs(fx, fy, tau, counts, damp):
    """Zero a contact kernel's per-link outputs (``damp``'s rows too, when given)."""
    for i in range(fx.size):
        fx[i] = 0.0
        fy[i] = 0.0
        tau[i] = 0.0
        counts[i] = 0.0
        if damp is not None:
            for k in range(6):
                damp[i, k] = 0.0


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
    cos θ, sin θ; kl : (n, n) KL; damp : (n, 6) the C_i of :func:`contact_forces`;
    h : the step (s). Links without ramp points add nothing.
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


# ------------------------------------------------- dispatch on the walls' kind

#: Contact kernels (and their NumPy twins) of wall kinds other than the x-monotone
#: :class:`shcsnake.channels.Walls`, by record type (:func:`register_walls`).
_WALL_KINDS: dict[type, Any] = {}


def register_walls(walls_type: type, kernel_fn: Any, twin: Any) -> None:
    """Make ``kernel_fn(xc, yc, theta, vxc, vyc, thetad, half_length, half_width,
    walls, params, fx, fy, tau, counts, damp=None, load=None)`` the contact kernel of
    walls of ``walls_type`` (a NamedTuple; ``twin`` its NumPy reference, same
    arguments): :func:`wall_forces` dispatches on the type at compile time
    (:mod:`shcsnake.polyline` registers its :class:`~shcsnake.polyline.PolyWalls`)."""
    _WALL_KINDS[walls_type] = (kernel_fn, twin)


def wall_forces(xc, yc, theta, vxc, vyc, thetad, half_length, half_width, walls,
                params, fx, fy, tau, counts, damp=None, load=None):  # fmt: skip
    """Contact forces on every link from walls of any registered kind (the overload
    below dispatches on the walls' type in compiled code; the x-monotone
    :class:`shcsnake.channels.Walls` go to :func:`contact_forces`). ``damp``: the
    ``implicit`` stiction step's matrices, ``load``: the energy accounts' split of the
    load (:func:`contact_forces`); a registered kind's kernel takes them as its last
    arguments."""
    kind = _WALL_KINDS.get(type(walls))
    if kind is not None:
        return kind[0](xc, yc, theta, vxc, vyc, thetad, half_length, half_width,
                       walls, params, fx, fy, tau, counts, damp, load)  # fmt: skip
    return contact_forces(xc, yc, theta, vxc, vyc, thetad, half_length, half_width,
                          walls.x, walls.y_lower, walls.y_upper, params, fx, fy, tau,
                          counts, damp, load)  # fmt: skip


def wall_forces_numpy(xc, yc, theta, vxc, vyc, thetad, half_length, half_width,
                      walls, params, fx=None, fy=None, tau=None, counts=None,
                      damp=None, load=None):  # fmt: skip
    """NumPy twin of :func:`wall_forces`: the reference of the walls' kind."""
    kind = _WALL_KINDS.get(type(walls))
    if kind is not None:
        return kind[1](xc, yc, theta, vxc, vyc, thetad, half_length, half_width,
                       walls, params, fx, fy, tau, counts, damp, load)  # fmt: skip
    return contact_forces_numpy(xc, yc, theta, vxc, vyc, thetad, half_length,
                                half_width, walls.x, walls.y_lower, walls.y_upper,
                                params, fx, fy, tau, counts, damp, load)  # fmt: skip


@overload(wall_forces, jit_options={"cache": True, "_nrt": False})
def _wall_forces(xc, yc, theta, vxc, vyc, thetad, half_length, half_width, walls,
                 params, fx, fy, tau, counts, damp=None, load=None):  # fmt: skip
    kind = None
    if isinstance(walls, types.BaseNamedTuple):
        kind = _WALL_KINDS.get(walls.instance_class)
    if kind is not None:
        fn = kind[0]
        return lambda xc, yc, theta, vxc, vyc, thetad, half_length, half_width, \
            walls, params, fx, fy, tau, counts, damp=None, load=None: fn(
                xc, yc, theta, vxc, vyc, thetad, half_length, half_width, walls,
                params, fx, fy, tau, counts, damp, load)  # fmt: skip
    # the x-monotone Walls (x, y_lower, y_upper): today's kernel, bit for bit
    return lambda xc, yc, theta, vxc, vyc, thetad, half_length, half_width, walls, \
        params, fx, fy, tau, counts, damp=None, load=None: contact_forces(
            xc, yc, theta, vxc, vyc, thetad, half_length, half_width, walls.x,
            walls.y_lower, walls.y_upper, params, fx, fy, tau, counts, damp,
            load)  # fmt: skip


# --------------------------------------------------------------------------- wrapper


def link_contact_forces(
    xc, yc, theta, vxc, vyc, thetad, half_length, half_width, walls, params
) -> ContactForces:
    """Validated, allocating front end of :func:`contact_forces`.

    ``walls`` is a :class:`shcsnake.channels.Walls` or ``None`` (open water);
    ``params`` a :class:`ContactParams` or a ``config["contact"]`` mapping.

    >>> from shcsnake.channels import straight_channel
    >>> p = ContactParams(3e4, 500.0, 0.8, 0.6, 1e-3, 2e-3, 0.01, 0.0)
    >>> z = np.zeros(1)
    >>> r = link_contact_forces(z, np.array([-0.061]), z, z, z, z, np.array([0.09]),
    ...                         0.09, straight_channel(0.3), p)
    >>> r.n_contact, round(float(r.fy[0]), 6)  # 19 points 1 mm deep: 19 k d dx
    (19, 5.7)
    """
    arrs = [
        np.ascontiguousarray(a, dtype=np.float64) for a in (xc, yc, theta, vxc, vyc)
    ]
    arrs += [np.ascontiguousarray(a, dtype=np.float64) for a in (thetad, half_length)]
    n = arrs[0].shape
    if len(n) != 1:
        raise ValueError(f"xc must be 1-D, got shape {n}")
    names = ("xc", "yc", "theta", "vxc", "vyc", "thetad", "half_length")
    for name, a in zip(names, arrs, strict=True):
        if a.shape != n:
            raise ValueError(f"{name} must have shape {n}, got {a.shape}")
    if isinstance(params, ContactParams):
        p = params
        _validate_params(p)
    elif isinstance(params, Mapping):
        p = pack(params)
    else:
        raise TypeError(f"params must be ContactParams or a mapping, got {params!r}")
    if walls is None:
        wx = wl = wh = np.empty(0)
    else:
        from shcsnake.channels import validate_walls

        wx, wl, wh = validate_walls(walls)
    out = [np.empty(n) for _ in range(3)]
    count = contact_forces(*arrs, float(half_width), wx, wl, wh, p, *out, np.empty(n))
    return ContactForces(out[0], out[1], out[2], int(count))


# --------------------------------------------------------------------------- NumPy


def stiction_mode(contact: Mapping[str, Any]) -> int:
    """``config["contact"]["stiction"]`` as the loop's flag: 0 explicit, 1 implicit."""
    mode = contact.get("stiction", "implicit")
    if mode not in STICTION_MODES:
        raise ValueError(
            f"contact.stiction must be one of {STICTION_MODES}, got {mode!r}"
        )
    return STICTION_MODES.index(mode)


def friction_slope_eq23_numpy(vt_abs, f_s, v0):
    """Vectorised :func:`friction_slope_eq23`: F_S / v0 on the ramp, else 0."""
    vt_abs, f_s = np.broadcast_arrays(np.asarray(vt_abs), np.asarray(f_s))
    return np.where(vt_abs <= v0, f_s / v0, 0.0)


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


def friction_eq23_numpy(vt_abs, f_s, f_c, v0, v1):
    """Vectorised Eq. (23) magnitude (reference for :func:`friction_eq23`), as printed."""
    vt_abs, f_s, f_c = np.broadcast_arrays(*map(np.asarray, (vt_abs, f_s, f_c)))
    ramp = vt_abs / v0 * f_s
    blend = f_s - (vt_abs - v0) / (v1 - v0) * (f_s - f_c)
    return np.where(vt_abs <= v0, ramp, np.where(vt_abs < v1, blend, f_c))


def link_outline(half_length, half_width, dx_segment, force_factor=0.0):
    """Body-frame outline points of one link and the factor each point's F_N takes.

    Returns ``(a, b, ds)``: (p,) coordinates along the link axis and across it (m)
    and Δs (m), counter-clockwise from corner (−l, −e1), corners once; with
    ``force_factor > 0`` every point's factor is ``force_factor`` instead of its Δs.
    """
    l, e1 = float(half_length), float(half_width)

    def n_int(side):
        r = side / dx_segment
        return max(int(math.ceil(r - 1e-9 * max(1.0, r))), 1)

    n_l, n_s = n_int(2 * l), n_int(2 * e1)
    h_l, h_s = 2 * l / n_l, 2 * e1 / n_s
    sides = [
        (-l, -e1, l, -e1, n_l, h_l),
        (l, -e1, l, e1, n_s, h_s),
        (l, e1, -l, e1, n_l, h_l),
        (-l, e1, -l, -e1, n_s, h_s),
    ]
    a, b, ds = [], [], []
    for a1, b1, a2, b2, ns, h in sides:
        j = np.arange(ns)
        a.append(a1 + j * ((a2 - a1) / ns))
        b.append(b1 + j * ((b2 - b1) / ns))
        w = np.full(ns, h)
        w[0] = 0.5 * (h_l + h_s)
        ds.append(np.full(ns, force_factor) if force_factor > 0 else w)
    return np.concatenate(a), np.concatenate(b), np.concatenate(ds)


def _candidates_numpy(j, px, py, wx, wy, side):
    """Vectorised _seg_d2_dn over candidate segments j (any shape, broadcast)."""
    m = wx.size
    real = (j >= 0) & (j <= m - 2)
    left = j < 0
    ia = np.where(left, 0, np.minimum(j, m - 1))
    ib = np.where(real, np.minimum(j + 1, m - 1), ia)
    ax, ay, bx, by = wx[ia], wy[ia], wx[ib], wy[ib]
    dx, dy = bx - ax, by - ay
    L = np.where(real, np.sqrt(dx * dx + dy * dy), np.inf)
    safe = np.where(real, L, 1.0)
    tx = np.where(real, dx / safe, 1.0)
    ty = np.where(real, dy / safe, 0.0)
    L = np.where(left, 0.0, L)
    s0 = np.where(left, -np.inf, 0.0)
    s = (px - ax) * tx + (py - ay) * ty
    ex = np.where(s <= s0, px - ax, np.where(s >= L, px - bx, px - ax - s * tx))
    ey = np.where(s <= s0, py - ay, np.where(s >= L, py - by, py - ay - s * ty))
    d_n = side * ((px - ax) * ty - (py - ay) * tx)
    return ex * ex + ey * ey, d_n, tx, ty


def _wall_forces_numpy(px, py, vx, vy, ds, wx, wy, side, params):
    """Per-point contact force for points already known to be inside wall ``wy``."""
    k_wall, c_wall, mu_s, mu_k, v0, v1 = params[:6]
    m = wx.size
    k = np.searchsorted(wx, px, side="right") - 1
    cand = np.stack([k, np.maximum(k - 1, -1), np.minimum(k + 1, m - 1)])
    d2, d_n, tx, ty = _candidates_numpy(cand, px, py, wx, wy, side)
    # nearest first, then the larger d_N, then the order k, k-1, k+1
    near = d2 == d2.min(axis=0)
    best = np.argmax(np.where(near, d_n, -np.inf), axis=0)[None, :]
    d_n, tx, ty = (np.take_along_axis(a, best, 0)[0] for a in (d_n, tx, ty))
    nx, ny = -side * ty, side * tx
    hit = d_n > 0
    v_n = -(vx * nx + vy * ny)
    f_n = np.maximum(0.0, k_wall * d_n + c_wall * v_n) * ds * hit
    v_t = vx * tx + vy * ty
    f_t = -np.sign(v_t) * friction_eq23_numpy(
        np.abs(v_t), mu_s * f_n, mu_k * f_n, v0, v1
    )
    slope = friction_slope_eq23_numpy(np.abs(v_t), mu_s * f_n, v0) * (f_n > 0)
    parts = (nx, ny, d_n * hit, f_n, f_t, v_t, ds * hit)
    return f_n * nx + f_t * tx, f_n * ny + f_t * ty, hit, tx, ty, slope, parts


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


def contact_forces_numpy(
    xc,
    yc,
    theta,
    vxc,
    vyc,
    thetad,
    half_length,
    half_width,
    wall_x,
    wall_lo,
    wall_hi,
    params,
    fx=None,
    fy=None,
    tau=None,
    counts=None,
    damp=None,
    load=None,
):
    """Plain NumPy reference of :func:`contact_forces` (no bounds, no early exits).

    Same arguments; ``fx``, ``fy``, ``tau``, ``counts``, ``damp``, ``load`` are
    optional and filled when given.
    Returns ``(fx, fy, tau, count)``. §2.3.2, Eq. (23).
    """
    xc, yc, theta, vxc, vyc, thetad, half_length = (
        np.asarray(a, dtype=np.float64)
        for a in (xc, yc, theta, vxc, vyc, thetad, half_length)
    )
    wall_x, wall_lo, wall_hi = (
        np.asarray(a, dtype=np.float64) for a in (wall_x, wall_lo, wall_hi)
    )
    n = xc.size
    out_x, out_y, out_t, out_n = np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n)
    out_d = np.zeros((n, 6))
    out_e = np.zeros((n, N_PARTS))
    count = 0
    if wall_x.size > 0:
        m = wall_x.size
        for i in range(n):
            a, b, ds = link_outline(
                half_length[i], half_width, params.dx_segment, params.force_factor
            )
            c, s = np.cos(theta[i]), np.sin(theta[i])
            rx, ry = a * c - b * s, a * s + b * c
            px, py = xc[i] + rx, yc[i] + ry
            vx, vy = vxc[i] - thetad[i] * ry, vyc[i] + thetad[i] * rx
            k = np.searchsorted(wall_x, px, side="right") - 1
            kk = np.clip(k, 0, max(m - 2, 0))
            inner = (k >= 0) & (k <= m - 2)

            def wall_at(wy, k=k, kk=kk, inner=inner, px=px):
                if m < 2:
                    return np.full(px.shape, wy[0])
                slope = (wy[kk + 1] - wy[kk]) / (wall_x[kk + 1] - wall_x[kk])
                y = slope * (px - wall_x[kk]) + wy[kk]
                return np.where(inner, y, np.where(k < 0, wy[0], wy[m - 1]))

            in_lo = py < wall_at(wall_lo)
            in_hi = py > wall_at(wall_hi)
            f_px, f_py = np.zeros(px.size), np.zeros(px.size)
            for mask, wy, side in ((in_lo, wall_lo, 1.0), (in_hi, wall_hi, -1.0)):
                if not mask.any():
                    continue
                gx, gy, hit, tx, ty, cp, parts = _wall_forces_numpy(
                    px[mask], py[mask], vx[mask], vy[mask], ds[mask],
                    wall_x, wy, side, params,
                )  # fmt: skip
                f_px[mask], f_py[mask] = gx, gy
                out_e[i] += point_energy_numpy(
                    rx[mask], ry[mask], tx, ty, parts, params
                )
                cp = cp * hit
                aw = rx[mask] * ty - ry[mask] * tx
                for k, (u, w) in enumerate(
                    ((tx, tx), (tx, ty), (tx, aw), (ty, ty), (ty, aw), (aw, aw))
                ):
                    out_d[i, k] += (cp * u * w).sum()
                out_n[i] += int(hit.sum())
                count += int(hit.sum())
            out_x[i] = f_px.sum()
            out_y[i] = f_py.sum()
            out_t[i] = (rx * f_py - ry * f_px).sum()
    pairs = ((fx, out_x), (fy, out_y), (tau, out_t), (counts, out_n), (damp, out_d),
             (load, out_e))  # fmt: skip
    for dst, src in pairs:
        if dst is not None:
            dst[:] = src
    return out_x, out_y, out_t, count


def init_sensors_numpy(n: int) -> Sensors:
    """Reference of :func:`init_sensors`."""
    return Sensors(np.zeros(1), np.zeros(n), np.zeros(n), np.zeros(n))


def sense_numpy(sensors: Sensors, touch, fx, fy) -> None:
    """Reference of :func:`sense` (``touch``: 1 for the links that touched)."""
    sensors.touch[:] = touch
    sensors.fx[:] = fx
    sensors.fy[:] = fy
    sensors.z_t[0] = 1.0 if np.any(touch > 0) else 0.0
