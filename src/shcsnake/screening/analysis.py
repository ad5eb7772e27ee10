"""The screening's quantities per point, and Morris' indices of them (SPEC §12).

* :func:`point_quantities` / :func:`collect` -- per point and controller, the valid
  runs, mean velocity, mean COT, the three progress classes (Table 5) and what the
  ordering claims need (the SD and maximum of v, the mean v of continual runs), with
  the standard errors of the channel sample; :func:`level_quantities` -- the velocity
  and COT levels over the paper's.
* :func:`morris_indices` -- SALib's :func:`SALib.analyze.morris.analyze` of every
  quantity (mu, mu*, sigma and mu*'s bootstrap interval, seeded by key (12, 1)), with
  the channel sample's noise floor of an elementary effect beside it.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd

from shcsnake import seeds
from shcsnake.screening.design import (
    BASE_POINT,
    BOOTSTRAP_ID,
    ScreeningError,
    parameters,
    point_names,
    problem,
    screening_section,
)

__all__ = [
    "LEVEL_QUANTITIES",
    "MORRIS_COLUMNS",
    "POINT_COLUMNS",
    "QUANTITIES",
    "collect",
    "level_quantities",
    "morris_indices",
    "point_quantities",
    "wide_quantities",
]

#: Table 5's quantities per controller that the Morris analysis screens.
QUANTITIES = ("v_mean", "cot_mean", "continual_pct", "intermittent_pct", "ceased_pct")
#: The levels of velocity and COT over the controllers (ours / the paper's, averaged).
LEVEL_QUANTITIES = ("v_ratio", "cot_ratio")
#: The columns of ``points.csv``: one row per point and controller.
POINT_COLUMNS = (
    "point",
    "controller",
    "n_runs",
    "n_valid",
    "v_mean",
    "v_se",
    "v_sd",
    "v_max",
    "v_continual",
    "cot_mean",
    "cot_se",
    "n_cot",
    "continual_pct",
    "intermittent_pct",
    "ceased_pct",
)


def point_quantities(
    point: str, runs: pd.DataFrame, controllers: Sequence[str]
) -> pd.DataFrame:
    """:data:`POINT_COLUMNS` of one point: a row per controller of ``controllers``.

    ``runs``: the point's uneven run rows under the config's metric readings. The
    means are over the valid runs (SPEC §5, finite values; COT is NaN where a run made
    no progress), the shares over the valid runs (Table 5); ``*_se`` are the standard
    errors of the channel sample (sd / sqrt(n)), ``v_continual`` the mean v of the
    continual runs.
    """
    from shcsnake.progress import PROGRESS_CATEGORIES, valid_uneven_runs

    valid = valid_uneven_runs(runs)
    rows = []
    for c in controllers:
        mine = runs[runs["controller"].astype(str) == c]
        ok = valid[valid["controller"].astype(str) == c]
        v = _finite(ok["v_avg"])
        cot = _finite(ok["cot"])
        progress = ok["progress"].astype(str)
        n = len(ok)
        row: dict[str, Any] = {
            "point": point,
            "controller": c,
            "n_runs": len(mine),
            "n_valid": n,
            "v_mean": _mean(v),
            "v_se": _se(v),
            "v_sd": _sd(v),
            "v_max": float(v.max()) if len(v) else math.nan,
            "v_continual": _mean(_finite(ok.loc[progress == "continual", "v_avg"])),
            "cot_mean": _mean(cot),
            "cot_se": _se(cot),
            "n_cot": len(cot),
        }
        for cat in PROGRESS_CATEGORIES:
            k = int((progress == cat).sum())
            row[f"{cat}_pct"] = 100.0 * k / n if n else math.nan
        rows.append(row)
    return pd.DataFrame(rows, columns=list(POINT_COLUMNS))


def _finite(s: pd.Series) -> np.ndarray:
    x = s.to_numpy(dtype=float, na_value=np.nan)
    return x[np.isfinite(x)]


def _mean(x: np.ndarray) -> float:
    return float(x.mean()) if len(x) else math.nan


def _sd(x: np.ndarray) -> float:
    return float(x.std(ddof=1)) if len(x) > 1 else math.nan


def _se(x: np.ndarray) -> float:
    return _sd(x) / math.sqrt(len(x)) if len(x) > 1 else math.nan


def collect(
    cfg: Mapping[str, Any], tables: Mapping[str, Sequence[pd.DataFrame]]
) -> pd.DataFrame:
    """``points.csv``: :func:`point_quantities` of every point of the design.

    ``tables``: each point's uneven run tables (one per controller), by point name;
    evaluated under ``cfg``'s metric readings as ``shcsnake aggregate`` does. Every
    point of the design must be there, and nothing else.
    """
    import shcsnake
    from shcsnake.aggregate import aggregate_runs
    from shcsnake.metrics import apply_readings

    names = point_names(cfg)
    missing = [p for p in names if p not in tables]
    extra = [p for p in tables if p not in names]
    if missing or extra:
        what = f"missing {missing[:3]}" if missing else f"not in the design {extra[:3]}"
        raise ScreeningError(f"the points' run tables do not match the design: {what}")
    order = shcsnake.controllers(dict(cfg))
    study = list(cfg["uneven"]["controllers"])
    frames = []
    for name in names:
        runs = apply_readings(aggregate_runs(list(tables[name]), order), dict(cfg))
        frames.append(point_quantities(name, runs, study))
    return pd.concat(frames, ignore_index=True)


def _paper_midpoints() -> dict[str, tuple[float, float]]:
    """(velocity, COT) midpoints of the paper's Table 5 intervals, per controller."""
    from shcsnake.tables import PAPER_TABLE5, TABLE5_COLUMNS

    out = {}
    for c, values in PAPER_TABLE5.items():
        t = dict(zip(TABLE5_COLUMNS, values, strict=True))
        out[c] = (
            0.5 * (t["v_lower"] + t["v_upper"]),
            0.5 * (t["cot_lower"] + t["cot_upper"]),
        )
    return out


