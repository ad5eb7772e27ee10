"""Would a lockstep (structure-of-arrays) batch pay? Prints figures, asserts nothing.

    python benchmarks/bench_lanes.py

Issue 14 asks for runs advanced in lockstep with the inner loops over the batch. This
script measures the two costs that decide it, for q̈ (``dynamics.generalised_acceleration``,
~40 % of an open-water step):

* q̈ of B runs written over a trailing lane axis (every loop of the scalar kernel with
  an innermost ``for b in range(B)``, the same operations in the same order, so each
  lane's bits equal the scalar kernel's: checked here), in ns per run, against the
  scalar kernel;
* what a compiled loop pays to fetch one run's records out of a ``numba.typed.List``
  (the way a lockstep loop would reach per-run controllers, walls and generators).

The lane form is a measurement, not used by the pipeline; ``docs/interfaces.md``
(Batches of runs) reads the figures.
"""

from __future__ import annotations

import time

import numba
import numpy as np
from numba.typed import List

from shcsnake.config import load_config
from shcsnake.dynamics import Scratch, generalised_acceleration
from shcsnake.sim import RunSpec, _pack_many

lanes = numba.njit(_nrt=False)


@lanes
def _lane_acceleration(cs, thetad, body, fx, fy, tau, u, mm, rhs, h, g, qdd):
    """generalised_acceleration over the last axis (B lanes); g is (4, B) scratch."""
    n = len(body.links)
    nb = thetad.shape[1]
    kl, v, mass, mu_n, j_total = body.kl, body.v, body.mass, body.mu_n, body.j_total
    c = cs[0]
    s = cs[1]
    m_t = 0.0
    for i in range(n):
        m_t += mass[i]
    for b in range(nb):
        for j in range(n):
            rhs[j, b] = tau[j, b]
        rhs[n, b] = 0.0
        rhs[n + 1, b] = 0.0
    for i in range(n - 1):
        for b in range(nb):
            rhs[i, b] -= u[i, b]
            rhs[i + 1, b] += u[i, b]
    gx, gy, fex, fey = g[0], g[1], g[2], g[3]
    for i in range(n):
        for b in range(nb):
            gx[b] = 0.0
            gy[b] = 0.0
        for j in range(n):
            k = kl[i, j]
            for b in range(nb):
                w2 = k * thetad[j, b] * thetad[j, b]
                gx[b] -= w2 * c[j, b]
                gy[b] -= w2 * s[j, b]
        for b in range(nb):
            ng = -s[i, b] * gx[b] + c[i, b] * gy[b]
            fex[b] = fx[i, b] - mass[i] * gx[b] + mu_n[i] * s[i, b] * ng
            fey[b] = fy[i, b] - mass[i] * gy[b] - mu_n[i] * c[i, b] * ng
        for j in range(n):
            k = kl[i, j]
            for b in range(nb):
                rhs[j, b] += k * (c[j, b] * fey[b] - s[j, b] * fex[b])
        for b in range(nb):
            rhs[n, b] += fex[b]
            rhs[n + 1, b] += fey[b]
    for i in range(n):
        for j in range(n):
            k = kl[i, j]
            for b in range(nb):
                h[i, j, b] = k * (c[i, b] * c[j, b] + s[i, b] * s[j, b])
    for j in range(n):
        for k in range(j, n):
            for b in range(nb):
                mm[j, k, b] = v[j, k] * (c[j, b] * c[k, b] + s[j, b] * s[k, b])
            for i in range(n):
                for b in range(nb):
                    mm[j, k, b] += mu_n[i] * h[i, j, b] * h[i, k, b]
            for b in range(nb):
                mm[k, j, b] = mm[j, k, b]
        for b in range(nb):
            mm[j, j, b] += j_total[j]
            mm[j, n, b] = 0.0
            mm[j, n + 1, b] = 0.0
        for i in range(n):
            for b in range(nb):
                mm[j, n, b] -= mu_n[i] * h[i, j, b] * s[i, b]
                mm[j, n + 1, b] += mu_n[i] * h[i, j, b] * c[i, b]
        for b in range(nb):
            mm[n, j, b] = mm[j, n, b]
            mm[n + 1, j, b] = mm[j, n + 1, b]
    for b in range(nb):
        sxx = 0.0
        sxy = 0.0
        syy = 0.0
        for i in range(n):
            sxx += mu_n[i] * s[i, b] * s[i, b]
            sxy -= mu_n[i] * s[i, b] * c[i, b]
            syy += mu_n[i] * c[i, b] * c[i, b]
        mm[n, n, b] = m_t + sxx
        mm[n, n + 1, b] = sxy
        mm[n + 1, n, b] = sxy
        mm[n + 1, n + 1, b] = m_t + syy
    _lane_cholesky(mm, rhs, qdd, n + 2)


