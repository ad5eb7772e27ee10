"""Seeded bend (S) and junction (T) channels of the ``bends`` experiment (issue 22; the
paper's §4 future work: "environments with abrupt directional changes or multiple
paths, such as S or T-shaped channels").

Both kinds are built around a centre line sampled every ``dx`` of arc length, with
the walls offset from it along its normal n = (−sin h, cos h) (h: the centre line's
heading) by u (left wall) and d (right wall), u > d. The offsets follow the uneven
generator's rules (:mod:`shcsnake.channels`, §2.3.3): a straight lead-in of
``lead_in_width`` along +x from x = 0, then each wall takes an independent step
N(0, ``sigma``) per vertex (left drawn first), redrawn while the width u − d leaves
[``width_min``, ``width_max``] (the vertical rule, measured along the normal) or the
walls' midline (u + d)/2 drifts more than ``max_drift`` from the centre line (a rule
of ours: it keeps the centre line a meaningful path and the inner wall of a bend away
from the bend's centre); after ``max_redraws`` rejections the step is flat.

S channel ``c`` (``seeds.rng(seed, "channels_s", c)``)
    lead-in, then ``n_bends`` arcs (an integer drawn in the range) of alternating
    sign (the first one's sign drawn), each of angle ``bend_angle`` (deg) and radius
    ``bend_radius`` (m) drawn uniformly in their ranges and preceded by a straight of
    ``straight_length``, then an exit straight of ``exit_length``.
T channel ``c`` (``seeds.rng(seed, "channels_t", c)``)
    lead-in and a rough stem of ``stem_length`` along +x, then ``junction_margin`` of
    straight walls to the junction at x_j: a box [x_j, x_j + w_x] across the stem's end
    (w_x = ``lead_in_width``) from which two exits, of ``exit_length`` each, leave
    along +y and −y, straight for ``junction_margin`` and rough after. The walls are
    three chains: the stem's left wall with the +y exit's near bank, its right wall
    with the −y exit's near bank, and the far bank of both exits across the stem.

The walls are :class:`shcsnake.contact.polyline.PolyWalls` chains (water on their
left), the stem's start extended 1 m back along −x; the path is the centre line
(:class:`shcsnake.paths.PolylinePath`; for T a
:class:`~shcsnake.paths.BranchPath`, the stem and its two exits), arc
length 0 at x = 0. A table (:func:`generate_table`) has one row per vertex:
``kind, channel, part (wall | path), index (chain or branch), x, y``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any, NamedTuple

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from shcsnake import _libm, seeds
from shcsnake.contact import polyline
from shcsnake.paths import BranchPath, PolylinePath

__all__ = [
    "KINDS",
    "BendChannel",
    "generate",
    "generate_table",
    "read_channel",
]

KINDS = ("s", "t")
_STAGE = {"s": "channels_s", "t": "channels_t"}
BACK = 1.0  # m, the stem's walls extend this far behind x = 0
MAX_REDRAWS = 200


class BendChannel(NamedTuple):
    """One S or T channel: its kind and number, wall chains and their grid, path."""

    kind: str
    channel: int
    chains: list[NDArray[np.float64]]
    walls: polyline.PolyWalls
    path: PolylinePath | BranchPath
    lead_in_length: float


def _range(p: Mapping[str, Any], key: str) -> tuple[float, float]:
    lo, hi = (float(v) for v in p[key])
    if not (0 <= lo <= hi and math.isfinite(hi)):
        raise ValueError(
            f"bends.{key} must be [lo, hi] with 0 <= lo <= hi, got {p[key]}"
        )
    return lo, hi


def _centre(pieces: list[tuple[float, float]], dx: float):
    """Samples of a centre line from (0, 0) heading +x: pieces (length, curvature).

    Returns xy (m, 2) and heading h (m,) at arc lengths 0, dx, 2 dx, ... up to the
    end (the end itself included)."""
    total = sum(L for L, _ in pieces)
    n = max(int(math.floor(total / dx + 1e-9)), 1)
    s = (
        np.append(np.arange(n + 1) * dx, total)
        if n * dx < total - 1e-9
        else (np.arange(n + 1) * dx)
    )
    xy = np.zeros((s.size, 2))
    h = np.zeros(s.size)
    x0 = y0 = h0 = s0 = 0.0
    k = 0
    for L, kappa in pieces:
        while k < s.size and (s[k] <= s0 + L + 1e-12):
            u = s[k] - s0
            if kappa == 0.0:
                xy[k] = x0 + u * math.cos(h0), y0 + u * math.sin(h0)
                h[k] = h0
            else:
                hk = h0 + kappa * u
                xy[k] = (x0 + (math.sin(hk) - math.sin(h0)) / kappa,
                         y0 - (math.cos(hk) - math.cos(h0)) / kappa)  # fmt: skip
                h[k] = hk
            k += 1
        if kappa == 0.0:
            x0, y0 = x0 + L * math.cos(h0), y0 + L * math.sin(h0)
        else:
            h1 = h0 + kappa * L
            x0 = x0 + (math.sin(h1) - math.sin(h0)) / kappa
            y0 = y0 - (math.cos(h1) - math.cos(h0)) / kappa
            h0 = h1
        s0 += L
    return xy, h, s


def _offsets(rng, n, n_fixed, u0, d0, p):
    """Left and right wall offsets at n vertices: fixed (u0, d0) for the first
    ``n_fixed``, then the uneven generator's walk (module docstring)."""
    u = np.full(n, u0)
    d = np.full(n, d0)
    wmin, wmax, sig, drift = p["width_min"], p["width_max"], p["sigma"], p["max_drift"]
    for i in range(n_fixed, n):
        for _ in range(MAX_REDRAWS):
            du, dd = rng.normal(0.0, sig, size=2)
            ui, di = u[i - 1] + du, d[i - 1] + dd
            if wmin <= ui - di <= wmax and abs(0.5 * (ui + di)) <= drift:
                break
        else:
            ui, di = u[i - 1], d[i - 1]
        u[i], d[i] = ui, di
    return u, d


