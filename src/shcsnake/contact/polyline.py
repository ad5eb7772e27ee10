"""Walls as general polylines, with a uniform grid over their segments (issue 22).

The channels of :mod:`shcsnake.channels` are two walls over strictly increasing x, and
:func:`shcsnake.contact.monotone_wall_forces` bisects on x. A channel with turns or
branches (S and T channels, :mod:`shcsnake.bend_channels`) has walls of any orientation:
they are *chains*, polylines each oriented so that the water lies on their left. A
:class:`PolyWalls` holds every chain's segments and a uniform grid over them, built once
per channel (:func:`build`); :func:`polyline_wall_forces` (the contact kernel of these
walls, chosen by :func:`shcsnake.contact.wall_forces` from the walls' type) applies the
same point law as the x-monotone kernel (:func:`shcsnake.contact.law.point_load`: the
penalty normal force and the friction of Eq. (23)).

Nearest segment
    A point p is in contact when its nearest segment (over every chain: the chains of a
    channel bound one water region) is at most ``reach`` away and p lies on the
    segment's right (the wall side): d_N = (p − a) · (t_y, −t_x) > 0, with t the unit
    tangent from a to b. The inward normal is n = (−t_y, t_x), into the water. A
    point whose nearest feature is a vertex shared by two segments ties exactly
    between them (a clamped foot is replaced by the vertex itself, as in the
    x-monotone kernel): where the chain turns left there (a valley of the wall) the
    larger d_N wins, as in the x-monotone kernel; where it turns right (a crest
    pointing into the water) the smaller, since the wall near a crest is the
    intersection of the two half-planes (``_tie_wins``). Other ties go to the larger
    d_N, then to the lower segment index. A
    chain's ends are the ends of its first and last segments: generators extend
    their chains beyond any reach of the robot.
Grid
    Cells of side ``cell`` cover the segments' bounding box padded by ``reach``; each
    cell lists, in increasing index, the segments whose bounding box padded by
    ``reach`` meets the cell. Every segment within ``reach`` of a point of the cell is
    therefore in its list, so the nearest segment within ``reach`` is found among the
    point's own cell. A point outside the grid is in open water.
Per-link bound
    A link's axis-aligned bounding box padded by ``reach`` is tested against the
    bounding boxes of the segments listed in the cells it covers; a link that meets
    none skips its outline.

Notes
-----
Benchmark: ``python benchmarks/bench_contact.py`` prints µs per call of this kernel on
S and T channels beside the x-monotone kernel on an uneven channel, and ms per
simulated second of the contact step.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from shcsnake._jit import kernel
from shcsnake.contact.dispatch import register_walls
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
from shcsnake.contact.stiction import ramp_damping_numpy

__all__ = [
    "PolyWalls",
    "build",
    "chains_of",
    "from_walls",
    "nearest_segment",
    "nearest_segment_numpy",
    "polyline_wall_forces",
    "polyline_wall_forces_numpy",
]

CELL = 0.05  # m, default grid cell side
REACH = 0.05  # m, default largest distance at which a point looks for its wall (a
# 3 s run of shc_lu_T in a 0.25 m channel pushed outline points 2-3 cm deep)


class PolyWalls(NamedTuple):
    """Wall chains as segments a → b (water on the left) and a grid over them.

    Segment arrays are (k,) float64 (m); ``chain`` (k,) int64 numbers each segment's
    chain. The grid has ``nx`` × ``ny`` cells of side 1/``inv_h`` from (``x0``,
    ``y0``); cell c = iy · nx + ix lists ``cell_seg[cell_start[c]:cell_start[c+1]]``.
    """

    ax: NDArray[np.float64]
    ay: NDArray[np.float64]
    bx: NDArray[np.float64]
    by: NDArray[np.float64]
    tx: NDArray[np.float64]
    ty: NDArray[np.float64]
    length: NDArray[np.float64]
    chain: NDArray[np.int64]
    x0: float
    y0: float
    inv_h: float
    reach: float
    nx: int
    ny: int
    cell_start: NDArray[np.int64]
    cell_seg: NDArray[np.int64]


def _as_chain(c: ArrayLike, i: int) -> NDArray[np.float64]:
    a = np.ascontiguousarray(c, dtype=np.float64)
    if a.ndim != 2 or a.shape[1] != 2 or a.shape[0] < 2:
        raise ValueError(f"chain {i} must be an (m >= 2, 2) array, got shape {a.shape}")
    if not np.isfinite(a).all():
        raise ValueError(f"chain {i} has non-finite vertices")
    if (np.hypot(*np.diff(a, axis=0).T) <= 0).any():
        raise ValueError(f"chain {i} has a zero-length segment")
    return a


def build(
    chains: Sequence[ArrayLike], *, cell: float = CELL, reach: float = REACH
) -> PolyWalls:
    """:class:`PolyWalls` of ``chains`` ((m, 2) vertex arrays, water on the left).

    ``cell`` is the grid's cell side and ``reach`` the largest distance at which a
    point looks for its nearest segment (m): both > 0.
    """
    if not (cell > 0 and reach > 0 and math.isfinite(cell) and math.isfinite(reach)):
        raise ValueError(f"cell and reach must be positive, got {cell}, {reach}")
    if len(chains) == 0:
        raise ValueError("need at least one chain")
    cs = [_as_chain(c, i) for i, c in enumerate(chains)]
    a = np.concatenate([c[:-1] for c in cs])
    b = np.concatenate([c[1:] for c in cs])
    chain = np.concatenate([np.full(len(c) - 1, i, np.int64) for i, c in enumerate(cs)])
    d = b - a
    length = np.hypot(d[:, 0], d[:, 1])
    t = d / length[:, None]
    lo = np.minimum(a, b) - reach
    hi = np.maximum(a, b) + reach
    x0, y0 = lo.min(axis=0)
    nx = int(math.floor((hi[:, 0].max() - x0) / cell)) + 1
    ny = int(math.floor((hi[:, 1].max() - y0) / cell)) + 1
    lists: list[list[int]] = [[] for _ in range(nx * ny)]
    inv_h = 1.0 / cell
    for j in range(len(a)):
        i0 = max(int(math.floor((lo[j, 0] - x0) * inv_h)), 0)
        i1 = min(int(math.floor((hi[j, 0] - x0) * inv_h)), nx - 1)
        k0 = max(int(math.floor((lo[j, 1] - y0) * inv_h)), 0)
        k1 = min(int(math.floor((hi[j, 1] - y0) * inv_h)), ny - 1)
        for iy in range(k0, k1 + 1):
            for ix in range(i0, i1 + 1):
                lists[iy * nx + ix].append(j)
    start = np.zeros(nx * ny + 1, np.int64)
    start[1:] = np.cumsum([len(x) for x in lists])
    seg = np.array([j for x in lists for j in x], dtype=np.int64)
    return PolyWalls(
        np.ascontiguousarray(a[:, 0]), np.ascontiguousarray(a[:, 1]),
        np.ascontiguousarray(b[:, 0]), np.ascontiguousarray(b[:, 1]),
        np.ascontiguousarray(t[:, 0]), np.ascontiguousarray(t[:, 1]), length, chain,
        float(x0), float(y0), inv_h, float(reach), nx, ny, start, seg,
    )  # fmt: skip


def chains_of(walls: PolyWalls) -> list[NDArray[np.float64]]:
    """The chains' vertex arrays ((m, 2) each), inverse of :func:`build`."""
    out = []
    for i in np.unique(walls.chain):
        j = np.flatnonzero(walls.chain == i)
        xy = np.column_stack([walls.ax[j], walls.ay[j]])
        out.append(np.vstack([xy, [walls.bx[j[-1]], walls.by[j[-1]]]]))
    return out


