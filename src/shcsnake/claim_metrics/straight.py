"""The claims' metrics of the straight channels (paper §3.2): velocity and cost of
transport over the channel widths, per controller and with or without touch.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pandas as pd

from shcsnake.claim_metrics.core import (
    Inputs,
    Missing,
    Ours,
    as_str,
    experiment_runs,
    format_list,
    get_column,
    metric,
)


def _study_order(inp: Inputs, *groups: Sequence[str]) -> list[str]:
    """The controllers of ``groups``, once each, in the study's order."""
    wanted = {c for g in groups for c in g}
    return [c for c in inp.controllers if c in wanted]


def _straight(inp: Inputs, col: str, controllers: Sequence[str]) -> pd.DataFrame:
    """Width × controller table of ``col`` (status ok; NaN elsewhere)."""
    st = experiment_runs(inp, "straight")
    get_column(st, "width"), get_column(st, col)
    ok = st if "status" not in st.columns else st[as_str(st["status"]) == "ok"]
    tab = (
        ok.assign(controller=as_str(ok["controller"]))
        .pivot_table(index="width", columns="controller", values=col, aggfunc="mean")
        .reindex(sorted(st["width"].astype(float).unique()))
    )
    absent = [c for c in controllers if c not in set(as_str(st["controller"]))]
    if absent:
        raise Missing(f"no straight runs of {', '.join(absent)}")
    return tab.reindex(columns=list(controllers))


@metric
def narrowest_max_velocity(inp: Inputs) -> Ours:
    """Highest velocity of any controller in the narrowest channel (m/s)."""
    tab = _straight(inp, "v_avg", inp.controllers)
    w0 = tab.index.min()
    v = tab.loc[w0]
    return Ours(
        float(v.max()), None, f"W = {w0:.2f} m: {format_list(v.to_numpy())} m/s"
    )


def _w_forward(v: pd.Series) -> float:
    pos = v[v > 0]
    return float(pos.index.min()) if len(pos) else np.inf


@metric
def first_forward_width(inp: Inputs, base: str) -> Ours:
    """First width where ``base``'s tactile variant moves forward; ok if below base's."""
    t = base + "_T"
    tab = _straight(inp, "v_avg", (base, t))
    wt, wb = _w_forward(tab[t]), _w_forward(tab[base])
    return Ours(
        wt if math.isfinite(wt) else "never",
        wt < wb,
        f"first forward width: {t} {wt:g} m, {base} {wb:g} m",
    )


@metric
def straight_velocity_gap(inp: Inputs, a: str, b: str) -> Ours:
    """Mean over widths of v(a) − v(b) (m/s)."""
    tab = _straight(inp, "v_avg", (a, b)).dropna()
    d = tab[a] - tab[b]
    return Ours(
        float(d.mean()), None, f"{a} faster at {int((d > 0).sum())}/{len(d)} widths"
    )


@metric
def tactile_cot_lower_share(inp: Inputs, base: str) -> Ours:
    """% of the widths with wall contact where COT(base_T) < COT(base); an undefined
    COT counts as worst.

    Where neither robot touches a wall the tactile term is zero and the two are the
    same controller (equal COTs), so the paper's "consistently lower" can only be
    about the widths where one of them touches (issue 31 §7; before, such widths
    counted as failures).
    """
    t = base + "_T"
    tab = _straight(inp, "cot", (base, t))
    touch = _straight(inp, "contact_fraction", (base, t)).fillna(0.0)
    contact = (touch > 0).any(axis=1)
    tab = tab[tab.notna().any(axis=1) & contact].fillna(np.inf)  # undefined = worst
    if tab.empty:
        return Ours(np.nan, None, "no width with contact and a defined COT")
    share = 100.0 * float((tab[t] < tab[base]).mean())
    n_free = int((~contact).sum())
    return Ours(
        share,
        None,
        f"{len(tab)} widths with contact and a COT ({n_free} without contact left out)",
    )


@metric
def fastest_share(inp: Inputs, controller: str) -> Ours:
    """% of widths where ``controller`` is the fastest study controller."""
    tab = _straight(inp, "v_avg", inp.controllers).dropna()
    best = tab.idxmax(axis=1)
    return Ours(100.0 * float((best == controller).mean()), None, f"{len(tab)} widths")


@metric
def straight_cot_ratio(inp: Inputs, a: str, b: str, widths: str, split: float) -> Ours:
    """Median over widths ``above``/``below`` ``split`` of COT(a)/COT(b) − 1 (%)."""
    if widths not in ("above", "below"):
        raise ValueError(f"widths must be 'above' or 'below', got {widths!r}")
    tab = _straight(inp, "cot", (a, b))
    sel = tab[tab.index > split] if widths == "above" else tab[tab.index < split]
    r = (sel[a] / sel[b]).replace([np.inf, -np.inf], np.nan).dropna()
    if r.empty:
        return Ours(np.nan, None, "no width with both COTs defined")
    return Ours(float(100.0 * (r.median() - 1.0)), None, f"median over {len(r)} widths")


@metric
def cot_lower_share(inp: Inputs, a: str, b: str) -> Ours:
    """% of widths (both COTs defined) where COT(a) < COT(b)."""
    tab = _straight(inp, "cot", (a, b)).dropna()
    n = int((tab[a] < tab[b]).sum())
    return Ours(
        100.0 * n / len(tab) if len(tab) else np.nan, None, f"{n}/{len(tab)} widths"
    )


def _at_width(inp: Inputs, cs: Sequence[str], width: float) -> pd.Series:
    tab = _straight(inp, "v_avg", cs)
    hit = tab[np.isclose(tab.index.astype(float), width)]
    if hit.empty:
        raise Missing(f"no straight runs at W = {width:.2f} m")
    return hit.iloc[0]


@metric
def velocity_at_width(
    inp: Inputs, controllers: Sequence[str], width: float, how: str
) -> Ours:
    """``min`` or ``max`` of the controllers' velocities in the channel of ``width``."""
    v = _at_width(inp, controllers, width)
    val = float(v.min() if how == "min" else v.max())
    return Ours(val, None, ", ".join(f"{c} {x:.3g}" for c, x in v.items()))


@metric
def margin_at_width(
    inp: Inputs, top: Sequence[str], rest: Sequence[str], width: float
) -> Ours:
    """Slowest of ``top`` minus fastest of ``rest`` in the channel of ``width`` (m/s)."""
    v = _at_width(inp, _study_order(inp, top, rest), width)
    margin = min(v[c] for c in top) - max(v[c] for c in rest)
    return Ours(float(margin), None, ", ".join(f"{c} {x:.3g}" for c, x in v.items()))


@metric
def velocity_width_correlation(inp: Inputs) -> Ours:
    """Smallest Spearman ρ(width, v) over the study controllers."""
    tab = _straight(inp, "v_avg", inp.controllers)
    rho = {}
    for c in tab.columns:
        v = tab[c].dropna()
        rho[c] = v.rank().corr(pd.Series(v.index, index=v.index).rank())  # Spearman
    text = ", ".join(f"{c} {r:.2f}" for c, r in rho.items())
    return Ours(float(min(rho.values())), None, f"Spearman ρ(width, v): {text}")
