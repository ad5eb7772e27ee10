"""Replicated channel draws and the three-way verdict of a claim (SPEC §11).

The paper's 65 uneven channels are one random draw and ours another, so a claim that
reads the channels is judged against our *sampling distribution*: ``replicates`` draws,
each redrawing the channels and every uneven-channel noise stream from its own root
seed (:func:`draw_seed`; draw 0 is the study's own, the config's ``seed``). A draw
shares what it cannot change: the open-water and straight-channel runs and the learned
gait.

* :func:`summarise_draw` evaluates every claim, and Table 5, on one draw: the draw's
  uneven runs (aggregated under the config's metric readings) beside the study's other
  runs, the statistics of ``shcsnake stats`` computed in memory (without the bounds'
  Monte-Carlo error, which only the primary draw reports), the draw's channels;
* :func:`collect` stacks the draws into ``replicates/claims.csv`` (claim × draw) and
  ``replicates/table5.csv``, and :func:`table5_spread` gives the across-draw spread of
  every Table 5 cell;
* :func:`judge` gives each claim of the primary scorecard its verdict over the draws:

  - *holds*: within the scorecard's tolerance on the primary draw;
  - *consistent*: not within tolerance, but the paper's value lies within our sampling
    distribution (the paper's study taken as one more draw of 65 channels): Fisher's
    exact test of our pooled runs against the paper's count for a percentage of runs
    or a count of valid runs (consistent at p ≥ α); for a test, the paper's statistic
    (Kruskal–Wallis H, or the signed Dunn z, recovered from its p-value) inside the
    95 % prediction interval of ours across draws; for any other number, the paper's
    value inside that prediction interval; for a condition without a number (a flag,
    "> 0"), the condition holding in at least one of our draws;
  - *inconsistent*: neither. A claim that reads no channel is judged by its tolerance
    alone (holds, or inconsistent).

docs/statistics.md states the rule with a worked example.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd

import shcsnake
from shcsnake import VALID_UNEVEN_QUERY
from shcsnake.study import Study

__all__ = [
    "CLAIM_COLUMNS",
    "collect",
    "draw_config",
    "draw_seed",
    "fisher_consistent",
    "judge",
    "paper_counts",
    "paper_statistic",
    "prediction_interval",
    "summarise_draw",
    "table5_spread",
]

#: Columns of ``replicates/<r>/claims.csv`` and ``replicates/claims.csv``.
CLAIM_COLUMNS = (
    "id",
    "draw",
    "seed",
    "ours",
    "value",
    "statistic",
    "count_k",
    "count_n",
    "verdict",
    "reads_draw",
)
#: Level of the Fisher tests and of the prediction intervals (95 %).
ALPHA = 0.05
#: Metrics whose value is a share or count of runs (judged by Fisher's exact test).
COUNT_METRICS = ("progress_percentage", "n_valid")
#: Metrics whose value is a p-value (judged by their statistic).
TEST_METRICS = ("kruskal_p", "dunn_p")


def draw_seed(root: int, draw: int) -> int:
    """The root seed of channel draw ``draw`` (draw 0: ``root`` itself)."""
    from shcsnake.seeds import replicate_seed

    return replicate_seed(root, draw)


def draw_config(cfg: Mapping[str, Any], draw: int) -> dict[str, Any]:
    """``cfg`` with the root seed of draw ``draw``: what that draw's jobs run under."""
    out = copy.deepcopy(dict(cfg))
    out["seed"] = draw_seed(int(cfg["seed"]), draw)
    return out


# ------------------------------------------------------------------------ one draw


def draw_runs(
    cfg: Mapping[str, Any], runs: pd.DataFrame, uneven: Sequence[pd.DataFrame]
) -> pd.DataFrame:
    """The study's runs with the uneven rows replaced by one draw's (``uneven``).

    The draw's rows are aggregated and evaluated under ``cfg``'s metric readings, as
    ``shcsnake aggregate`` does for the study's own.
    """
    from shcsnake.aggregate import aggregate_runs
    from shcsnake.metrics import apply_readings

    order = shcsnake.controllers(dict(cfg))
    rest = runs[runs["experiment"].astype(str) != "uneven"]
    drawn = apply_readings(aggregate_runs(list(uneven), order), dict(cfg))
    return aggregate_runs([rest, drawn], order)