def from_walls(walls, extend: float = 0.0, **grid) -> PolyWalls:
    """The x-monotone :class:`shcsnake.channels.Walls` as two chains: the lower wall
    along +x, the upper one along −x (water on the left of both), each extended flat
    by ``extend`` m at either end."""
    x = np.asarray(walls.x, dtype=np.float64)
    xs = np.concatenate([[x[0] - extend], x, [x[-1] + extend]]) if extend > 0 else x

    def ext(y):
        y = np.asarray(y, dtype=np.float64)
        return np.concatenate([[y[0]], y, [y[-1]]]) if extend > 0 else y

    lower = np.column_stack([xs, ext(walls.y_lower)])
    upper = np.column_stack([xs, ext(walls.y_upper)])[::-1]
    return build([lower, upper], **grid)


# --------------------------------------------------------------------------- kernels


@kernel
def _cell(w, px, py):
    """Grid cell of p, or −1 outside the grid."""
    fx = (px - w.x0) * w.inv_h
    fy = (py - w.y0) * w.inv_h
    if not (fx >= 0.0 and fy >= 0.0):  # also rejects NaN
        return -1
    ix = int(fx)
    iy = int(fy)
    if ix >= w.nx or iy >= w.ny:
        return -1
    return iy * w.nx + ix