def level_quantities(points: pd.DataFrame) -> pd.DataFrame:
    """The velocity and COT levels of each point, ours over the paper's.

    ``v_ratio`` (``cot_ratio``): the mean over the controllers the paper's Table 5 has
    of our mean v (COT) over the midpoint of the paper's 95 % interval; 1 is the
    paper's level. Columns ``point, v_ratio, v_ratio_se, cot_ratio, cot_ratio_se``
    (the standard errors from the channel sample's).
    """
    mid = _paper_midpoints()
    rows = []
    for name, g in points.groupby("point", sort=False):
        g = g[g["controller"].isin(list(mid))]
        row: dict[str, Any] = {"point": name}
        for q, col, j in (("v_ratio", "v", 0), ("cot_ratio", "cot", 1)):
            ref = np.array([mid[c][j] for c in g["controller"]])
            mean = g[f"{col}_mean"].to_numpy(dtype=float) / ref
            se = g[f"{col}_se"].to_numpy(dtype=float) / ref
            n = len(ref)
            row[q] = float(mean.mean()) if n else math.nan
            row[f"{q}_se"] = math.sqrt(float((se * se).sum())) / n if n else math.nan
        rows.append(row)
    return pd.DataFrame(rows)


def wide_quantities(points: pd.DataFrame) -> pd.DataFrame:
    """Every screened quantity as a column, one row per point (the design's order):
    ``<controller>.<quantity>`` and ``level.<quantity>``, with their standard errors
    (``...:se``)."""
    cols: dict[str, pd.Series] = {}
    order = list(pd.unique(points["point"]))
    for c in pd.unique(points["controller"]):
        g = points[points["controller"] == c].set_index("point").reindex(order)
        for q in QUANTITIES:
            cols[f"{c}.{q}"] = g[q].astype(float)
            cols[f"{c}.{q}:se"] = _quantity_se(g, q)
    lv = level_quantities(points).set_index("point").reindex(order)
    for q in LEVEL_QUANTITIES:
        cols[f"level.{q}"] = lv[q].astype(float)
        cols[f"level.{q}:se"] = lv[f"{q}_se"].astype(float)
    return pd.DataFrame(cols, index=order)


