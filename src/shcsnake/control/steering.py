"""Heading control shared by both controller families (paper Eqs. 2–4 and the PID in Eq. 12).

ψ = mean(θ) (Eq. 2), ψ_ref = −atan(Y_CM/Δ) (Eq. 3); the error e = ψ_ref − ψ and its first two
derivatives feed the serpenoid PI law (Eq. 4) and the SHC steering term P(z_ref − z).

Along a centre-line path (``SteeringParams.path_x``, ``path_y``: its vertices; empty for
the line y = 0 of every paper experiment, whose arithmetic is unchanged) Eq. (3) reads
ψ_ref = h − atan(o/Δ), with o the CM's signed offset from the path (left positive: Y_CM
on the line) and h the path's heading at the CM's nearest point: the segment's own,
blended linearly, within half the shorter of two adjacent segments of their shared
vertex, towards the vertex heading (the mean of the two segments'), so ψ_ref has no
jump at a vertex (on a finely sampled arc: piecewise linear between segment middles).
Before the first vertex and past the last the end segments continue as rays (as
``environments.base.PolylinePath`` measures progress), so o stays the distance from
the path's line there and ψ_ref stays continuous when the CM crosses that line (with
the ends clamped, o would jump from +d to −d at a distance d past the end). The nearest segment is looked for within
``PATH_WINDOW`` segments of the previous step's (``SteeringState.seg``), over the whole
path on the first step.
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


_NO_PATH = np.zeros(0)
PATH_WINDOW = 8  # segments searched either side of the previous step's nearest


class SteeringParams(NamedTuple):
    """Heading control: on/off (off in the uneven channels, SPEC §3), Δ of Eq. (3) (m)
    and the path it steers along (vertices (m,) each, m; empty: the line y = 0) with
    each segment's heading ``path_h`` (rad, unwrapped; see the module docstring)."""

    on: bool
    delta: float
    path_x: NDArray[np.float64] = _NO_PATH
    path_y: NDArray[np.float64] = _NO_PATH
    path_h: NDArray[np.float64] = _NO_PATH


class SteeringState(NamedTuple):
    """Memory of the heading control; every field is a (1,) float64 array."""

    psi_ref: NDArray[np.float64]  # ψ_ref at the previous step (rad)
    psi_ref_d: NDArray[np.float64]  # dψ_ref/dt at the previous step (rad/s)
    psi_dd: NDArray[np.float64]  # ψ̈ from the previous dynamics solve (rad/s²)
    steps: NDArray[np.float64]  # steps taken so far (0, 1, 2, ...)
    integral: NDArray[np.float64]  # ∫ e dt (rad s), the serpenoid's PI integral
    seg: NDArray[
        np.float64
    ]  # the path's segment nearest the CM at the last step (−1: none)


def path_headings(xy: NDArray[np.float64]) -> NDArray[np.float64]:
    """Each segment's heading (rad), unwrapped along the path."""
    from shcsnake import _libm  # NumPy's arctan2 is CPU-dispatched

    d = np.diff(xy, axis=0)
    return np.unwrap(_libm.arctan2(d[:, 1], d[:, 0]))


def pack(
    cfg: dict[str, Any], family: str, on: bool, path: NDArray[np.float64] | None = None
) -> SteeringParams:
    """Steering parameters of ``family`` from its config section (``serpenoid``, ``shc``;
    :func:`shcsnake.control.section`); ``path``: (m, 2) centre-line vertices to steer
    along (None: the line y = 0).

    A family without a ``steering`` section can only run with steering off.
    """
    section = cfg.get(control.section(family), {}).get("steering")
    if section is None:
        if on:
            raise ValueError(f"family '{family}' has no steering section: steering off")
        return SteeringParams(False, float("nan"))
    if path is None:
        return SteeringParams(bool(on), float(section["delta"]))
    xy = np.ascontiguousarray(path, dtype=np.float64)
    if xy.ndim != 2 or xy.shape[1] != 2 or len(xy) < 2:
        raise ValueError(f"a steering path needs (m >= 2, 2) vertices, got {xy.shape}")
    return SteeringParams(
        bool(on), float(section["delta"]), np.ascontiguousarray(xy[:, 0]),
        np.ascontiguousarray(xy[:, 1]), path_headings(xy),
    )  # fmt: skip


@numba.njit(cache=True)
def init_state() -> SteeringState:
    """A fresh steering state (the robot starts at rest, straight, on the x axis)."""
    return SteeringState(
        np.zeros(1),
        np.zeros(1),
        np.zeros(1),
        np.zeros(1),
        np.zeros(1),
        np.full(1, -1.0),
    )


@kernel
def _seg_len(p, j):
    dx = p.path_x[j + 1] - p.path_x[j]
    dy = p.path_y[j + 1] - p.path_y[j]
    return np.sqrt(dx * dx + dy * dy)


