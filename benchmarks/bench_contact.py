"""Time the x-monotone wall-contact kernel ``shcsnake.contact.monotone_wall_forces``
against NumPy.

A 6-link robot (config/config.yaml ``robot``) rests with every link pressed 0.5 mm
(and 5 mm) into the lower wall: first in a straight 0.25 m channel, then in seeded
uneven channel 0, each link along the wall's chord under it. It also rests free in a 0.7 m channel.
The kernel is timed from inside a jitted loop, as the simulation calls it, and
from Python; the NumPy reference is timed from Python. Run with::

    python benchmarks/bench_contact.py [--repeat N]
"""

from __future__ import annotations

import argparse
import time

import numba
import numpy as np

from shcsnake.channels import straight_channel, uneven_channel
from shcsnake.config import load_config
from shcsnake.contact import monotone_wall_forces, monotone_wall_forces_numpy, pack


@numba.njit
def _loop(reps, xc, yc, th, vx, vy, om, hl, e1, wx, wl, wh, p, fx, fy, tau, nc):
    count = 0
    for _ in range(reps):
        count += monotone_wall_forces(
            xc, yc, th, vx, vy, om, hl, e1, wx, wl, wh, p, fx, fy, tau, nc
        )
    return count


def _robot_on_wall(walls, x_tail, half_length, e1, depth):
    """Link CMs and angles for a robot resting on the lower wall.

    Each link lies along the wall's chord under it and is lowered until its deepest
    outline point is ``depth`` inside the wall. On a straight wall the whole lower
    side touches; on a rough one only the local crests do.
    """
    from shcsnake.contact import link_outline

    n = half_length.size
    xc, yc, th = np.empty(n), np.empty(n), np.empty(n)
    x = x_tail
    for i, l in enumerate(half_length):
        y0, y1 = np.interp([x, x + 2 * l], walls.x, walls.y_lower)
        th[i] = np.arctan2(y1 - y0, 2 * l)
        c, s = np.cos(th[i]), np.sin(th[i])
        xc[i] = x + l * c
        a, b, _ = link_outline(l, e1, 0.01)
        rx, ry = a * c - b * s, a * s + b * c
        yc[i] = np.max(np.interp(xc[i] + rx, walls.x, walls.y_lower) - ry) - depth
        x += 2 * l * c
    return xc, yc, th


def _time(fn, reps, rounds=5):
    """Best of ``rounds`` timings, in µs per call (robust to a busy machine)."""
    best = np.inf
    for _ in range(rounds):
        t0 = time.perf_counter()
        fn(reps)
        best = min(best, (time.perf_counter() - t0) / reps)
    return best * 1e6


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=50_000, help="kernel calls")
    args = ap.parse_args(argv)
    cfg = load_config()
    hl = np.asarray(cfg["robot"]["half_length"], dtype=np.float64)
    e1 = float(cfg["robot"]["e1"])
    p = pack(cfg["contact"])
    rng = np.random.default_rng(0)
    n = hl.size
    uneven = uneven_channel(0, cfg["seed"], cfg["uneven"])
    cases = {
        "straight 0.25 m, on wall": (straight_channel(0.25), -0.5, 0.0005),
        "uneven #0, on wall": (uneven, 3.0, 5e-4),
        "uneven #0, 5 mm into wall": (uneven, 3.0, 5e-3),
        "straight 0.70 m, free": (straight_channel(0.70), -0.5, -0.1),
    }
    print(
        f"{'case':30s} {'contacts':>8s} {'njit loop':>10s} {'python':>8s} {'numpy':>9s}"
    )
    for name, (walls, x_tail, depth) in cases.items():
        xc, yc, th = _robot_on_wall(walls, x_tail, hl, e1, depth)
        if depth < 0:  # free: centre the robot on the channel axis
            yc[:] = 0.0
            th[:] = 0.0
        vx, vy, om = rng.normal(0.0, 0.01, (3, n))
        out = [np.empty(n) for _ in range(4)]
        a = (xc, yc, th, vx, vy, om, hl, e1, walls.x, walls.y_lower, walls.y_upper, p)
        count = monotone_wall_forces(*a, *out)
        ref = monotone_wall_forces_numpy(*a)
        assert count == ref[3] and np.allclose(out[0], ref[0], rtol=1e-12, atol=1e-12)
        _loop(10, *a, *out)  # warm-up
        t_loop = _time(lambda r, a=a, out=out: _loop(r, *a, *out), args.repeat)

        def py_calls(r, a=a, out=out):
            for _ in range(r):
                monotone_wall_forces(*a, *out)

        t_py = _time(py_calls, max(args.repeat // 10, 1))

        def np_calls(r, a=a):
            for _ in range(r):
                monotone_wall_forces_numpy(*a)

        t_np = _time(np_calls, 50, rounds=3)
        print(f"{name:30s} {count:8d} {t_loop:8.2f}µs {t_py:6.2f}µs {t_np:7.0f}µs")


if __name__ == "__main__":
    main()