def _quantity_se(g: pd.DataFrame, q: str) -> pd.Series:
    """Standard error of quantity ``q`` over the channel sample of each point."""
    if q == "v_mean":
        return g["v_se"].astype(float)
    if q == "cot_mean":
        return g["cot_se"].astype(float)
    p = g[q].astype(float) / 100.0  # a share: binomial
    n = g["n_valid"].astype(float)
    out = [
        100.0 * math.sqrt(pi * (1.0 - pi) / ni) if ni > 0 and math.isfinite(pi) else
        math.nan
        for pi, ni in zip(p, n, strict=True)
    ]  # fmt: skip
    return pd.Series(out, index=g.index)


# ------------------------------------------------------------------ Morris' indices

MORRIS_COLUMNS = (
    "quantity",
    "controller",
    "measure",
    "parameter",
    "mu",
    "mu_star",
    "sigma",
    "mu_star_conf",
    "noise_ee",
    "n_points",
    "reason",
)


def morris_indices(
    cfg: Mapping[str, Any], table: pd.DataFrame, points: pd.DataFrame
) -> pd.DataFrame:
    """``morris.csv``: SALib's Morris indices of every quantity for every parameter.

    ``table`` is the design (:func:`design`), ``points`` the quantities
    (:func:`collect`). Each quantity is analysed over the design's points (the base
    left out) by :func:`SALib.analyze.morris.analyze` with the design's grid levels as
    X, so an elementary effect is the change per whole range of a parameter. mu*'s
    interval is a bootstrap seeded by key (12, 1), the same resamples for every
    quantity. ``noise_ee``: the elementary effect the channel sample alone could give,
    sqrt(2) times the median standard error of the quantity over the points divided by
    the step (an upper bound: the points share their channels' seed streams). A
    quantity that is not finite at every point gets NaN indices and a reason.
    """
    from SALib.analyze.morris import analyze

    params = parameters(cfg)
    section = screening_section(cfg)
    p = int(section["levels"])
    grid = table[table["point"] != BASE_POINT]
    x = grid[[f"level:{q.key}" for q in params]].to_numpy(dtype=float) / (p - 1)
    wide = wide_quantities(points)
    missing = [name for name in grid["point"] if name not in wide.index]
    if missing:
        raise ScreeningError(f"points.csv lacks design point(s) {missing[:3]}")
    wide = wide.loc[list(grid["point"])]
    delta = p / (2.0 * (p - 1))
    rows = []
    for quantity in [c for c in wide.columns if not c.endswith(":se")]:
        y = wide[quantity].to_numpy(dtype=float)
        controller, measure = quantity.rsplit(".", 1)
        se = wide[f"{quantity}:se"].to_numpy(dtype=float)
        se = se[np.isfinite(se)]
        noise = math.sqrt(2.0) * float(np.median(se)) / delta if len(se) else math.nan
        base = {
            "quantity": quantity,
            "controller": controller,
            "measure": measure,
            "noise_ee": noise,
            "n_points": len(y),
        }
        bad = int((~np.isfinite(y)).sum())
        if bad:
            reason = f"not finite at {bad} of {len(y)} points"
            for q in params:
                rows.append(
                    base | {"parameter": q.key, "mu": math.nan, "mu_star": math.nan,
                            "sigma": math.nan, "mu_star_conf": math.nan,
                            "reason": reason}
                )  # fmt: skip
            continue
        si = analyze(
            problem(params), x, y, num_resamples=int(section["n_resamples"]),
            conf_level=float(section["conf_level"]), num_levels=p,
            seed=seeds.rng(int(cfg["seed"]), "screening", BOOTSTRAP_ID),
        )  # fmt: skip
        for i, q in enumerate(params):
            rows.append(
                base | {"parameter": q.key, "mu": float(si["mu"][i]),
                        "mu_star": float(si["mu_star"][i]),
                        "sigma": float(si["sigma"][i]),
                        "mu_star_conf": float(si["mu_star_conf"][i]), "reason": ""}
            )  # fmt: skip
    return pd.DataFrame(rows, columns=list(MORRIS_COLUMNS))
