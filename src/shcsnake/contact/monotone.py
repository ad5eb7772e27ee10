"""x-monotone walls: a lower and an upper wall over strictly increasing x.

The walls of :class:`shcsnake.channels.Walls` (``x``, ``y_lower``, ``y_upper``). An
outline point (:mod:`shcsnake.contact.outline`) lies inside a wall when
y < y_lower(x) or y > y_upper(x); it then takes the point law
(:mod:`shcsnake.contact.law`) along its nearest wall segment.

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
Fast bound
    Each link's axis-aligned bounding box is tested against the highest lower-wall
    point and the lowest upper-wall point over its x-interval (found by bisection plus
    a short scan). A link that cannot reach a wall costs about 40 ns. Within a link, a
    point beyond that bound skips the wall lookup, and because a point's height is
    affine along a side, the run of such points at either end of a side is not
    visited at all (:func:`_side_span`, with a margin far above rounding).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import NamedTuple

import numpy as np

from shcsnake._jit import kernel
from shcsnake.contact.law import (
    N_PARTS,
    NO_PARTS,
    point_energy_numpy,
    point_law,
    point_load_numpy,
    seg_d2_dn,
)
from shcsnake.contact.outline import (
    Load,
    add_point,
    as_float_arrays,
    clear_outputs,
    fill_numpy,
    link_points_numpy,
    link_pose,
    outline_point,
    outline_side,
    point_ds,
    store_link,
)
from shcsnake.contact.records import ContactForces, ContactParams, pack, validate_params
from shcsnake.contact.stiction import ramp_damping_numpy

__all__ = [
    "WallSide",
    "link_contact_forces",
    "monotone_wall_forces",
    "monotone_wall_forces_numpy",
]

_PAD = 1e-9  # m, widens the bounding box against rounding


class WallSide(NamedTuple):
    """One x-monotone wall as one link's point loop reads it (built per link)."""

    x: np.ndarray  # (m,) the walls' x
    y: np.ndarray  # (m,) this wall's y
    sgn: float  # +1 the lower wall (inward normal up), −1 the upper one
    bound: float  # the wall's extreme over the link's x-interval (:func:`_reach`)
    k0: int  # the span of segments under the link's box
    k1: int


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
def _nearer(j, m, xa, ya, xb, yb, px, py, side, best, d_n, tx, ty):
    """Keep (best d², d_N, tangent) or take segment j's if nearer (tie: larger d_N)."""
    gx, gy, g0, g1, _ = _seg_geom(j, m, xa, ya, xb, yb)
    d2, dn2 = seg_d2_dn(px, py, xa, ya, xb, yb, gx, gy, g0, g1, side)
    if d2 < best or (d2 == best and dn2 > d_n):
        return d2, dn2, gx, gy
    return best, d_n, tx, ty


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
    best, d_n = seg_d2_dn(px, py, xa, ya, xb, yb, tx, ty, s0, s1, sgn)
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
def _wall_contact(pose, wall, law, acc, damp, load):
    """One link's outline points (``pose``, a :class:`shcsnake.contact.outline.Pose`)
    against one wall (``wall``, a :class:`WallSide`).

    Adds each touching point's load to ``acc`` (a
    :class:`shcsnake.contact.outline.Load`) in outline order and returns it. With
    ``damp`` (not None), adds each ramp point's c a aᵀ to the link's row (the
    ``implicit`` stiction step); with ``load`` (not None), each point's parts for the
    energy accounts to ``acc.parts``.
    """
    wall_x = wall.x
    wy = wall.y
    sgn = wall.sgn
    bound = wall.bound
    o = pose.o
    c = pose.c
    s = pose.s
    m = wall_x.size
    # segment under the previous point, reused while the points stay on it
    kc = -2
    x_lo = x_hi = xa = ya = xb = yb = tx = ty = s0 = s1 = slope = 0.0
    geom = False
    for side in range(4):
        a1, b1, sa, sb, ns, h = outline_side(o, side)
        j0, j1 = _side_span(a1, b1, sa, sb, ns, c, s, pose.yc, bound, sgn)
        for j in range(j0, j1):
            rx, ry = outline_point(a1, b1, sa, sb, j, c, s)
            py = pose.yc + ry
            if sgn * (bound - py) <= 0.0:  # beyond the wall's extreme
                continue
            px = pose.xc + rx
            if kc == -2 or not (x_lo <= px < x_hi):
                kc = _locate(wall_x, px, kc, wall.k0, wall.k1)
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
            ds = point_ds(law.p, o, j, h)
            acc = add_point(acc, law, pose, rx, ry, ds, d_n, ntx, nty, sgn, damp, load)
    return acc