@kernel
def nearest_segment(w, px, py):
    """(j, d_N) of the segment nearest p within ``w.reach`` (j = −1: none).

    Ties: :func:`_tie_wins` (the cell lists are sorted by index).
    """
    c = _cell(w, px, py)
    if c < 0:
        return -1, 0.0
    r2 = w.reach * w.reach
    best = np.inf
    d_n = 0.0
    jbest = -1
    for k in range(w.cell_start[c], w.cell_start[c + 1]):
        j = w.cell_seg[k]
        d2, dn = seg_d2_dn(
            px, py, w.ax[j], w.ay[j], w.bx[j], w.by[j], w.tx[j], w.ty[j],
            0.0, w.length[j], 1.0,
        )  # fmt: skip
        if d2 > r2:
            continue
        if d2 < best or (d2 == best and _tie_wins(w, j, dn, jbest, d_n)):
            best = d2
            d_n = dn
            jbest = j
    return jbest, d_n


@kernel
def _tie_wins(w, j, dn, jb, dnb):
    """Whether segment j (d_N ``dn``) beats the equally near segment jb (``dnb``).

    Consecutive segments of a chain tie exactly when the point's nearest feature is
    their shared vertex. Where the chain turns right (a wall corner pointing into the
    water) the wall there is the intersection of the two segments' half-planes, so the
    smaller d_N holds the point's side; where it turns left, their union: the larger.
    Other ties go to the larger d_N, then the lower index.
    """
    if abs(j - jb) == 1 and w.chain[j] == w.chain[jb]:
        i0 = min(j, jb)
        i1 = max(j, jb)
        turn = w.tx[i0] * w.ty[i1] - w.ty[i0] * w.tx[i1]
        if turn < 0.0:
            return dn < dnb or (dn == dnb and j < jb)
    return dn > dnb or (dn == dnb and j < jb)


@kernel
def _link_near(w, xc, yc, ex, ey):
    """Whether any segment's box meets the link's box (half sides ex, ey) padded by
    ``reach``, over the cells the padded box covers."""
    r = w.reach
    x0 = xc - ex - r
    x1 = xc + ex + r
    y0 = yc - ey - r
    y1 = yc + ey + r
    fx0 = (x0 - w.x0) * w.inv_h
    fx1 = (x1 - w.x0) * w.inv_h
    fy0 = (y0 - w.y0) * w.inv_h
    fy1 = (y1 - w.y0) * w.inv_h
    if not (fx1 >= 0.0 and fy1 >= 0.0 and fx0 < w.nx and fy0 < w.ny):
        return False
    i0 = max(int(fx0), 0) if fx0 > 0.0 else 0
    i1 = min(int(fx1), w.nx - 1)
    k0 = max(int(fy0), 0) if fy0 > 0.0 else 0
    k1 = min(int(fy1), w.ny - 1)
    for iy in range(k0, k1 + 1):
        for ix in range(i0, i1 + 1):
            c = iy * w.nx + ix
            for k in range(w.cell_start[c], w.cell_start[c + 1]):
                j = w.cell_seg[k]
                if (min(w.ax[j], w.bx[j]) <= x1 and max(w.ax[j], w.bx[j]) >= x0
                        and min(w.ay[j], w.by[j]) <= y1
                        and max(w.ay[j], w.by[j]) >= y0):  # fmt: skip
                    return True
    return False


@kernel
def polyline_wall_forces(xc, yc, theta, vxc, vyc, thetad, half_length, half_width,
                         walls, params, fx, fy, tau, counts, damp=None,
                         load=None):  # fmt: skip
    """Wall contact force and moment on every link against polyline walls.

    The arguments are those of :func:`shcsnake.contact.monotone_wall_forces` with
    ``walls`` (a :class:`PolyWalls`) in place of the three wall arrays; the force on
    each outline point is :func:`shcsnake.contact.law.point_load` (§2.3.2, Eq. (23))
    along the nearest segment (module docstring). With ``damp`` (not None), each
    stiction-ramp point's c a aᵀ is added to its link's row, as in the x-monotone
    kernel (the ``implicit`` stiction step, :mod:`shcsnake.contact.stiction`); with
    ``load``, the rows of the links in contact take their points' parts for the
    energy accounts (:func:`shcsnake.contact.law.add_point_energy`). Returns the
    number of points in contact.
    """
    clear_outputs(fx, fy, tau, counts, damp)
    if walls.ax.size == 0:
        return 0
    law = point_law(params)
    e1 = half_width
    count = 0
    for i in range(xc.size):
        l = half_length[i]
        c = math.cos(theta[i])
        s = math.sin(theta[i])
        ex = l * abs(c) + e1 * abs(s)
        ey = l * abs(s) + e1 * abs(c)
        acc = Load(0.0, 0.0, 0.0, 0, NO_PARTS)  # parts: the energy accounts' split
        if _link_near(walls, xc[i], yc[i], ex, ey):
            pose = link_pose(i, xc, yc, vxc, vyc, thetad, c, s, l, e1,
                             params.dx_segment)  # fmt: skip
            acc = _link_contact(pose, walls, law, acc, damp, load)
        store_link(fx, fy, tau, counts, load, i, acc)
        count += acc.count
    return count