@lanes
def _lane_cholesky(a, rhs, out, m):
    """dynamics._cholesky_solve over the last axis (SPD, so no failure branch)."""
    nb = rhs.shape[1]
    for j in range(m):
        for k in range(j):
            for b in range(nb):
                a[j, j, b] -= a[j, k, b] * a[j, k, b]
        for b in range(nb):
            a[j, j, b] = np.sqrt(a[j, j, b])
        for i in range(j + 1, m):
            for k in range(j):
                for b in range(nb):
                    a[i, j, b] -= a[i, k, b] * a[j, k, b]
            for b in range(nb):
                a[i, j, b] = a[i, j, b] / a[j, j, b]
    for i in range(m):
        for b in range(nb):
            out[i, b] = rhs[i, b]
        for k in range(i):
            for b in range(nb):
                out[i, b] -= a[i, k, b] * out[k, b]
        for b in range(nb):
            out[i, b] = out[i, b] / a[i, i, b]
    for i in range(m - 1, -1, -1):
        for k in range(i + 1, m):
            for b in range(nb):
                out[i, b] -= a[k, i, b] * out[k, b]
        for b in range(nb):
            out[i, b] = out[i, b] / a[i, i, b]


@numba.njit
def _time_lanes(body, th, td, f, u, reps):
    n, nb = th.shape
    cs = np.empty((2, n, nb))
    for i in range(n):
        for b in range(nb):
            cs[0, i, b] = np.cos(th[i, b])
            cs[1, i, b] = np.sin(th[i, b])
    mm, rhs = np.empty((n + 2, n + 2, nb)), np.empty((n + 2, nb))
    h, g, out = np.empty((n, n, nb)), np.empty((4, nb)), np.empty((n + 2, nb))
    for _ in range(reps):
        _lane_acceleration(cs, td, body, f, f, f, u, mm, rhs, h, g, out)
    return out


@numba.njit
def _time_scalar(body, th, td, f, u, scratch, reps):
    """The scalar kernel run by run; th, td, f (B, n) and u (B, n−1) are rows."""
    nb, n = th.shape
    cs = np.empty((2, n))
    out = np.empty((nb, n + 2))
    for _ in range(reps):
        for b in range(nb):
            for i in range(n):
                cs[0, i] = np.cos(th[b, i])
                cs[1, i] = np.sin(th[b, i])
            generalised_acceleration(
                cs, td[b], body, f[b], f[b], f[b], u[b], scratch, out[b]
            )
    return out


@numba.njit
def _time_cos(th, reps):
    n, nb = th.shape
    acc = 0.0
    for _ in range(reps):
        for b in range(nb):
            for i in range(n):
                acc += np.cos(th[i, b]) + np.sin(th[i, b])
    return acc


@numba.njit
def _fetch(records, reps):
    acc = 0.0
    for _ in range(reps):
        for b in range(len(records)):
            p = records[b]
            acc += p.w[0, 0] + p.x0[0]
    return acc


def _best(fn, *args, repeats=5) -> float:
    fn(*args[:-1], 1)
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn(*args)
        best = min(best, time.perf_counter() - t0)
    return best


def main() -> None:
    cfg = load_config()
    packs = _pack_many(
        cfg, "shc_lu", 1.0, [RunSpec(seed_key=(1, k)) for k in range(41)]
    )
    body = packs[0].body
    n = len(body.links)
    rng = np.random.default_rng(0)
    print(
        f"{'runs B':>7} {'scalar ns/run':>14} {'lanes ns/run':>13} {'bits equal':>10}"
    )
    for nb in (1, 4, 16, 41):
        th, td = rng.uniform(-1, 1, (n, nb)), rng.uniform(-2, 2, (n, nb))
        f, u = rng.uniform(-1, 1, (n, nb)), rng.uniform(-1, 1, (n - 1, nb))
        reps = max(200_000 // nb, 1)
        rows = [np.ascontiguousarray(a.T) for a in (th, td, f, u)]
        lane_out = _time_lanes(body, th, td, f, u, 1)
        scalar_out = _time_scalar(body, *rows, Scratch.zeros(n), 1)
        same = bool(np.array_equal(lane_out.T, scalar_out))
        trig = _best(_time_cos, th, reps)
        scalar = _best(_time_scalar, body, *rows, Scratch.zeros(n), reps)
        lane = _best(_time_lanes, body, th, td, f, u, reps)
        per = 1e9 / (reps * nb)
        print(
            f"{nb:7d} {(scalar - trig) * per:14.0f} {(lane - trig) * per:13.0f} "
            f"{str(same):>10}"
        )
    records = List([p.controller for p in packs])
    reps = 50_000
    secs = _best(_fetch, records, reps)
    print(
        f"\nfetching one run's controller record from a typed List in a compiled loop: "
        f"{1e9 * secs / (reps * len(records)):.0f} ns (a lockstep step needs ~4: "
        "controller, steering, walls, generator)"
    )


if __name__ == "__main__":
    main()