@kernel
def monotone_wall_forces(xc, yc, theta, vxc, vyc, thetad, half_length, half_width,
                         wall_x, wall_lo, wall_hi, params, fx, fy, tau, counts,
                         damp=None, load=None):  # fmt: skip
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
        See :func:`shcsnake.contact.pack`.
    fx, fy, tau : (n,) float64, out
        Overwritten with the total contact force (N) and its moment about the link
        CM (N m, z-component of r × F).
    counts : (n,) float64, out
        Overwritten with each link's number of outline points in contact.
    damp : (n, 6) float64, out, optional
        The ``implicit`` stiction step's damping matrix C_i of each link's ramp
        points (:mod:`shcsnake.contact.stiction`), entries (xx, xy, xω, yy, yω, ωω)
        in N s/m, N s, N m s. Omitted (None, the ``explicit`` step), this kernel is
        compiled without it.
    load : (n, N_PARTS) float64, out, optional
        Each link's contact load split for the energy accounts
        (:func:`shcsnake.contact.law.add_point_energy`), written for the links with
        points in contact (``counts`` > 0) and left as it was for the others (so
        open water costs nothing); omitted (None), compiled without it.

    Returns
    -------
    int
        Number of outline points in contact (d_N > 0).
    """
    clear_outputs(fx, fy, tau, counts, damp)
    if wall_x.size == 0:
        return 0
    law = point_law(params)
    count = 0
    for i in range(xc.size):
        l = half_length[i]
        c = math.cos(theta[i])
        s = math.sin(theta[i])
        k0, k1, lo_max, hi_min = _reach(
            xc[i], l, half_width, c, s, wall_x, wall_lo, wall_hi
        )
        ey = l * abs(s) + half_width * abs(c) + _PAD
        acc = Load(0.0, 0.0, 0.0, 0, NO_PARTS)  # parts: the energy accounts' split
        near_lo = yc[i] - ey < lo_max  # the lower wall is within reach
        near_hi = yc[i] + ey > hi_min  # the upper wall
        if near_lo or near_hi:
            pose = link_pose(i, xc, yc, vxc, vyc, thetad, c, s, l, half_width,
                             params.dx_segment)  # fmt: skip
            if near_lo:
                wall = WallSide(wall_x, wall_lo, 1.0, lo_max, k0, k1)
                acc = _wall_contact(pose, wall, law, acc, damp, load)
            if near_hi:
                wall = WallSide(wall_x, wall_hi, -1.0, hi_min, k0, k1)
                acc = _wall_contact(pose, wall, law, acc, damp, load)
        store_link(fx, fy, tau, counts, load, i, acc)
        count += acc.count
    return count


def link_contact_forces(
    xc, yc, theta, vxc, vyc, thetad, half_length, half_width, walls, params
) -> ContactForces:
    """Validated, allocating front end of :func:`monotone_wall_forces`.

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
        validate_params(p)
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
    count = monotone_wall_forces(
        *arrs, float(half_width), wx, wl, wh, p, *out, np.empty(n)
    )
    return ContactForces(out[0], out[1], out[2], int(count))


# --------------------------------------------------------------------------- NumPy