@kernel
def _link_contact(pose, walls, law, acc, damp, load):
    """One link's outline points (``pose``) against every chain: ``acc`` plus the
    load of each point in contact, in outline order."""
    o = pose.o
    for side in range(4):
        a1, b1, sa, sb, ns, h = outline_side(o, side)
        for j in range(ns):
            rx, ry = outline_point(a1, b1, sa, sb, j, pose.c, pose.s)
            k, d_n = nearest_segment(walls, pose.xc + rx, pose.yc + ry)
            if k < 0 or not d_n > 0.0:
                continue
            ds = point_ds(law.p, o, j, h)
            acc = add_point(acc, law, pose, rx, ry, ds, d_n, walls.tx[k],
                            walls.ty[k], 1.0, damp, load)  # fmt: skip
    return acc


# --------------------------------------------------------------------------- NumPy


def nearest_segment_numpy(w: PolyWalls, px, py):
    """Brute-force reference of :func:`nearest_segment` over every segment, for
    points ``px``, ``py`` (any shape): (j, d_N) arrays, j = −1 where none is within
    reach. Ties as in :func:`_tie_wins`."""
    px = np.asarray(px, dtype=np.float64)[..., None]
    py = np.asarray(py, dtype=np.float64)[..., None]
    s = (px - w.ax) * w.tx + (py - w.ay) * w.ty
    ex = np.where(s <= 0, px - w.ax, np.where(s >= w.length, px - w.bx,
                                              px - w.ax - s * w.tx))  # fmt: skip
    ey = np.where(s <= 0, py - w.ay, np.where(s >= w.length, py - w.by,
                                              py - w.ay - s * w.ty))  # fmt: skip
    d2 = ex * ex + ey * ey
    dn = (px - w.ax) * w.ty - (py - w.ay) * w.tx
    d2 = np.where(d2 <= w.reach * w.reach, d2, np.inf)
    shape = d2.shape[:-1]
    d2, dn = d2.reshape(-1, d2.shape[-1]), dn.reshape(-1, dn.shape[-1])
    j = np.full(d2.shape[0], -1)
    d_n = np.zeros(d2.shape[0])
    for q in range(d2.shape[0]):
        ties = np.flatnonzero(d2[q] == d2[q].min())
        if not np.isfinite(d2[q].min()):
            continue
        best = ties[0]
        for k in ties[1:]:
            if _tie_wins.py_func(w, k, dn[q, k], best, dn[q, best]):
                best = k
        j[q], d_n[q] = best, dn[q, best]
    return j.reshape(shape), d_n.reshape(shape)


def polyline_wall_forces_numpy(xc, yc, theta, vxc, vyc, thetad, half_length,
                               half_width, walls, params, fx=None, fy=None, tau=None,
                               counts=None, damp=None, load=None):  # fmt: skip
    """Plain NumPy reference of :func:`polyline_wall_forces`: every outline point
    against every segment (no grid, no bound). Returns ``(fx, fy, tau, count)``;
    fills ``damp`` (n, 6) and ``load`` (n, N_PARTS) when given."""
    links = as_float_arrays(xc, yc, theta, vxc, vyc, thetad, half_length)
    n = links[0].size
    out = np.zeros((4, n))
    out_d = np.zeros((n, 6))
    out_e = np.zeros((n, N_PARTS))
    for i in range(n):
        rx, ry, px, py, vx, vy, ds = link_points_numpy(i, *links, half_width, params)
        j, d_n = nearest_segment_numpy(walls, px, py)
        hit = (j >= 0) & (d_n > 0)
        jj = np.maximum(j, 0)
        tx, ty = walls.tx[jj], walls.ty[jj]
        gx, gy, cp, parts = point_load_numpy(d_n, tx, ty, vx, vy, ds, 1.0, hit, params)
        out[:, i] = gx.sum(), gy.sum(), (rx * gy - ry * gx).sum(), hit.sum()
        out_e[i] = point_energy_numpy(rx, ry, tx, ty, parts, params)
        out_d[i] = ramp_damping_numpy(cp, tx, ty, rx, ry)
    return fill_numpy(out, out_d, out_e, fx, fy, tau, counts, damp, load)


register_walls(PolyWalls, polyline_wall_forces, polyline_wall_forces_numpy)