@kernel
def _blend(p, j, u, ll):
    """The path's heading at distance u along segment j (length ll): its own,
    blended towards the shared vertex's within half the shorter segment of it."""
    m = p.path_h.size
    h = p.path_h[j]
    if j > 0:
        b = 0.5 * min(ll, _seg_len(p, j - 1))
        if u < b:
            h += 0.5 * (p.path_h[j - 1] - p.path_h[j]) * (1.0 - u / b)
    if j < m - 1:
        b = 0.5 * min(ll, _seg_len(p, j + 1))
        if ll - u < b:
            h += 0.5 * (p.path_h[j + 1] - p.path_h[j]) * (1.0 - (ll - u) / b)
    return h


@kernel
def _segment_error(p, j, x, y):
    """(distance², signed offset, fraction along) of the CM against path segment j;
    the first segment is a ray backwards, the last one forwards (module docstring)."""
    ax = p.path_x[j]
    ay = p.path_y[j]
    dx = p.path_x[j + 1] - ax
    dy = p.path_y[j + 1] - ay
    ll = dx * dx + dy * dy
    f = ((x - ax) * dx + (y - ay) * dy) / ll
    if f < 0.0 and j > 0:
        f = 0.0
    elif f > 1.0 and j < p.path_x.size - 2:
        f = 1.0
    ex = x - ax - f * dx
    ey = y - ay - f * dy
    d2 = ex * ex + ey * ey
    side = dx * ey - dy * ex  # > 0: the CM is left of the segment
    off = np.sqrt(d2) if side >= 0.0 else -np.sqrt(d2)
    return d2, off, f


@kernel
def path_error(p, s, x, y):
    """(offset, heading) of the CM (x, y) from the path (module docstring)."""
    m = p.path_x.size - 1
    j0 = 0
    j1 = m
    if s.seg[0] >= 0.0:
        k = int(s.seg[0])
        j0 = max(k - PATH_WINDOW, 0)
        j1 = min(k + PATH_WINDOW + 1, m)
    best = np.inf
    off = 0.0
    fb = 0.0
    jb = j0
    for j in range(j0, j1):
        d2, o, f = _segment_error(p, j, x, y)
        if d2 < best:
            best = d2
            off = o
            fb = f
            jb = j
    s.seg[0] = jb
    ll = _seg_len(p, jb)
    return off, _blend(p, jb, fb * ll, ll)


@kernel
def heading_error(p, s, theta, thetad, x_cm, y_cm, dt, err):
    """err = (e, ė, ë), e = ψ_ref − ψ (Eqs. 2–3); updates the backward differences.

    With steering off err is zero and the state is left alone (SPEC §3: φ0 ≡ 0, P ≡ 0).
    theta, thetad : (n,) link angles and rates; x_cm, y_cm : the CM (m); err : (3,)
    out. Along a path ψ_ref = h − atan(o/Δ) (module docstring).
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
    if p.path_x.size == 0:
        psi_ref = -np.arctan(y_cm / p.delta)  # Eq. (3)
    else:
        off, head = path_error(p, s, x_cm, y_cm)
        psi_ref = head - np.arctan(off / p.delta)  # Eq. (3) along the path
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
    x_cm: float,
    y_cm: float,
    dt: float,
) -> NDArray[np.float64]:
    """Reference of :func:`heading_error`; returns err and updates ``s`` the same way.

    Along a path the nearest segment is searched over the whole path (the kernel
    searches a window around the last one: the same segment while the CM moves less
    than a few segments per step)."""
    if not p.on:
        return np.zeros(3)
    psi = np.mean(theta)
    psid = np.mean(thetad)
    if p.path_x.size == 0:
        psi_ref = -np.arctan(y_cm / p.delta)
    else:
        xy = np.column_stack([p.path_x, p.path_y])
        a, d = xy[:-1], np.diff(xy, axis=0)
        k = np.arange(len(d))
        lo = np.where(k == 0, -np.inf, 0.0)  # the end segments are rays
        hi = np.where(k == len(d) - 1, np.inf, 1.0)
        f = np.clip(((x_cm - a[:, 0]) * d[:, 0] + (y_cm - a[:, 1]) * d[:, 1])
                    / (d[:, 0] ** 2 + d[:, 1] ** 2), lo, hi)  # fmt: skip
        ex, ey = x_cm - a[:, 0] - f * d[:, 0], y_cm - a[:, 1] - f * d[:, 1]
        d2 = ex * ex + ey * ey
        j = int(np.argmin(d2))
        side = d[j, 0] * ey[j] - d[j, 1] * ex[j]
        off = np.sqrt(d2[j]) if side >= 0 else -np.sqrt(d2[j])
        L = np.hypot(d[:, 0], d[:, 1])
        u, h = f[j] * L[j], p.path_h
        head = h[j]
        if j > 0 and u < 0.5 * min(L[j], L[j - 1]):
            b = 0.5 * min(L[j], L[j - 1])
            head += 0.5 * (h[j - 1] - h[j]) * (1 - u / b)
        if j < len(h) - 1 and L[j] - u < 0.5 * min(L[j], L[j + 1]):
            b = 0.5 * min(L[j], L[j + 1])
            head += 0.5 * (h[j + 1] - h[j]) * (1 - (L[j] - u) / b)
        s.seg[0] = j
        psi_ref = head - np.arctan(off / p.delta)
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