def _candidates_numpy(j, px, py, wx, wy, side):
    """Vectorised seg_d2_dn over candidate segments j (any shape, broadcast)."""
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


def _nearest_numpy(px, py, wx, wy, side):
    """d_N and tangent (tx, ty) of the nearest segment, for points already known to
    be inside wall ``wy``: nearest first, then the larger d_N, then the order
    k, k − 1, k + 1."""
    m = wx.size
    k = np.searchsorted(wx, px, side="right") - 1
    cand = np.stack([k, np.maximum(k - 1, -1), np.minimum(k + 1, m - 1)])
    d2, d_n, tx, ty = _candidates_numpy(cand, px, py, wx, wy, side)
    near = d2 == d2.min(axis=0)
    best = np.argmax(np.where(near, d_n, -np.inf), axis=0)[None, :]
    return (np.take_along_axis(a, best, 0)[0] for a in (d_n, tx, ty))


def _inside_numpy(px, py, wall_x, wall_lo, wall_hi):
    """Masks of the points below the lower wall and above the upper one."""
    m = wall_x.size
    k = np.searchsorted(wall_x, px, side="right") - 1
    kk = np.clip(k, 0, max(m - 2, 0))
    inner = (k >= 0) & (k <= m - 2)

    def wall_at(wy):
        if m < 2:
            return np.full(px.shape, wy[0])
        slope = (wy[kk + 1] - wy[kk]) / (wall_x[kk + 1] - wall_x[kk])
        y = slope * (px - wall_x[kk]) + wy[kk]
        return np.where(inner, y, np.where(k < 0, wy[0], wy[m - 1]))

    return py < wall_at(wall_lo), py > wall_at(wall_hi)


def monotone_wall_forces_numpy(xc, yc, theta, vxc, vyc, thetad, half_length,
                               half_width, wall_x, wall_lo, wall_hi, params, fx=None,
                               fy=None, tau=None, counts=None, damp=None,
                               load=None):  # fmt: skip
    """Plain NumPy reference of :func:`monotone_wall_forces` (no bounds, no early
    exits).

    Same arguments; ``fx``, ``fy``, ``tau``, ``counts``, ``damp``, ``load`` are
    optional and filled when given.
    Returns ``(fx, fy, tau, count)``. §2.3.2, Eq. (23).
    """
    links = as_float_arrays(xc, yc, theta, vxc, vyc, thetad, half_length)
    wall_x, wall_lo, wall_hi = as_float_arrays(wall_x, wall_lo, wall_hi)
    n = links[0].size
    out = np.zeros((4, n))
    out_d = np.zeros((n, 6))
    out_e = np.zeros((n, N_PARTS))
    if wall_x.size > 0:
        for i in range(n):
            rx, ry, px, py, vx, vy, ds = link_points_numpy(
                i, *links, half_width, params
            )
            f_px, f_py = np.zeros(px.size), np.zeros(px.size)
            masks = _inside_numpy(px, py, wall_x, wall_lo, wall_hi)
            for mask, wy, side in zip(
                masks, (wall_lo, wall_hi), (1.0, -1.0), strict=True
            ):
                if not mask.any():
                    continue
                d_n, tx, ty = _nearest_numpy(px[mask], py[mask], wall_x, wy, side)
                hit = d_n > 0
                gx, gy, cp, parts = point_load_numpy(
                    d_n, tx, ty, vx[mask], vy[mask], ds[mask], side, hit, params
                )
                f_px[mask], f_py[mask] = gx, gy
                out_e[i] += point_energy_numpy(
                    rx[mask], ry[mask], tx, ty, parts, params
                )
                out_d[i] += ramp_damping_numpy(cp, tx, ty, rx[mask], ry[mask])
                out[3, i] += int(hit.sum())
            out[:3, i] = f_px.sum(), f_py.sum(), (rx * f_py - ry * f_px).sum()
    return fill_numpy(out, out_d, out_e, fx, fy, tau, counts, damp, load)
