"""Channel walls: straight channels (§2.3.2) and seeded uneven channels (§2.3.3).

Walls are two polylines sharing their x vertices (SPEC §4). Outside ``[x[0], x[-1]]``
both walls continue flat at their end values, which is also how the contact kernel
(:mod:`shcsnake.contact`) and :func:`numpy.interp` extend them.

Uneven channels are data: :func:`generate_uneven_channels` returns one row per wall
vertex and :func:`write_channels` stores them as parquet with the seed and the
generator parameters in the schema metadata, so a simulation reads the exact walls
back with :func:`read_channel`.

Generator (paper §2.3.3, SPEC §4)
---------------------------------
Channel ``c`` draws from ``shcsnake.seeds.rng(seed, "channels", c)``, i.e.
``default_rng(SeedSequence(seed, spawn_key=(7, c)))``, so it does not depend on how many
channels are generated. A straight lead-in of length
``lead_in_length`` and width ``lead_in_width`` starts at x = 0 (vertices every ``dx``).
After it, vertex i sits at ``x_i = x_{i-1} + dx`` and each wall takes an independent
step ``y_i = y_{i-1} + N(0, sigma)`` (upper drawn first). The pair is redrawn while

* the walls are more than ``width_max`` apart at ``x_i``, or
* (``width_min_rule: euclidean``, SPEC's first choice) either new point is closer than
  ``width_min`` to the opposite boundary. The boundary is
  the opposite polyline itself (its vertices *and* segments, including the segment to
  the new opposite point). We also check the opposite *old* vertices against the two new
  segments, so the Euclidean distance between the two polylines is at least
  ``width_min`` everywhere, not only at vertices. Only vertices within ``width_min`` in
  x (plus one) can be that close, so the check uses a short window.
* (``width_min_rule: vertical``, the default: the reading the sensitivity study chose,
  SPEC §10, docs/fidelity.md) the walls are less than
  ``width_min`` apart at ``x_i``: the paper checks W_max as "the distance between
  y_upper,i and y_lower,i", and this reads its W_min sentence ("the distance between
  y_upper,i or y_lower,i and any point on the opposite boundary") the same vertical
  way. Bends can then be narrower than W_min measured across the channel.

Fallback when stuck: after ``max_redraws`` rejected draws at one vertex, the last
``backtrack`` random vertices are dropped and regenerated, continuing the same random
stream (so the result is still a deterministic function of the seed). After
``max_backtracks`` such restarts in one channel, a stuck vertex copies the previous pair
(a flat step). A flat step always satisfies both rules when the previous vertices do:
it keeps the width, and it moves each new point away in x from every old opposite point.
With the paper's parameters neither fallback triggers in practice. The number of
redraws, backtracks and flat steps is kept in ``DataFrame.attrs["generator_stats"]``.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np

from shcsnake import seeds
from shcsnake.io import atomic_path, read_parquet_metadata, write_parquet

if TYPE_CHECKING:
    import pandas as pd

__all__ = [
    "CHANNEL_PARAM_KEYS",
    "GeneratorStats",
    "Walls",
    "channel_params",
    "channel_width_profile",
    "generate_uneven_channels",
    "read_channel",
    "read_channels",
    "read_channels_metadata",
    "straight_channel",
    "uneven_channel",
    "validate_walls",
    "write_channels",
]

#: Keys of ``config["uneven"]`` the generator uses (the others are ignored).
CHANNEL_PARAM_KEYS = (
    "lead_in_length",
    "lead_in_width",
    "dx",
    "sigma",
    "width_min",
    "width_max",
    "length",
    "width_min_rule",
)
#: Values of ``width_min_rule`` (the first is the default when the key is absent).
WIDTH_MIN_RULES = ("vertical", "euclidean")

# loop guards of the generator (see the module docstring)
MAX_REDRAWS = 1000
BACKTRACK = 8
MAX_BACKTRACKS = 100


class Walls(NamedTuple):
    """Two channel walls as polylines on shared vertices.

    Attributes
    ----------
    x : (m,) float64, m
        Strictly increasing vertex abscissae.
    y_lower, y_upper : (m,) float64, m
        Lower and upper wall ordinates at ``x``. Flat extension outside ``[x[0], x[-1]]``.
    """

    x: np.ndarray
    y_lower: np.ndarray
    y_upper: np.ndarray


class GeneratorStats(NamedTuple):
    """Counters of the uneven-channel generator (how often the rules bit)."""

    redraws: int
    backtracks: int
    flat_steps: int


def validate_walls(walls: Walls) -> Walls:
    """Return ``walls`` as C-contiguous float64 arrays, or raise ``ValueError``."""
    x = np.ascontiguousarray(walls.x, dtype=np.float64)
    lo = np.ascontiguousarray(walls.y_lower, dtype=np.float64)
    hi = np.ascontiguousarray(walls.y_upper, dtype=np.float64)
    if x.ndim != 1 or x.size < 1:
        raise ValueError(f"walls.x must be a non-empty 1-D array, got shape {x.shape}")
    if lo.shape != x.shape or hi.shape != x.shape:
        raise ValueError(
            f"walls.y_lower and walls.y_upper must have shape {x.shape}, "
            f"got {lo.shape} and {hi.shape}"
        )
    if not (np.isfinite(x).all() and np.isfinite(lo).all() and np.isfinite(hi).all()):
        raise ValueError("walls must be finite")
    if x.size > 1 and not np.all(np.diff(x) > 0):
        raise ValueError("walls.x must be strictly increasing")
    return Walls(x, lo, hi)


def straight_channel(width: float, x_start: float = -5.0, x_end: float = 60.0) -> Walls:
    """Straight channel of ``width`` (m) centred on y = 0 (§2.3.2): walls at ±width/2.

    >>> straight_channel(0.3).y_upper
    array([0.15, 0.15])
    """
    if not (np.isfinite(width) and width > 0):
        raise ValueError(f"width must be a positive number (m), got {width!r}")
    if not x_end > x_start:
        raise ValueError(f"x_end ({x_end}) must exceed x_start ({x_start})")
    half = 0.5 * float(width)
    return Walls(
        np.array([x_start, x_end], dtype=np.float64),
        np.full(2, -half),
        np.full(2, half),
    )


def _validate_params(params: Mapping[str, Any]) -> dict[str, Any]:
    numeric = CHANNEL_PARAM_KEYS[:-1]
    missing = [k for k in numeric if k not in params]
    if missing:
        raise ValueError(f"uneven-channel params lack {missing}")
    p: dict[str, Any] = {k: float(params[k]) for k in numeric}
    rule = params.get("width_min_rule", WIDTH_MIN_RULES[0])
    if rule not in WIDTH_MIN_RULES:
        raise ValueError(
            f"params['width_min_rule'] must be one of {WIDTH_MIN_RULES}, got {rule!r}"
        )
    p["width_min_rule"] = rule
    for k in ("lead_in_length", "lead_in_width", "dx", "width_min", "width_max"):
        if not p[k] > 0:
            raise ValueError(f"params['{k}'] must be positive, got {p[k]}")
    if p["sigma"] < 0:
        raise ValueError(f"params['sigma'] must be >= 0, got {p['sigma']}")
    if not p["width_max"] > p["width_min"]:
        raise ValueError(
            f"params['width_max'] ({p['width_max']}) must exceed "
            f"params['width_min'] ({p['width_min']})"
        )
    if not p["width_min"] <= p["lead_in_width"] <= p["width_max"]:
        raise ValueError(
            f"params['lead_in_width'] ({p['lead_in_width']}) must lie in "
            f"[width_min, width_max] = [{p['width_min']}, {p['width_max']}]"
        )
    if not p["length"] > p["lead_in_length"]:
        raise ValueError(
            f"params['length'] ({p['length']}) must exceed "
            f"params['lead_in_length'] ({p['lead_in_length']})"
        )
    return p


def channel_params(params: Mapping[str, Any]) -> dict[str, Any]:
    """The generator's parameters of ``params`` (``config["uneven"]``), checked: the
    ValueError :func:`uneven_channel` would raise, without drawing a channel."""
    return _validate_params(params)


def _check_seed(seed: int) -> int:
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise ValueError(f"seed must be a non-negative integer, got {seed!r}")
    return int(seed)


def _point_segment_d2(px, py, ax, ay, bx, by):
    """Squared distance from points (px, py) to segments a-b (all broadcast arrays)."""
    ux, uy = bx - ax, by - ay
    wx, wy = px - ax, py - ay
    uu = ux * ux + uy * uy
    s = np.clip((wx * ux + wy * uy) / np.where(uu > 0, uu, 1.0), 0.0, 1.0)
    ex, ey = wx - s * ux, wy - s * uy
    return ex * ex + ey * ey


def _pair_ok(x, yu, yl, i, lo, wmin2, wmax, vertical=False):
    """Whether vertex pair i (already stored at index i) obeys both width rules."""
    if yu[i] - yl[i] > wmax:
        return False
    if vertical:
        return bool(yu[i] - yl[i] >= math.sqrt(wmin2))
    xs = x[lo : i + 1]
    u = yu[lo : i + 1]
    d = yl[lo : i + 1]
    # fast accept: every upper point of the window is width_min above every lower one
    if u.min() - d.max() >= math.sqrt(wmin2):
        return True
    xi, xm = x[i], x[i - 1]
    # new points against the opposite polyline's segments in the window
    d2 = _point_segment_d2(xi, yu[i], xs[:-1], d[:-1], xs[1:], d[1:])
    if d2.min() < wmin2:
        return False
    d2 = _point_segment_d2(xi, yl[i], xs[:-1], u[:-1], xs[1:], u[1:])
    if d2.min() < wmin2:
        return False
    # old opposite vertices against the two new segments
    d2 = _point_segment_d2(xs[:-1], u[:-1], xm, yl[i - 1], xi, yl[i])
    if d2.min() < wmin2:
        return False
    d2 = _point_segment_d2(xs[:-1], d[:-1], xm, yu[i - 1], xi, yu[i])
    return bool(d2.min() >= wmin2)


def _uneven_channel(
    channel: int,
    seed: int,
    p: dict[str, float],
    max_redraws: int,
    backtrack: int,
    max_backtracks: int,
) -> tuple[Walls, GeneratorStats]:
    dx = p["dx"]
    n_lead = max(1, round(p["lead_in_length"] / dx))
    n_walk = math.ceil((p["length"] - p["lead_in_length"]) / dx - 1e-9)
    m = n_lead + 1 + n_walk
    x = np.empty(m)
    x[: n_lead + 1] = np.linspace(0.0, p["lead_in_length"], n_lead + 1)
    x[n_lead + 1 :] = p["lead_in_length"] + dx * np.arange(1, n_walk + 1)
    yu = np.full(m, 0.5 * p["lead_in_width"])
    yl = -yu
    wmin2 = p["width_min"] ** 2
    wmax = p["width_max"]
    window = math.ceil(p["width_min"] / dx) + 1  # vertices that can be width_min close
    vertical = p.get("width_min_rule") == "vertical"
    rng = seeds.rng(seed, "channels", channel)

    redraws = backtracks = flat_steps = 0
    first = n_lead + 1
    i = first
    while i < m:
        lo = max(0, i - window)
        for _ in range(max_redraws):
            du, dl = rng.normal(0.0, p["sigma"], size=2)
            yu[i] = yu[i - 1] + du
            yl[i] = yl[i - 1] + dl
            if _pair_ok(x, yu, yl, i, lo, wmin2, wmax, vertical):
                break
            redraws += 1
        else:  # stuck at vertex i
            if backtracks < max_backtracks and i > first:
                backtracks += 1
                i = max(first, i - backtrack)
                continue
            flat_steps += 1
            yu[i] = yu[i - 1]
            yl[i] = yl[i - 1]
        i += 1
    return Walls(x, yl, yu), GeneratorStats(redraws, backtracks, flat_steps)


def uneven_channel(
    channel: int,
    seed: int,
    params: Mapping[str, Any],
    *,
    max_redraws: int = MAX_REDRAWS,
    backtrack: int = BACKTRACK,
    max_backtracks: int = MAX_BACKTRACKS,
) -> Walls:
    """Uneven channel number ``channel`` of root ``seed`` (§2.3.3, SPEC §4).

    Parameters
    ----------
    channel : int
        Channel index c >= 0; the generator is ``seeds.rng(seed, "channels", c)``.
    seed : int
        Root seed (non-negative).
    params : mapping
        ``config["uneven"]``: ``lead_in_length``, ``lead_in_width``, ``dx``, ``sigma``,
        ``width_min``, ``width_max``, ``length`` (m).
    max_redraws, backtrack, max_backtracks : int, optional
        Loop guards (see the module docstring): redraws per vertex before backtracking
        ``backtrack`` vertices, and backtracks per channel before flat steps.

    Returns
    -------
    Walls
        Vertices from x = 0 to at least ``length`` every ``dx``.
    """
    return _uneven_channel(
        _check_channel(channel),
        _check_seed(seed),
        _validate_params(params),
        int(max_redraws),
        int(backtrack),
        int(max_backtracks),
    )[0]


def _check_channel(channel: int) -> int:
    if isinstance(channel, bool) or not isinstance(channel, int | np.integer):
        raise ValueError(f"channel must be a non-negative integer, got {channel!r}")
    if channel < 0:
        raise ValueError(f"channel must be a non-negative integer, got {channel!r}")
    return int(channel)


def generate_uneven_channels(
    n: int, seed: int, params: Mapping[str, Any], *, progress: bool = False
) -> pd.DataFrame:
    """Channels 0 … n−1 of root ``seed`` as a tidy frame, one row per wall vertex.

    Columns: ``channel`` (int64), ``x``, ``y_lower``, ``y_upper`` (float64, m) and
    ``seed`` (int64). ``attrs`` holds ``seed``, ``params`` and ``generator_stats``.
    ``progress`` shows a tqdm bar on stderr.
    """
    import pandas as pd

    if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 1:
        raise ValueError(f"n must be a positive integer, got {n!r}")
    seed = _check_seed(seed)
    p = _validate_params(params)
    it = range(int(n))
    if progress:
        import sys

        from tqdm import tqdm

        it = tqdm(it, desc="channels", unit="ch", file=sys.stderr)
    frames, stats = [], {}
    for c in it:
        w, st = _uneven_channel(c, seed, p, MAX_REDRAWS, BACKTRACK, MAX_BACKTRACKS)
        stats[c] = st._asdict()
        frames.append(
            pd.DataFrame(
                {
                    "channel": np.full(w.x.size, c, dtype=np.int64),
                    "x": w.x,
                    "y_lower": w.y_lower,
                    "y_upper": w.y_upper,
                }
            )
        )
    df = pd.concat(frames, ignore_index=True)
    df["seed"] = np.int64(seed)
    df.attrs.update(seed=seed, params=p, generator_stats=stats)
    return df


def write_channels(
    df: pd.DataFrame,
    path: str | os.PathLike,
    *,
    seed: int | None = None,
    params: Mapping[str, Any] | None = None,
) -> Path:
    """Write channels atomically to parquet (temp file in the same directory + replace).

    The seed, the generator parameters (default: ``df.attrs``) and the generator's
    statistics go into the schema metadata (``shcsnake.io.write_parquet``).
    """
    required = ["channel", "x", "y_lower", "y_upper"]
    missing = [c for c in required if c not in df.columns]
    if missing:
        raise ValueError(f"channels frame lacks columns {missing}")
    seed = df.attrs.get("seed") if seed is None else seed
    params = df.attrs.get("params") if params is None else params
    from shcsnake import __version__

    meta = {
        "seed": seed,
        "params": dict(params) if params else None,
        "generator_stats": {
            str(k): v for k, v in df.attrs.get("generator_stats", {}).items()
        },
        "version": __version__,
        "generator": "numpy default_rng(SeedSequence(seed, spawn_key="
        f"({seeds.NAMESPACES['channels']}, channel)))",
    }
    frame = df.reset_index(drop=True)
    atomic_path(path, lambda tmp: write_parquet(frame, tmp, meta, "snappy"))
    return Path(path)


def read_channels_metadata(path: str | os.PathLike) -> dict[str, Any]:
    """The metadata :func:`write_channels` stores (seed, params, generator_stats, ...)."""
    return read_parquet_metadata(path)


def read_channels(path: str | os.PathLike) -> pd.DataFrame:
    """Read a channels parquet; ``attrs`` gets the seed and params from its metadata."""
    import pandas as pd

    df = pd.read_parquet(path)
    meta = read_channels_metadata(path)
    df.attrs.update({k: meta[k] for k in ("seed", "params") if k in meta})
    return df


def read_channel(path_or_df: str | os.PathLike | pd.DataFrame, channel: int) -> Walls:
    """Walls of one channel from a channels frame or parquet file."""
    import pandas as pd

    channel = _check_channel(channel)
    if isinstance(path_or_df, pd.DataFrame):
        df = path_or_df[path_or_df["channel"] == channel]
    else:
        df = pd.read_parquet(
            path_or_df,
            columns=["channel", "x", "y_lower", "y_upper"],
            filters=[("channel", "==", channel)],
        )
    if df.empty:
        raise ValueError(f"channel {channel} not found")
    df = df.sort_values("x")
    return validate_walls(
        Walls(
            df["x"].to_numpy(np.float64),
            df["y_lower"].to_numpy(np.float64),
            df["y_upper"].to_numpy(np.float64),
        )
    )


def channel_width_profile(walls: Walls) -> pd.DataFrame:
    """Per-vertex widths of a channel.

    Columns: ``x``; ``width`` = y_upper − y_lower (vertical gap); ``centre`` (m);
    ``clearance_upper`` / ``clearance_lower``, the Euclidean distance from the
    upper (lower) vertex to the whole opposite polyline (vertices and segments).
    ``clearance`` is their minimum, the quantity the W_min rule bounds.
    """
    import pandas as pd

    x, lo, hi = validate_walls(walls)
    if x.size == 1:
        cu = cl = hi - lo
    else:
        ax, bx = x[:-1][None, :], x[1:][None, :]
        cu = np.sqrt(
            _point_segment_d2(
                x[:, None], hi[:, None], ax, lo[:-1][None, :], bx, lo[1:][None, :]
            ).min(axis=1)
        )
        cl = np.sqrt(
            _point_segment_d2(
                x[:, None], lo[:, None], ax, hi[:-1][None, :], bx, hi[1:][None, :]
            ).min(axis=1)
        )
    return pd.DataFrame(
        {
            "x": x,
            "width": hi - lo,
            "centre": 0.5 * (hi + lo),
            "clearance_upper": cu,
            "clearance_lower": cl,
            "clearance": np.minimum(cu, cl),
        }
    )
