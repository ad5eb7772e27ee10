"""A link's outline: its sample points, and the sum of the point law over them.

Each link i is a 2 l_i × 2 e1 rectangle in plan view (SPEC §1), centred on its CM and
with long axis t_i = (cos θ_i, sin θ_i). Its outline is sampled every ``dx_segment``
(§2.3.2; SPEC §4 sets 0.01 m); each point inside a wall takes the point law
(:mod:`shcsnake.contact.law`), and the wall kernels (:mod:`shcsnake.contact.monotone`,
:mod:`shcsnake.contact.polyline`) sum the points' forces per link, with their moments
about the link CM, τ = r × F (z-component), through :func:`add_point`.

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
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from shcsnake._jit import kernel
from shcsnake.contact.law import add_point_energy, point_load, store_point_energy
from shcsnake.contact.stiction import add_ramp_damping

__all__ = [
    "Load",
    "Outline",
    "Pose",
    "add_point",
    "as_float_arrays",
    "clear_outputs",
    "fill_numpy",
    "link_outline",
    "link_points_numpy",
    "link_pose",
    "n_intervals",
    "outline_of",
    "outline_point",
    "outline_side",
    "point_ds",
    "store_link",
]


class Outline(NamedTuple):
    """One link's outline sampling (*Point sampling*; :func:`outline_of`)."""

    l: float  # half-length (m)
    e1: float  # half-width (m)
    n_l: int  # intervals along a long side and a short side
    n_s: int
    h_l: float  # their spacings (m)
    h_s: float
    h_c: float  # a corner's Δs, the mean of the two


class Pose(NamedTuple):
    """Link i as a wall kernel's point loop reads it (:func:`link_pose`)."""

    i: int  # its row of the kernel's outputs
    xc: float  # CM (m) and its velocity (m/s)
    yc: float
    vxc: float
    vyc: float
    om: float  # θ̇ (rad/s)
    c: float  # cos θ, sin θ
    s: float
    o: Outline


class Load(NamedTuple):
    """One link's running contact load: force (N), moment about its CM (N m), points
    in contact and the energy accounts' ``parts``
    (:func:`shcsnake.contact.law.add_point_energy`)."""

    fx: float
    fy: float
    tau: float
    count: int
    parts: tuple


@kernel
def n_intervals(side, dx):
    """Number of equal intervals of length <= dx on a side (tolerant to rounding)."""
    r = side / dx
    n = int(math.ceil(r - 1e-9 * max(1.0, r)))
    return max(n, 1)


@kernel
def outline_of(l, e1, dx):
    """The :class:`Outline` of a 2 l × 2 e1 link sampled every ``dx`` or less."""
    n_l = n_intervals(2.0 * l, dx)
    n_s = n_intervals(2.0 * e1, dx)
    h_l = 2.0 * l / n_l
    h_s = 2.0 * e1 / n_s
    return Outline(l, e1, n_l, n_s, h_l, h_s, 0.5 * (h_l + h_s))


@kernel
def link_pose(i, xc, yc, vxc, vyc, thetad, c, s, l, e1, dx):
    """The :class:`Pose` of link i (arrays xc … thetad (n,); cos θ_i, sin θ_i = c, s;
    half-length l, half-width e1, outline spacing dx)."""
    return Pose(i, xc[i], yc[i], vxc[i], vyc[i], thetad[i], c, s, outline_of(l, e1, dx))


@kernel
def outline_side(o, side):
    """Side ``side`` of outline ``o``: start corner, step per point, points, spacing.

    Counter-clockwise from the body-frame corner (−l, −e1).
    """
    l = o.l
    e1 = o.e1
    if side == 0:
        return -l, -e1, 2.0 * l / o.n_l, 0.0, o.n_l, o.h_l
    if side == 1:
        return l, -e1, 0.0, 2.0 * e1 / o.n_s, o.n_s, o.h_s
    if side == 2:
        return l, e1, -2.0 * l / o.n_l, 0.0, o.n_l, o.h_l
    return -l, e1, 0.0, -2.0 * e1 / o.n_s, o.n_s, o.h_s


@kernel
def outline_point(a1, b1, sa, sb, j, c, s):
    """Arm r = (r_x, r_y) from the link's CM to point j of a side (start corner
    (a1, b1) and step (sa, sb) in the body frame; cos θ, sin θ = c, s)."""
    a = a1 + j * sa
    b = b1 + j * sb
    return a * c - b * s, a * s + b * c