def _walls_of(xy, h, u, d):
    n = np.column_stack([-_libm.sin(h), _libm.cos(h)])
    return xy + u[:, None] * n, xy + d[:, None] * n


def _join(*parts):
    """Concatenate vertex arrays, dropping a vertex equal to the previous one."""
    out = np.vstack(parts)
    keep = np.ones(len(out), bool)
    keep[1:] = np.hypot(*np.diff(out, axis=0).T) > 1e-12
    return out[keep]


def _check(p: Mapping[str, Any]) -> dict[str, Any]:
    q = {k: float(p[k]) for k in ("dx", "sigma", "width_min", "width_max",
                                  "lead_in_length", "lead_in_width", "max_drift",
                                  "exit_length", "stem_length", "junction_margin")}  # fmt: skip
    for k in ("n_bends", "bend_angle", "bend_radius", "straight_length"):
        q[k] = _range(p, k)
    if not 0 < q["width_min"] < q["width_max"]:
        raise ValueError("bends: need 0 < width_min < width_max")
    if not q["width_min"] <= q["lead_in_width"] <= q["width_max"]:
        raise ValueError("bends.lead_in_width must lie in [width_min, width_max]")
    if not q["bend_radius"][0] > 0.5 * q["width_max"] + q["max_drift"]:
        raise ValueError(
            "bends.bend_radius must exceed width_max / 2 + max_drift (the inner wall "
            "of a bend would cross its centre)"
        )
    if q["n_bends"][0] < 2:
        raise ValueError("bends.n_bends: an S channel has at least two bends")
    if not q["dx"] > 0:
        raise ValueError("bends.dx must be positive")
    return q


def _s_channel(rng, p):
    lo, hi = p["n_bends"]
    n_bends = int(rng.integers(int(lo), int(hi) + 1))
    sign = 1.0 if rng.random() < 0.5 else -1.0
    pieces = [(p["lead_in_length"], 0.0)]
    for _ in range(n_bends):
        pieces.append((float(rng.uniform(*p["straight_length"])), 0.0))
        angle = math.radians(float(rng.uniform(*p["bend_angle"])))
        radius = float(rng.uniform(*p["bend_radius"]))
        pieces.append((angle * radius, sign / radius))
        sign = -sign
    pieces.append((p["exit_length"], 0.0))
    xy, h, s = _centre(pieces, p["dx"])
    n_fixed = int(np.searchsorted(s, p["lead_in_length"], side="right"))
    w = 0.5 * p["lead_in_width"]
    u, d = _offsets(rng, len(s), n_fixed, w, -w, p)
    left, right = _walls_of(xy, h, u, d)
    back = np.array([[-BACK, 0.0]])
    chains = [
        _join(back + [0.0, d[0]], right),
        _join(left[::-1], back + [0.0, u[0]]),
    ]
    return chains, PolylinePath(xy)


