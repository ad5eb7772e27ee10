"""The claims' metrics of the uneven channels (paper §3.3, Table 5): valid runs,
progress classes, velocities and costs of transport, and the statistics of
``shcsnake stats`` (Kruskal–Wallis, Dunn–Šidák, BCa bounds with their Monte-Carlo
error).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pandas as pd

from shcsnake.claim_metrics.core import (
    ALPHA,
    Inputs,
    Missing,
    Ours,
    as_str,
    experiment_runs,
    get_column,
    metric,
    relative_pct,
)
from shcsnake.progress import (
    PROGRESS_CATEGORIES,
    progress_percentages,
    valid_uneven_runs,
)


def _uneven(inp: Inputs, c: str) -> pd.DataFrame:
    """The valid uneven-channel runs of ``c`` (Missing if ``c`` has no uneven run)."""
    un = experiment_runs(inp, "uneven")
    r = un[as_str(un["controller"]) == c]
    if r.empty:
        raise Missing(f"no uneven runs of {c}")
    get_column(r, "status")
    return valid_uneven_runs(r)


def _progress_pct(inp: Inputs, c: str, cat: str) -> float:
    return _progress_count(inp, c, cat).value


def _progress_count(inp: Inputs, c: str, cat: str) -> Ours:
    """% of ``c``'s valid uneven runs in ``cat``, with the count (runs in ``cat``, runs)."""
    r = _uneven(inp, c)
    if r.empty:
        return Ours(np.nan, count=(0, 0))
    k = int((as_str(get_column(r, "progress")) == cat).sum())
    pct = float(progress_percentages(r, [c]).loc[c, cat])
    return Ours(pct, None, f"{k}/{len(r)} valid runs", count=(k, len(r)))


def _bca(inp: Inputs, value: str, c: str, col: str) -> float:
    b = inp.stat(value, "bca")
    r = b[as_str(b["group"]) == c]
    if r.empty:
        raise Missing(f"stats/{value}/bca.csv has no group {c}")
    return float(r[col].iloc[0])


def _mean_v(inp: Inputs, c: str) -> float:
    """Mean uneven-channel velocity: from bca.csv, else from the run rows."""
    try:
        return _bca(inp, "v_avg", c, "mean")
    except Missing:
        return float(get_column(_uneven(inp, c), "v_avg").mean())


def _dunn(inp: Inputs, value: str, a: str, b: str) -> tuple[float, float, float]:
    """(Šidák-adjusted p, mean rank of a − mean rank of b, signed z: + if a higher)."""
    d = inp.stat(value, "dunn")
    ga, gb = as_str(d["group_a"]), as_str(d["group_b"])
    for sel, sign in (((ga == a) & (gb == b), 1.0), ((ga == b) & (gb == a), -1.0)):
        hit = d[sel]
        if len(hit):
            diff = sign * float(hit["mean_rank_diff"].iloc[0])
            z = sign * float(hit["z"].iloc[0]) if "z" in hit else np.nan
            return float(hit["p_adj"].iloc[0]), diff, z
    raise Missing(f"stats/{value}/dunn.csv has no pair {a}–{b}")


@metric
def n_channels(inp: Inputs) -> Ours:
    """Most uneven channels run by any controller."""
    un = experiment_runs(inp, "uneven")
    key = "channel" if "channel" in un.columns else "environment"
    n = un.groupby(as_str(un["controller"]), observed=True)[key].nunique()
    return Ours(int(n.max()), None, ", ".join(f"{c} {k}" for c, k in n.items()))


@metric
def n_valid(inp: Inputs, controller: str) -> Ours:
    """Valid (not excluded) uneven runs of ``controller``, with (valid, channels run)."""
    valid = len(_uneven(inp, controller))
    un = experiment_runs(inp, "uneven")
    total = int((as_str(un["controller"]) == controller).sum())
    return Ours(float(valid), None, f"{valid}/{total} channels", count=(valid, total))


@metric
def progress_percentage(inp: Inputs, controller: str, category: str) -> Ours:
    """% of ``controller``'s valid uneven runs in progress ``category`` (Table 5)."""
    if category not in PROGRESS_CATEGORIES:
        raise ValueError(f"unknown progress category {category!r}")
    return _progress_count(inp, controller, category)


@metric
def progress_gap(inp: Inputs, a: str, b: str, category: str) -> float:
    """Percentage points of runs in ``category``: a − b."""
    return _progress_pct(inp, a, category) - _progress_pct(inp, b, category)


@metric
def bca_bound(inp: Inputs, value: str, controller: str, bound: str) -> Ours | float:
    """The ``lower`` or ``upper`` 95 % BCa bound of the mean ``value`` (Table 5).

    With the bound's Monte-Carlo error in ``bca.csv`` (``<bound>_mcse``), the value is
    rounded to the decimals that error supports and carries it.
    """
    from shcsnake.stats import format_with_error, round_to_error

    b = _bca(inp, value, controller, bound)
    try:
        e = _bca(inp, value, controller, f"{bound}_mcse")
    except KeyError:  # a bca.csv without Monte-Carlo errors
        return b
    if not math.isfinite(e):
        return b
    n = int(_bca(inp, value, controller, "mc_replicates"))
    return Ours(
        round_to_error(b, e),
        None,
        f"{format_with_error(b, e)} (Monte-Carlo error over {n} bootstrap seeds)",
        error=e,
    )


