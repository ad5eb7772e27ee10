"""The S and T channels' results (issue 22): statistics per channel type and the table.

For each channel type (S, T) and metric (v_avg, COT along the centre line's arc
length), the valid runs (status ``ok``, SPEC §5's exclusions applied along the path)
get Kruskal–Wallis over the controllers, Dunn–Šidák pairs and BCa intervals
(:func:`shcsnake.stats.run_stats`, the paper's §3.3 tests), written to
``<out>/stats/<type>/<metric>/{kruskal,dunn,bca}.csv``. The table
(``<out>/table.{csv,md,tex}``) has one row per channel type and controller: valid
runs, v_avg and COT with their BCa intervals, Kruskal–Wallis p of the type, the
progress categories (% of valid runs) and, for T channels, the exits taken (% of all
finished runs) and the median time of taking one.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from shcsnake.progress import PROGRESS_CATEGORIES

__all__ = ["CHANNEL_TYPES", "METRICS", "future_stats", "future_table", "valid_runs"]

CHANNEL_TYPES = ("S", "T")
METRICS = ("v_avg", "cot")


def valid_runs(runs: pd.DataFrame) -> pd.DataFrame:
    """The runs that count: status ``ok`` (not excluded, not diverged)."""
    return runs[runs["status"] == "ok"]


def future_stats(
    runs: pd.DataFrame, cfg: dict[str, Any], out_dir: str | Path,
    order: Sequence[str] | None = None,
) -> dict[tuple[str, str], Any]:  # fmt: skip
    """Kruskal–Wallis, Dunn–Šidák and BCa of each metric per channel type, written
    under ``out_dir/<type>/<metric>/``; returns the results by (type, metric)."""
    from shcsnake.stats import run_stats

    st = cfg["stats"]
    order = list(order or cfg["future"]["controllers"])
    ok = valid_runs(runs)
    out = {}
    for kind in CHANNEL_TYPES:
        sub = ok[ok["channel_type"] == kind]
        sub = sub.assign(controller=sub["controller"].astype(str))
        for metric in METRICS:
            out[kind, metric] = run_stats(
                sub, metric, "controller", Path(out_dir) / kind / metric,
                seed=int(cfg["seed"]), n_resamples=int(st["n_resamples"]),
                confidence=float(st["confidence"]), order=order,
            )  # fmt: skip
    return out


def _interval(bca: pd.DataFrame, controller: str) -> tuple[float, float, float]:
    row = bca[bca["group"].astype(str) == controller]
    if row.empty:
        return (np.nan, np.nan, np.nan)
    r = row.iloc[0]
    return float(r["mean"]), float(r["lower"]), float(r["upper"])


def future_table(
    runs: pd.DataFrame, stats_dir: str | Path, order: Sequence[str]
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The table (numbers) and its display (formatted), module docstring."""
    rows, shown = [], []
    for kind in CHANNEL_TYPES:
        mine = runs[runs["channel_type"] == kind]
        ok = valid_runs(mine)
        kw = {m: pd.read_csv(Path(stats_dir) / kind / m / "kruskal.csv").iloc[0]
              for m in METRICS}  # fmt: skip
        bca = {m: pd.read_csv(Path(stats_dir) / kind / m / "bca.csv") for m in METRICS}
        for c in order:
            runs_c = mine[mine["controller"].astype(str) == c]
            ok_c = ok[ok["controller"].astype(str) == c]
            row: dict[str, Any] = {"channel_type": kind, "controller": c,
                                   "n_runs": len(runs_c), "n_valid": len(ok_c)}  # fmt: skip
            for m in METRICS:
                mean, lo, hi = _interval(bca[m], c)
                row.update({m: mean, f"{m}_lower": lo, f"{m}_upper": hi,
                            f"{m}_kruskal_p": float(kw[m]["p"])})  # fmt: skip
            n_ok = max(len(ok_c), 1)
            for cat in PROGRESS_CATEGORIES:
                row[f"{cat}_pct"] = 100.0 * (ok_c["progress"] == cat).sum() / n_ok
            fin = runs_c[runs_c["status"] != "diverged"]
            n_fin = max(len(fin), 1)
            for e in ("left", "right", "none"):
                row[f"exit_{e}_pct"] = (
                    100.0 * (fin["exit"] == e).sum() / n_fin if kind == "T" else np.nan
                )
            took = fin[fin["exit"].isin(["left", "right"])] if kind == "T" else fin[:0]
            row["t_exit_median"] = (
                float(took["t_exit"].median()) if len(took) else np.nan
            )
            rows.append(row)
            shown.append({
                "type": kind, "controller": c, "valid": f"{len(ok_c)}/{len(runs_c)}",
                "v_avg (m/s) [95% BCa]": _fmt(row["v_avg"], row["v_avg_lower"],
                                              row["v_avg_upper"]),
                "COT [95% BCa]": _fmt(row["cot"], row["cot_lower"], row["cot_upper"]),
                "continual/intermittent/ceased %": "/".join(
                    f"{row[f'{cat}_pct']:.0f}" for cat in PROGRESS_CATEGORIES),
                "exit left/right/none %": "—" if kind == "S" else "/".join(
                    f"{row[f'exit_{e}_pct']:.0f}" for e in ("left", "right", "none")),
                "t_exit median (s)": _num(row["t_exit_median"]),
            })  # fmt: skip
    table = pd.DataFrame(rows)
    display = pd.DataFrame(shown)
    return table, display


def _num(x: float, fmt: str = ".1f") -> str:
    return "—" if not np.isfinite(x) else format(x, fmt)


def _fmt(mean: float, lo: float, hi: float) -> str:
    if not np.isfinite(mean):
        return "—"
    return f"{mean:.3g} [{_num(lo, '.3g')}, {_num(hi, '.3g')}]"


def kruskal_lines(stats_dir: str | Path) -> list[str]:
    """One line per channel type and metric: Kruskal–Wallis H, p, n."""
    out = []
    for kind in CHANNEL_TYPES:
        for m in METRICS:
            k = pd.read_csv(Path(stats_dir) / kind / m / "kruskal.csv").iloc[0]
            out.append(f"{kind} {m}: H = {k['H']:.3g}, p = {k['p']:.3g}, "
                       f"n = {int(k['n_total'])} ({int(k['n_groups'])} controllers)")  # fmt: skip
    return out
