"""How robust the paper's ordering claims are over the screening's points (issue 31
§8, SPEC §12).

* :data:`ORDERINGS` -- each ordering claim of the paper about the uneven channels
  (taken from the scorecard's claims where they exist), as a test of one point's
  quantities (:class:`Ordering`).
* :func:`robustness` -- for each, the share of the design's points where it holds.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import pandas as pd

from shcsnake.screening.analysis import POINT_COLUMNS
from shcsnake.screening.design import BASE_POINT

__all__ = ["ORDERINGS", "ROBUSTNESS_COLUMNS", "Ordering", "Values", "robustness"]

Values = Mapping[tuple[str, str], float]


@dataclass(frozen=True)
class Ordering:
    """An ordering claim of the paper, as a test of one point's quantities.

    ``source``: the scorecard claim(s) it reads (``data/claims.yaml``) or, where the
    scorecard has none, the paper's place. ``test`` returns True or False, or None
    where a quantity it needs is not finite at the point.
    """

    id: str
    statement: str
    source: str
    test: Callable[[Values], bool | None]


def _finite_all(*xs: float) -> bool:
    return all(math.isfinite(x) for x in xs)


def _greater(a: tuple[str, str], b: tuple[str, str]) -> Callable[[Values], bool | None]:
    def test(v: Values) -> bool | None:
        x, y = v.get(a, math.nan), v.get(b, math.nan)
        return (x > y) if _finite_all(x, y) else None

    return test


def _extreme(
    controller: str, quantity: str, how: str, among: Sequence[str]
) -> Callable[[Values], bool | None]:
    def test(v: Values) -> bool | None:
        xs = {c: v.get((c, quantity), math.nan) for c in among}
        if not _finite_all(*xs.values()):
            return None
        best = max(xs.values()) if how == "max" else min(xs.values())
        return xs[controller] == best

    return test


def _pooled_greater(
    group: Sequence[str], reference: str
) -> Callable[[Values], bool | None]:
    """The mean v of ``group``'s valid runs pooled above ``reference``'s."""

    def test(v: Values) -> bool | None:
        n = [v.get((c, "n_valid"), math.nan) for c in group]
        m = [v.get((c, "v_mean"), math.nan) for c in group]
        ref = v.get((reference, "v_mean"), math.nan)
        if not _finite_all(*n, *m, ref) or sum(n) <= 0:
            return None
        pooled = sum(ni * mi for ni, mi in zip(n, m, strict=True)) / sum(n)
        return pooled > ref

    return test


def _min_ratio_above(
    group: Sequence[str], reference: str, quantity: str
) -> Callable[[Values], bool | None]:
    """min over ``group`` of ``quantity`` / the reference's above 1."""

    def test(v: Values) -> bool | None:
        xs = [v.get((c, quantity), math.nan) for c in group]
        ref = v.get((reference, quantity), math.nan)
        if not _finite_all(*xs, ref) or ref <= 0:
            return None
        return min(xs) / ref > 1.0

    return test


_FIVE = ("serpenoid", "serpenoid_T", "shc_lu", "shc_lu_T", "shc_learned_T")