def _t_channel(rng, p):
    dx = p["dx"]
    m = p["junction_margin"]
    stem = p["lead_in_length"] + p["stem_length"]
    xy, h, s = _centre([(stem, 0.0)], dx)
    n_fixed = int(np.searchsorted(s, p["lead_in_length"], side="right"))
    w = 0.5 * p["lead_in_width"]
    u, d = _offsets(rng, len(s), n_fixed, w, -w, p)
    xj = stem + m
    left, right = _walls_of(xy, h, u, d)
    left = _join(left, [[xj, u[-1]]])
    right = _join(right, [[xj, d[-1]]])
    wx = p["lead_in_width"]
    xe = xj + 0.5 * wx
    exits = []
    banks = []
    for sgn, y0 in ((1.0, u[-1]), (-1.0, d[-1])):
        cxy, ch, cs = _centre([(p["exit_length"], 0.0)], dx)
        # rotate the +x centre line to heading sgn * 90 degrees, from (xe, y0)
        cxy = np.column_stack([xe - sgn * cxy[:, 1], y0 + sgn * cxy[:, 0]])
        ch = ch + sgn * 0.5 * math.pi
        nf = int(np.searchsorted(cs, m, side="right"))
        eu, ed = _offsets(rng, len(cs), nf, 0.5 * wx, -0.5 * wx, p)
        banks.append(_walls_of(cxy, ch, eu, ed))
        exits.append(_join([[xe, 0.0]], cxy))
    (up_l, up_r), (dn_l, dn_r) = banks
    back = np.array([[-BACK, 0.0]])
    chains = [
        _join(up_l[::-1], left[::-1], back + [0.0, u[0]]),
        _join(back + [0.0, d[0]], right, dn_r),
        _join(dn_l[::-1], up_r),
    ]
    path = BranchPath(PolylinePath(np.array([[0.0, 0.0], [xe, 0.0]])),
                      tuple(PolylinePath(e) for e in exits))  # fmt: skip
    return chains, path


def generate(
    kind: str, channel: int, seed: int, params: Mapping[str, Any]
) -> BendChannel:
    """Channel ``channel`` of ``kind`` ("s" or "t") for root ``seed`` and
    ``config["bends"]`` (module docstring)."""
    if kind not in KINDS:
        raise ValueError(f"kind must be one of {KINDS}, got {kind!r}")
    p = _check(params)
    rng = seeds.rng(seed, _STAGE[kind], channel)
    chains, path = (_s_channel if kind == "s" else _t_channel)(rng, p)
    walls = polyline.build(chains)
    return BendChannel(kind, int(channel), chains, walls, path, p["lead_in_length"])


def generate_table(seed: int, params: Mapping[str, Any]) -> pd.DataFrame:
    """Every S and T channel of ``config["bends"]`` (``n_s``, ``n_t``) as one table:
    one row per vertex, ``kind, channel, part, index, x, y``."""
    frames = []
    for kind, n in (("s", params["n_s"]), ("t", params["n_t"])):
        for c in range(int(n)):
            ch = generate(kind, c, seed, params)
            branches = (
                [ch.path.stem, *ch.path.exits]
                if isinstance(ch.path, BranchPath)
                else [ch.path]
            )
            for part, items in (("wall", ch.chains),
                                ("path", [b.xy for b in branches])):  # fmt: skip
                for i, xy in enumerate(items):
                    frames.append(pd.DataFrame({
                        "kind": kind, "channel": c, "part": part, "index": i,
                        "x": xy[:, 0], "y": xy[:, 1],
                    }))  # fmt: skip
    return pd.concat(frames, ignore_index=True)


def read_channel(table: pd.DataFrame, kind: str, channel: int,
                 lead_in_length: float) -> BendChannel:  # fmt: skip
    """Channel (``kind``, ``channel``) of a table of :func:`generate_table`."""
    rows = table[(table["kind"] == kind) & (table["channel"] == channel)]
    if rows.empty:
        raise ValueError(f"no {kind.upper()} channel {channel} in the channels table")

    def parts(name):
        sub = rows[rows["part"] == name]
        return [g[["x", "y"]].to_numpy(np.float64)
                for _, g in sub.groupby("index", sort=True)]  # fmt: skip

    chains = parts("wall")
    branches = [PolylinePath(xy) for xy in parts("path")]
    path = branches[0] if kind == "s" else BranchPath(branches[0], tuple(branches[1:]))
    return BendChannel(kind, int(channel), chains, polyline.build(chains), path,
                         float(lead_in_length))  # fmt: skip