def _distance(r: pd.DataFrame) -> pd.Series:
    """Forward distance after entering the uneven section ≈ v_avg (duration − t_start)."""
    d = get_column(r, "v_avg") * (get_column(r, "duration") - get_column(r, "t_start"))
    return pd.Series(d.to_numpy(), index=get_column(r, "channel").to_numpy())


@metric
def paired_further(inp: Inputs, base: str) -> Ours:
    """% of channels valid for both where base_T gets further than base."""
    db, dt = _distance(_uneven(inp, base)), _distance(_uneven(inp, base + "_T"))
    both = db.index.intersection(dt.index)
    if not len(both):
        return Ours(np.nan, None, "no channel valid for both")
    n = int((dt[both] > db[both]).sum())
    return Ours(100.0 * n / len(both), None, f"{n}/{len(both)} paired channels")


@metric
def most_continual(inp: Inputs, controller: str) -> Ours:
    """``controller``'s continual %; ok when no study controller has more."""
    pct = {c: _progress_pct(inp, c, "continual") for c in inp.controllers}
    best = max(pct, key=lambda c: -np.inf if np.isnan(pct[c]) else pct[c])
    return Ours(
        pct[controller],
        best == controller,
        ", ".join(f"{c} {v:.3g}" for c, v in pct.items()),
    )


def _untrapped_mean(inp: Inputs, c: str) -> float:
    r = _uneven(inp, c)
    return float(
        r.loc[as_str(get_column(r, "progress")) == "continual", "v_avg"].mean()
    )


@metric
def untrapped_velocity_gap(inp: Inputs, a: str, b: str) -> Ours:
    """Mean velocity of the continual runs: a − b (m/s)."""
    va, vb = _untrapped_mean(inp, a), _untrapped_mean(inp, b)
    return Ours(va - vb, None, f"continual runs: {a} {va:.3g}, {b} {vb:.3g} m/s")


@metric
def untrapped_best(inp: Inputs, controller: str) -> Ours:
    """Mean velocity of ``controller``'s continual runs; ok when it is the highest."""
    v = {c: _untrapped_mean(inp, c) for c in inp.controllers}
    finite = {c: x for c, x in v.items() if np.isfinite(x)}
    best = max(finite, key=finite.get) if finite else None
    return Ours(
        v[controller],
        best == controller,
        ", ".join(f"{c} {x:.3g}" for c, x in v.items()),
    )


def _sd(inp: Inputs, c: str) -> float:
    return float(get_column(_uneven(inp, c), "v_avg").std(ddof=1))


@metric
def sd_ratio(inp: Inputs, controllers: Sequence[str], reference: str) -> Ours:
    """Smallest SD of v among ``controllers`` over the reference's SD."""
    s = {c: _sd(inp, c) for c in (*controllers, reference)}
    return Ours(
        min(s[c] for c in controllers) / s[reference],
        None,
        "SD of v: " + ", ".join(f"{c} {x:.3g}" for c, x in s.items()),
    )


@metric
def max_velocity_ratio(inp: Inputs, controllers: Sequence[str], reference: str) -> Ours:
    """Smallest maximal v among ``controllers`` over the reference's maximal v."""
    m = {c: float(get_column(_uneven(inp, c), "v_avg").max())
         for c in (*controllers, reference)}  # fmt: skip
    return Ours(
        min(m[c] for c in controllers) / m[reference],
        None,
        "max v: " + ", ".join(f"{c} {x:.3g}" for c, x in m.items()),
    )


@metric
def kruskal_p(inp: Inputs, value: str) -> Ours:
    """p of the Kruskal–Wallis test of ``value``."""
    k = inp.stat(value, "kruskal")
    if k.empty:
        raise Missing(f"stats/{value}/kruskal.csv is empty")
    r = k.iloc[0]
    return Ours(
        float(r["p"]),
        None,
        f"H = {float(r['H']):.4g}, n = {float(r['n_total']):.0f}",
        statistic=float(r["H"]),
    )


@metric
def dunn_p(inp: Inputs, value: str, a: str, b: str, direction: int | None) -> Ours:
    """Šidák-adjusted Dunn p of a vs b; ``direction`` +1: a ranks higher, −1: lower.

    With a direction, a significant result must point that way (``ok``).
    """
    p, d, z = _dunn(inp, value, a, b)
    ok = None
    if direction is not None and p < ALPHA:
        ok = bool(np.sign(d) == direction)
    return Ours(p, ok, f"mean-rank diff ({a} − {b}) {d:+.4g}", statistic=z)


@metric
def mean_velocity_change(
    inp: Inputs, controllers: Sequence[str], reference: str
) -> Ours:
    """100 (v̄/v̄_ref − 1) of the mean uneven velocity (several controllers: pooled runs)."""
    if len(controllers) == 1:
        va = _mean_v(inp, controllers[0])
    else:  # pooled runs of several controllers
        va = float(
            pd.concat(
                [get_column(_uneven(inp, c), "v_avg") for c in controllers]
            ).mean()
        )
    vb = _mean_v(inp, reference)
    return Ours(
        relative_pct(va, vb),
        None,
        f"mean v {'+'.join(controllers)} {va:.4g}, {reference} {vb:.4g} m/s",
    )


@metric
def uneven_extreme(inp: Inputs, controller: str, column: str, how: str) -> float:
    """``min`` or ``max`` of ``column`` over ``controller``'s valid uneven runs."""
    x = get_column(_uneven(inp, controller), column).replace([np.inf, -np.inf], np.nan)
    return float(x.min() if how == "min" else x.max())
