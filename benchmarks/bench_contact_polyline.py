"""Time the polyline contact kernel (``shcsnake.contact.polyline_wall_forces``) beside
today's x-monotone kernel (``shcsnake.contact.monotone_wall_forces``).

Cases: a 6-link robot resting 0.5 mm into the lower wall of seeded uneven channel 0
(today's kernel, and the same walls as polyline chains), a robot resting on the wall
of an S and a T channel (the first of ``future``'s draws, when
:mod:`shcsnake.bend_channels` is there), and free in a wide channel. Both kernels are
timed from inside a jitted loop, as the simulation calls them. Besides µs per call it
prints ms per simulated second of the contact step (``1/dt · substeps`` calls). Run::

    python benchmarks/bench_contact_polyline.py [--repeat N]
"""

from __future__ import annotations

import argparse
import math
import time

import numba
import numpy as np

from shcsnake import contact
from shcsnake.channels import straight_channel, uneven_channel
from shcsnake.config import load_config
from shcsnake.contact import polyline


@numba.njit
def _loop(reps, xc, yc, th, vx, vy, om, hl, e1, walls, p, fx, fy, tau, nc):
    count = 0
    for _ in range(reps):
        count += contact.wall_forces(
            xc, yc, th, vx, vy, om, hl, e1, walls, p, fx, fy, tau, nc
        )
    return count


def _on_chain(chain, s0, half_length, e1, depth):
    """Links laid along a chain (water on its left) from arc length ``s0``, each
    ``depth`` into the wall: the CM on the chord, shifted right by e1 − depth."""
    seg = np.diff(chain, axis=0)
    cum = np.concatenate([[0.0], np.cumsum(np.hypot(*seg.T))])
    n = half_length.size
    xc, yc, th = np.empty(n), np.empty(n), np.empty(n)
    s = s0
    for i, l in enumerate(half_length):
        p0 = np.array([np.interp(s, cum, chain[:, k]) for k in range(2)])
        p1 = np.array([np.interp(s + 2 * l, cum, chain[:, k]) for k in range(2)])
        d = p1 - p0
        th[i] = math.atan2(d[1], d[0])
        nrm = np.array([-d[1], d[0]]) / np.hypot(*d)  # into the water
        c = 0.5 * (p0 + p1) + nrm * (e1 - depth)
        xc[i], yc[i] = c
        s += 2 * l
    return xc, yc, th


def _time(fn, reps, rounds=5):
    best = np.inf
    for _ in range(rounds):
        t0 = time.perf_counter()
        fn(reps)
        best = min(best, (time.perf_counter() - t0) / reps)
    return best * 1e6


def _cases(cfg, hl, e1):
    uneven = uneven_channel(0, cfg["seed"], cfg["uneven"])
    as_poly = polyline.from_walls(uneven, extend=1.0)
    lower = polyline.chains_of(as_poly)[0]
    yield "uneven #0, x-monotone kernel", uneven, _on_chain(lower, 3.0, hl, e1, 5e-4)
    yield "uneven #0, polyline kernel", as_poly, _on_chain(lower, 3.0, hl, e1, 5e-4)
    try:
        from shcsnake import bend_channels
    except ImportError:
        bend_channels = None
    if bend_channels is not None:
        for kind in ("s", "t"):
            ch = bend_channels.generate(kind, 0, cfg["seed"], cfg["bends"])
            wall = polyline.chains_of(ch.walls)[0]
            yield (
                f"{kind.upper()} #0, polyline kernel",
                ch.walls,
                _on_chain(wall, 1.0, hl, e1, 5e-4),
            )
    free = straight_channel(0.7)
    pose = (np.linspace(-0.5, 0.5, hl.size), np.zeros(hl.size), np.zeros(hl.size))
    yield "free in 0.7 m, x-monotone", free, pose
    yield "free in 0.7 m, polyline", polyline.from_walls(free, extend=1.0), pose


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=20_000, help="kernel calls")
    args = ap.parse_args(argv)
    cfg = load_config()
    hl = np.asarray(cfg["robot"]["half_length"], dtype=np.float64)
    e1 = float(cfg["robot"]["e1"])
    p = contact.pack(cfg["contact"])
    calls = cfg["contact"]["substeps"] / cfg["sim"]["dt"]
    n = hl.size
    rng = np.random.default_rng(0)
    print(f"{'case':32s} {'contacts':>8s} {'µs/call':>8s} {'ms per sim s':>12s}")
    for name, walls, (xc, yc, th) in _cases(cfg, hl, e1):
        vx, vy, om = rng.normal(0.0, 0.01, (3, n))
        out = [np.empty(n) for _ in range(4)]
        a = (xc, yc, th, vx, vy, om, hl, e1, walls, p)
        count = _loop(1, *a, *out)
        ref = contact.wall_forces_numpy(*a)
        assert count == ref[3] and np.allclose(out[0], ref[0], rtol=1e-10, atol=1e-10)
        t = _time(lambda r, a=a, out=out: _loop(r, *a, *out), args.repeat)
        print(f"{name:32s} {count:8d} {t:8.2f} {t * calls / 1e3:12.2f}")


if __name__ == "__main__":
    main()