@kernel
def point_ds(p, o, j, h):
    """The factor of point j of a side of spacing h in F_N (*Force factor*)."""
    if p.force_factor > 0.0:
        return p.force_factor
    return o.h_c if j == 0 else h


@kernel
def add_point(acc, law, pose, rx, ry, ds, d_n, tx, ty, side, damp, load):
    """``acc`` (a :class:`Load`) plus one touching point's load
    (:func:`shcsnake.contact.law.point_load`).

    The point is at arm (rx, ry) from the CM of the link ``pose``, with factor
    ``ds``, d_N = ``d_n`` inside a wall of tangent t and inward normal
    side (−t_y, t_x). With ``damp`` (not None) its c a aᵀ goes into the link's row
    (:func:`shcsnake.contact.stiction.add_ramp_damping`); with ``load`` (not None)
    its parts into ``acc.parts`` (:func:`shcsnake.contact.law.add_point_energy`).
    """
    vx = pose.vxc - pose.om * ry
    vy = pose.vyc + pose.om * rx
    fpx, fpy, f_n, v_t, f_t = point_load(d_n, tx, ty, vx, vy, ds, side, law)
    parts = acc.parts
    if damp is not None:
        add_ramp_damping(damp, pose.i, v_t, f_n, law.p, law.inv_v0, tx, ty, rx, ry)
    if load is not None:
        parts = add_point_energy(parts, d_n, tx, ty, side, ds, f_t, v_t, law.p, rx, ry)
    return Load(acc.fx + fpx, acc.fy + fpy, acc.tau + (rx * fpy - ry * fpx),
                acc.count + 1, parts)  # fmt: skip


@kernel
def store_link(fx, fy, tau, counts, load, i, acc):
    """Write link i's finished :class:`Load` into the kernel's outputs (its ``load``
    row only when ``load`` is given and a point touched, so open water costs
    nothing)."""
    if load is not None and acc.count > 0:
        store_point_energy(load, i, acc.parts)
    fx[i] = acc.fx
    fy[i] = acc.fy
    tau[i] = acc.tau
    counts[i] = acc.count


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


# --------------------------------------------------------------------------- NumPy


def link_outline(half_length, half_width, dx_segment, force_factor=0.0):
    """Body-frame outline points of one link and the factor each point's F_N takes.

    Returns ``(a, b, ds)``: (p,) coordinates along the link axis and across it (m)
    and Δs (m), counter-clockwise from corner (−l, −e1), corners once; with
    ``force_factor > 0`` every point's factor is ``force_factor`` instead of its Δs.
    """
    l, e1 = float(half_length), float(half_width)
    n_l, n_s = (
        n_intervals.py_func(2 * l, dx_segment),
        n_intervals.py_func(2 * e1, dx_segment),
    )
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


def as_float_arrays(*arrays):
    """``arrays`` as float64 arrays (the NumPy references' inputs)."""
    return tuple(np.asarray(a, dtype=np.float64) for a in arrays)


def link_points_numpy(i, xc, yc, theta, vxc, vyc, thetad, half_length, half_width,
                      params):  # fmt: skip
    """Link i's outline points (:func:`link_outline`) in the world: arms rx, ry,
    positions px, py, velocities vx, vy and each point's Δs (arrays (p,))."""
    a, b, ds = link_outline(
        half_length[i], half_width, params.dx_segment, params.force_factor
    )
    c, s = np.cos(theta[i]), np.sin(theta[i])
    rx, ry = a * c - b * s, a * s + b * c
    px, py = xc[i] + rx, yc[i] + ry
    vx, vy = vxc[i] - thetad[i] * ry, vyc[i] + thetad[i] * rx
    return rx, ry, px, py, vx, vy, ds


def fill_numpy(out, out_d, out_e, fx, fy, tau, counts, damp, load):
    """Copy a NumPy reference's results (``out`` (4, n): fx, fy, tau, counts;
    ``out_d`` (n, 6) damp; ``out_e`` (n, N_PARTS) load) into the outputs given
    (not None); returns (fx, fy, tau, count)."""
    for dst, src in zip((fx, fy, tau, counts, damp, load),
                        (*out, out_d, out_e), strict=True):  # fmt: skip
        if dst is not None:
            dst[:] = src
    return out[0], out[1], out[2], int(out[3].sum())