def draw_stats(cfg: Mapping[str, Any], runs: pd.DataFrame) -> dict[str, pd.DataFrame]:
    """``stats/{v_avg,cot}/{kruskal,dunn,bca}`` of one draw, as in-memory frames.

    The same computation as the stats rule (valid uneven runs, the config's seed,
    resamples, confidence and α), without the bounds' Monte-Carlo error.
    """
    from shcsnake.stats import compute_stats, stats_frames

    st = cfg["stats"]
    valid = runs.query(VALID_UNEVEN_QUERY)
    frames = {}
    for value in ("v_avg", "cot"):
        res = compute_stats(
            valid, value, "controller", seed=int(cfg["seed"]),
            n_resamples=int(st["n_resamples"]), confidence=float(st["confidence"]),
            alpha=float(st["alpha"]), mc_replicates=0,
        )  # fmt: skip
        for name, frame in stats_frames(res).items():
            frames[f"stats/{value}/{name}"] = frame
    return frames


def _number(v: Any) -> float:
    """``v`` as a float where the scorecard takes it for a number, else NaN."""
    from shcsnake.scorecard import _is_num

    return float(v) if _is_num(v) else math.nan


def summarise_draw(
    cfg: Mapping[str, Any],
    draw: int,
    runs: pd.DataFrame,
    uneven: Sequence[pd.DataFrame],
    channels: pd.DataFrame,
    weights: np.ndarray | None = None,
    claims: Sequence[Any] | None = None,
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """(claims, Table 5) of draw ``draw``: every claim evaluated on that draw.

    ``cfg`` is the draw's config (:func:`draw_config`), ``runs`` the study's run rows,
    ``uneven`` the draw's uneven run tables (one per controller), ``channels`` its
    channels, ``weights`` the learned λ.
    """
    from shcsnake.claim_metrics import Inputs
    from shcsnake.scorecard import CLAIMS
    from shcsnake.tables import table5

    rows = draw_runs(cfg, runs, uneven)
    stats = draw_stats(cfg, rows)
    frames: dict[str, Any] = {"runs": rows, "channels": channels, **stats}
    if weights is not None:
        frames["weights"] = weights
    inp = Inputs(cfg=dict(cfg), frames=frames)
    out = []
    for claim in CLAIMS if claims is None else claims:
        row = claim.evaluate(inp)
        out.append(
            {
                "id": claim.id,
                "draw": int(draw),
                "seed": int(cfg["seed"]),
                "ours": "" if row["ours"] is None else str(row["ours"]),
                "value": _number(row["ours"]),
                "statistic": row["statistic"],
                "count_k": row["count_k"],
                "count_n": row["count_n"],
                "verdict": row["verdict"],
                "reads_draw": bool(row["reads_draw"]),
            }
        )
    table = table5(rows, stats["stats/cot/bca"], stats["stats/v_avg/bca"])
    table.insert(0, "seed", int(cfg["seed"]))
    table.insert(0, "draw", int(draw))
    return pd.DataFrame(out, columns=list(CLAIM_COLUMNS)), table


# ---------------------------------------------------------------------- all draws


def collect(frames: Iterable[pd.DataFrame]) -> pd.DataFrame:
    """Per-draw tables stacked in draw order (claims or Table 5)."""
    df = pd.concat(list(frames), ignore_index=True)
    keys = ["draw"] + (["id"] if "id" in df.columns else ["controller"])
    order = {k: i for i, k in enumerate(pd.unique(df[keys[1]]))}
    return (
        df.assign(_k=df[keys[1]].map(order))
        .sort_values(["draw", "_k"], kind="mergesort")
        .drop(columns="_k")
        .reset_index(drop=True)
    )


def table5_spread(table5_draws: pd.DataFrame) -> pd.DataFrame:
    """Across-draw spread of every Table 5 cell: one row per controller and column.

    Columns ``controller, column, paper, primary`` (draw 0), ``mean, sd, min, max,
    n_draws`` and ``pi_lower, pi_upper`` (the 95 % prediction interval of one more
    draw, :func:`prediction_interval`).
    """
    from shcsnake.tables import TABLE5_COLUMNS, TABLE5_ORDER

    rows = []
    for c in TABLE5_ORDER:
        sub = table5_draws[table5_draws["controller"].astype(str) == c]
        if sub.empty:
            continue
        for col in ("n_valid", *TABLE5_COLUMNS):
            x = sub[col].to_numpy(dtype=float)
            finite = x[np.isfinite(x)]
            lo, hi = prediction_interval(finite)
            paper = sub[f"{col}_paper"].iloc[0] if f"{col}_paper" in sub else np.nan
            primary = sub.loc[sub["draw"] == 0, col]
            rows.append(
                {
                    "controller": c,
                    "column": col,
                    "paper": float(paper),
                    "primary": float(primary.iloc[0]) if len(primary) else np.nan,
                    "mean": float(finite.mean()) if len(finite) else np.nan,
                    "sd": float(finite.std(ddof=1)) if len(finite) > 1 else np.nan,
                    "min": float(finite.min()) if len(finite) else np.nan,
                    "max": float(finite.max()) if len(finite) else np.nan,
                    "n_draws": int(len(finite)),
                    "pi_lower": lo,
                    "pi_upper": hi,
                }
            )
    return pd.DataFrame(rows)


# -------------------------------------------------------------------- the verdict


def prediction_interval(
    x: Sequence[float] | np.ndarray, level: float = 1.0 - ALPHA
) -> tuple[float, float]:
    """Prediction interval of one more draw from the draws ``x`` (normal theory).

    ``mean ± t_{(1+level)/2, R−1} · s · √(1 + 1/R)`` over the R finite values; NaN
    with fewer than two.

    >>> lo, hi = prediction_interval([1.0, 2.0, 3.0])
    >>> round(lo, 3), round(hi, 3)
    (-2.968, 6.968)
    """
    from scipy.stats import t

    v = np.asarray(x, dtype=float)
    v = v[np.isfinite(v)]
    if len(v) < 2:
        return math.nan, math.nan
    m, s = float(v.mean()), float(v.std(ddof=1))
    half = float(t.ppf(0.5 + level / 2.0, len(v) - 1)) * s * math.sqrt(1 + 1 / len(v))
    return m - half, m + half


def fisher_consistent(
    ours: tuple[int, int], paper: tuple[int, int], alpha: float = ALPHA
) -> tuple[bool, float]:
    """Fisher's exact test of our pooled count ``(k, n)`` against the paper's.

    Returns (consistent, two-sided p): consistent when p ≥ ``alpha``.

    >>> fisher_consistent((30, 300), (6, 60))
    (True, 1.0)
    """
    from scipy.stats import fisher_exact

    (k, n), (kp, n_p) = ours, paper
    if n <= 0 or n_p <= 0:
        return False, math.nan
    p = float(fisher_exact([[k, n - k], [kp, n_p - kp]]).pvalue)
    return p >= alpha, p


def paper_statistic(
    metric: str, p: float, args: Mapping[str, Any], n_groups: int
) -> float:
    """The statistic behind a p-value of the paper.

    Kruskal–Wallis: ``H = χ²_{k−1}.isf(p)``. Dunn–Šidák: the unadjusted
    ``p₀ = 1 − (1 − p)^{1/m}`` over the m = k(k−1)/2 pairs, ``|z| = Φ⁻¹(1 − p₀/2)``,
    signed by the claim's ``direction`` (unsigned where it has none).

    >>> round(paper_statistic("kruskal_p", 0.05, {}, 5), 3)
    9.488
    >>> round(paper_statistic("dunn_p", 0.31, {"direction": -1}, 5), 3)
    -2.092
    """
    from scipy.stats import chi2, norm

    if metric == "kruskal_p":
        return float(chi2.isf(p, n_groups - 1))
    m = n_groups * (n_groups - 1) // 2
    p0 = -math.expm1(math.log1p(-min(p, 1.0 - 1e-16)) / m)  # 1 − (1 − p)^(1/m)
    z = float(norm.isf(p0 / 2.0))
    direction = args.get("direction")
    return z * direction if direction else z


def paper_counts(claims: Sequence[Any]) -> tuple[dict[str, int], int | None]:
    """The paper's valid runs per controller and its channel count, from the claims."""
    valid = {
        c.args["controller"]: int(c.paper) for c in claims if c.metric == "n_valid"
    }
    n = [int(c.paper) for c in claims if c.metric == "n_channels"]
    return valid, (n[0] if n else None)


def _fmt(x: float) -> str:
    return f"{x:.4g}"


def _within_interval(ours: np.ndarray, target: float, what: str) -> tuple[str, str]:
    """Whether ``target`` (the paper's) lies in the prediction interval of ``ours``."""
    lo, hi = prediction_interval(ours)
    note = (
        f"{what}{_fmt(target)}; ours {_fmt(np.nanmean(ours))}, 95 % PI "
        f"[{_fmt(lo)}, {_fmt(hi)}] over {len(ours)} draws"
    )
    return ("consistent" if lo <= target <= hi else "inconsistent"), note


def _judge_one(
    claim: Any,
    draws: pd.DataFrame,
    valid_paper: Mapping[str, int],
    n_paper: int | None,
    n_groups: int,
) -> tuple[str, str]:
    """(verdict, note) of one claim that reads the draw and fails its tolerance."""
    paper, n_draws = claim.paper, len(draws)
    if claim.metric in COUNT_METRICS:
        k, n = int(draws["count_k"].sum()), int(draws["count_n"].sum())
        if claim.metric == "n_valid":
            kp, n_p = int(paper), n_paper
        else:
            n_p = valid_paper.get(claim.args["controller"])
            kp = None if n_p is None else int(round(float(paper) * n_p / 100.0))
        if n_p is None or kp is None:
            return "inconsistent", "the paper gives no count to test against"
        ok, p = fisher_consistent((k, n), (kp, n_p))
        note = (
            f"Fisher p = {p:.2g}: ours {k}/{n} over {n_draws} draws, paper {kp}/{n_p}"
        )
        return ("consistent" if ok else "inconsistent"), note
    if claim.metric in TEST_METRICS:
        stat = draws["statistic"].to_numpy(dtype=float)
        target = paper_statistic(claim.metric, float(paper), claim.args, n_groups)
        name = "H" if claim.metric == "kruskal_p" else "z"
        if claim.metric == "dunn_p" and not claim.args.get("direction"):
            stat, name = np.abs(stat), "|z|"
        return _within_interval(stat, target, f"paper {name} = ")
    value = draws["value"].to_numpy(dtype=float)
    p_num = _number(paper)
    if math.isfinite(p_num) and np.isfinite(value).any():
        return _within_interval(value, p_num, "paper ")
    held = int((draws["verdict"] == "holds").sum())
    note = f"holds in {held} of {n_draws} draws"
    return ("consistent" if held else "inconsistent"), note


def judge(
    card: pd.DataFrame,
    draws: pd.DataFrame,
    claims: Sequence[Any] | None = None,
    *,
    study: Study,
) -> pd.DataFrame:
    """``card`` with the verdict over draws: columns ``sampling_verdict``,
    ``sampling_note`` (see the module docstring).

    ``card`` is the primary draw's scorecard (with ``reads_draw``), ``draws`` the
    claims of every draw (:data:`CLAIM_COLUMNS`; draw 0 included), ``study`` the run's
    (its judged controllers are the groups of the tests).
    """
    from shcsnake.scorecard import CLAIMS

    claims = CLAIMS if claims is None else claims
    by_id = {c.id: c for c in claims}
    valid_paper, n_paper = paper_counts(claims)
    n_groups = len(study.judged_controllers)
    out = []
    for r in card.itertuples(index=False):
        if r.verdict in ("n/a", "holds"):
            out.append((r.verdict, ""))
        elif not r.reads_draw:
            out.append(("inconsistent", "reads no channel: tolerance alone"))
        else:
            mine = draws[draws["id"] == r.id]
            out.append(_judge_one(by_id[r.id], mine, valid_paper, n_paper, n_groups))
    verdicts, notes = zip(*out, strict=True) if out else ((), ())
    return card.assign(sampling_verdict=list(verdicts), sampling_note=list(notes))