#: The paper's ordering claims about the uneven channels (§3.3, Fig. 10, §4), each
#: read from Table 5's quantities of one point.
ORDERINGS: tuple[Ordering, ...] = (
    Ordering(
        "learned_T_fastest",
        "learned SHC (+T) has the highest mean velocity of the five",
        "Fig. 10 caption: 'The learned SHC (+T) offers the greatest speed'",
        _extreme("shc_learned_T", "v_mean", "max", _FIVE),
    ),
    Ordering(
        "learned_T_faster_than_serp_T",
        "learned SHC (+T) faster than serpenoid (+T) (mean v)",
        "un.v.learned_T_vs_serp_T",
        _greater(("shc_learned_T", "v_mean"), ("serpenoid_T", "v_mean")),
    ),
    Ordering(
        "learned_T_faster_than_lu_T",
        "learned SHC (+T) faster than LU SHC (+T) (mean v)",
        "un.v.learned_T_vs_lu_T",
        _greater(("shc_learned_T", "v_mean"), ("shc_lu_T", "v_mean")),
    ),
    Ordering(
        "shc_T_pooled_faster",
        "SHC (+T) (LU and learned, runs pooled) faster than serpenoid (+T) (mean v)",
        "disc.shc_T_25_3pct",
        _pooled_greater(("shc_lu_T", "shc_learned_T"), "serpenoid_T"),
    ),
    Ordering(
        "serpenoid_T_beats_twin_v",
        "serpenoid (+T) faster than serpenoid (mean v)",
        "un.paired_further.serpenoid (as mean v)",
        _greater(("serpenoid_T", "v_mean"), ("serpenoid", "v_mean")),
    ),
    Ordering(
        "lu_T_beats_twin_v",
        "LU SHC (+T) faster than LU SHC (mean v)",
        "un.paired_further.shc_lu (as mean v)",
        _greater(("shc_lu_T", "v_mean"), ("shc_lu", "v_mean")),
    ),
    Ordering(
        "serpenoid_T_lowest_cot",
        "serpenoid (+T) has the lowest mean COT of the five",
        "Fig. 10 caption; un.dunn.cot.serpenoid_T~shc_lu_T, ~shc_learned_T",
        _extreme("serpenoid_T", "cot_mean", "min", _FIVE),
    ),
    Ordering(
        "serpenoid_T_beats_twin_cot",
        "serpenoid (+T) lower mean COT than serpenoid",
        "§3.3 'Incorporating tactile sensing improves efficiency'; Table 5",
        _greater(("serpenoid", "cot_mean"), ("serpenoid_T", "cot_mean")),
    ),
    Ordering(
        "lu_T_beats_twin_cot",
        "LU SHC (+T) lower mean COT than LU SHC",
        "un.dunn.cot.shc_lu_T~shc_lu",
        _greater(("shc_lu", "cot_mean"), ("shc_lu_T", "cot_mean")),
    ),
    Ordering(
        "learned_T_beats_lu_cot",
        "learned SHC (+T) lower mean COT than LU SHC",
        "un.dunn.cot.shc_learned_T~shc_lu",
        _greater(("shc_lu", "cot_mean"), ("shc_learned_T", "cot_mean")),
    ),
    Ordering(
        "serpenoid_T_most_continual",
        "serpenoid (+T) shows continual progress in the most channels",
        "un.serp_T_most_continual",
        _extreme("serpenoid_T", "continual_pct", "max", _FIVE),
    ),
    Ordering(
        "learned_T_more_intermittent",
        "learned SHC (+T) intermittent more often than LU SHC (+T)",
        "un.intermittent.learned_gt_lu_T",
        _greater(
            ("shc_learned_T", "intermittent_pct"), ("shc_lu_T", "intermittent_pct")
        ),
    ),
    Ordering(
        "lu_T_ceased_more",
        "LU SHC (+T) ceased more often than serpenoid (+T)",
        "un.ceased_gt_serp_T.shc_lu_T",
        _greater(("shc_lu_T", "ceased_pct"), ("serpenoid_T", "ceased_pct")),
    ),
    Ordering(
        "learned_T_ceased_more",
        "learned SHC (+T) ceased more often than serpenoid (+T)",
        "un.ceased_gt_serp_T.shc_learned_T",
        _greater(("shc_learned_T", "ceased_pct"), ("serpenoid_T", "ceased_pct")),
    ),
    Ordering(
        "lu_T_untrapped_faster",
        "when not trapped, LU SHC (+T) faster than serpenoid (+T) (continual runs)",
        "un.untrapped_faster.shc_lu_T",
        _greater(("shc_lu_T", "v_continual"), ("serpenoid_T", "v_continual")),
    ),
    Ordering(
        "learned_T_untrapped_faster",
        "when not trapped, learned SHC (+T) faster than serpenoid (+T) (continual "
        "runs)",
        "un.untrapped_faster.shc_learned_T",
        _greater(("shc_learned_T", "v_continual"), ("serpenoid_T", "v_continual")),
    ),
    Ordering(
        "learned_T_untrapped_best",
        "when not trapped, learned SHC (+T) fastest of the five (continual runs)",
        "un.untrapped_learned_best",
        _extreme("shc_learned_T", "v_continual", "max", _FIVE),
    ),
    Ordering(
        "shc_T_more_variable",
        "SHC (+T) velocities vary more than serpenoid (+T)'s (min SD ratio > 1)",
        "un.shc_T_variable",
        _min_ratio_above(("shc_lu_T", "shc_learned_T"), "serpenoid_T", "v_sd"),
    ),
    Ordering(
        "shc_T_greater_max",
        "SHC (+T) reach a greater maximal velocity than serpenoid (+T) (min ratio > 1)",
        "un.shc_T_max_progress",
        _min_ratio_above(("shc_lu_T", "shc_learned_T"), "serpenoid_T", "v_max"),
    ),
    Ordering(
        "learned_T_lower_sd",
        "learned SHC (+T) velocities vary less than LU SHC (+T)'s",
        "un.v.learned_T_lower_sd",
        _greater(("shc_lu_T", "v_sd"), ("shc_learned_T", "v_sd")),
    ),
)

ROBUSTNESS_COLUMNS = (
    "id",
    "statement",
    "source",
    "holds",
    "evaluable",
    "points",
    "share",
    "holds_at_base",
)


def _point_values(points: pd.DataFrame) -> dict[str, dict[tuple[str, str], float]]:
    """Each point's quantities by (controller, column)."""
    out: dict[str, dict[tuple[str, str], float]] = {}
    numeric = [c for c in POINT_COLUMNS if c not in ("point", "controller")]
    for row in points.to_dict("records"):
        values = out.setdefault(str(row["point"]), {})
        for col in numeric:
            x = row[col]
            values[(str(row["controller"]), col)] = (
                float(x) if x is not None and pd.notna(x) else math.nan
            )
    return out


def robustness(
    points: pd.DataFrame, orderings: Sequence[Ordering] = ORDERINGS
) -> pd.DataFrame:
    """For each ordering claim, the share of the design's points where it holds.

    The base point is left out of the share and reported on its own
    (``holds_at_base``: True, False or empty where it cannot be evaluated).
    ``evaluable``: points where every quantity the claim reads is finite; ``share`` =
    ``holds`` / ``evaluable`` (NaN with none).
    """
    values = _point_values(points)
    grid = [p for p in values if p != BASE_POINT]
    rows = []
    for o in orderings:
        verdicts = [o.test(values[p]) for p in grid]
        held = sum(1 for v in verdicts if v is True)
        evaluable = sum(1 for v in verdicts if v is not None)
        at_base = o.test(values[BASE_POINT]) if BASE_POINT in values else None
        rows.append(
            {
                "id": o.id,
                "statement": o.statement,
                "source": o.source,
                "holds": held,
                "evaluable": evaluable,
                "points": len(grid),
                "share": held / evaluable if evaluable else math.nan,
                "holds_at_base": "" if at_base is None else str(bool(at_base)),
            }
        )
    return pd.DataFrame(rows, columns=list(ROBUSTNESS_COLUMNS))
