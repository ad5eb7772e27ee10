"""All statistics of one metric and the CSV files they are written to (paper §3.3,
Table 5; SPEC §7, §9).

* :func:`compute_stats` -- Kruskal--Wallis, Dunn--Šidák and the BCa intervals of one
  metric; :func:`stats_frames` -- their tables.
* :func:`run_stats` -- the same, written to ``kruskal.csv``, ``dunn.csv`` and
  ``bca.csv``; :func:`write_power` -- ``power.csv``.
"""

from __future__ import annotations

import os
from collections.abc import Hashable, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import TypedDict, Unpack

import pandas as pd

from shcsnake import layout
from shcsnake.io import write_text_atomic
from shcsnake.stats.bca import BCA_COLUMNS, MC_REPLICATES, BCaResult, bca_by_group
from shcsnake.stats.dunn import DunnResult, dunn_sidak
from shcsnake.stats.groups import group_order
from shcsnake.stats.kruskal import KruskalResult, kruskal_wallis
from shcsnake.stats.power import POWER_COLUMNS

__all__ = [
    "STATS_TABLES",
    "StatsOptions",
    "StatsResult",
    "compute_stats",
    "run_stats",
    "stats_frames",
    "write_power",
]

#: The tables of one metric's statistics (``stats/<metric>/<name>.csv``, the layout's).
STATS_TABLES = layout.STATS_FILES


@dataclass(frozen=True)
class StatsResult:
    """Everything :func:`run_stats` computed and the files it wrote."""

    kruskal: KruskalResult
    dunn: DunnResult
    bca: tuple[BCaResult, ...]
    paths: dict[str, Path]


def write_power(result: dict[str, float | int], path: str | os.PathLike[str]) -> Path:
    """Write :func:`shcsnake.stats.power_analysis`'s result as a one-row CSV,
    atomically (``power.csv``, :data:`shcsnake.stats.POWER_COLUMNS`)."""
    path = Path(path)  # its directory is made by the atomic write (and not left)
    _write_csv_atomic(pd.DataFrame([result], columns=list(POWER_COLUMNS)), path)
    return path


def _write_csv_atomic(frame: pd.DataFrame, path: Path) -> None:
    """Write ``frame`` to ``path`` via a temporary file in the same directory."""
    write_text_atomic(path, frame.to_csv(index=False, lineterminator="\n"))


def _kruskal_row(kw: KruskalResult) -> dict:
    """The row of ``kruskal.csv``."""
    return {
        "H": kw.H,
        "p": kw.p,
        "df": kw.df,
        "n_total": kw.n_total,
        "n_groups": len(kw.groups),
        "n_dropped": sum(kw.n_dropped),
        "reason": kw.reason,
    }


class StatsOptions(TypedDict, total=False):
    """The optional settings of :func:`compute_stats` (and so of :func:`run_stats`)."""

    confidence: float
    alpha: float
    order: Sequence[Hashable] | None
    mc_replicates: int


def compute_stats(
    df: pd.DataFrame,
    value: str,
    group: str,
    *,
    seed: int,
    n_resamples: int,
    confidence: float = 0.95,
    alpha: float = 0.05,
    order: Sequence[Hashable] | None = None,
    mc_replicates: int = MC_REPLICATES,
) -> StatsResult:
    """Kruskal--Wallis, Dunn--Šidák and BCa intervals of one metric (paper §3.3,
    Table 5; SPEC §7): :func:`run_stats` without writing (``paths`` empty).

    Parameters
    ----------
    df : pandas.DataFrame
        Run rows, already filtered (e.g. uneven channels with status ``ok``).
    value, group, order
        As in :func:`shcsnake.stats.kruskal_wallis`.
    seed : int
        Root seed; group ``k`` bootstraps with :func:`shcsnake.stats.group_rng`
        ``(seed, k)``.
    n_resamples : int
        Bootstrap resamples.
    confidence : float, optional
        Level of the BCa intervals.
    alpha : float, optional
        Family-wise level of the Dunn intervals.
    mc_replicates : int, optional
        Bootstrap seeds of the Monte-Carlo error of each BCa bound
        (:func:`shcsnake.stats.bca_mc_error`; default :data:`MC_REPLICATES`; 0: not
        computed, NaN).

    Returns
    -------
    StatsResult
    """
    order = group_order(df, group, order)
    kw = kruskal_wallis(df, value, group, order)
    dunn = dunn_sidak(df, value, group, order, alpha=alpha)
    bca = bca_by_group(
        df,
        value,
        group,
        seed=seed,
        n_resamples=n_resamples,
        confidence=confidence,
        order=order,
        mc_replicates=mc_replicates,
    )
    return StatsResult(kruskal=kw, dunn=dunn, bca=bca, paths={})


def run_stats(
    df: pd.DataFrame,
    value: str,
    group: str,
    out_dir: str | os.PathLike[str],
    seed: int,
    n_resamples: int,
    **options: Unpack[StatsOptions],
) -> StatsResult:
    """:func:`compute_stats` of one metric, written as CSV.

    Paper §3.3 and Table 5; SPEC §7, §9. Writes, each atomically:

    * ``out_dir/kruskal.csv``: one row, ``H, p, df, n_total, n_groups, n_dropped,
      reason``;
    * ``out_dir/dunn.csv``: one row per pair, the columns of :class:`DunnResult`;
    * ``out_dir/bca.csv``: one row per group, :data:`BCA_COLUMNS` (``group, n,
      n_dropped, mean, lower, upper``, the Monte-Carlo errors ``lower_mcse,
      upper_mcse`` over ``mc_replicates`` bootstrap seeds, ``reason``).

    Parameters
    ----------
    df, value, group, seed, n_resamples
        As in :func:`compute_stats`.
    out_dir : path
        Output directory, created if needed.
    **options
        ``confidence``, ``alpha``, ``order``, ``mc_replicates``: as in
        :func:`compute_stats` (:class:`StatsOptions`).

    Returns
    -------
    StatsResult
        With the ``paths`` of the files written.
    """
    res = compute_stats(df, value, group, seed=seed, n_resamples=n_resamples, **options)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = {name: out / layout.stats_table(name) for name in STATS_TABLES}
    for name, frame in stats_frames(res).items():
        _write_csv_atomic(frame, paths[name])
    return StatsResult(kruskal=res.kruskal, dunn=res.dunn, bca=res.bca, paths=paths)


def stats_frames(res: StatsResult) -> dict[str, pd.DataFrame]:
    """The tables of ``kruskal.csv``, ``dunn.csv`` and ``bca.csv`` (:data:`STATS_TABLES`)."""
    return {
        "kruskal": pd.DataFrame([_kruskal_row(res.kruskal)]),
        "dunn": res.dunn.table,
        "bca": pd.DataFrame([asdict(r) for r in res.bca], columns=list(BCA_COLUMNS)),
    }
