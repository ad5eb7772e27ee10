"""Fidelity scorecard: every number and claim of the paper's results, checked.

The paper's §3.1–3.3, its Discussion (§4) and Tables 4–5 are broken into *claims*. Each
claim is one row of a registry (:data:`CLAIMS`): an id, the section, a short statement,
the paper's value, a function computing our value from the pipeline's outputs and a
check deciding whether the claim holds. :func:`scorecard` evaluates the registry on an
:class:`Inputs` (the files under ``results/``) and :func:`format_markdown` /
:func:`write_scorecard` render it.

Inputs (all optional; a claim whose input is missing reads ``n/a``):

* ``runs.parquet`` — the aggregated run rows (open water, straight, uneven);
* ``stats/{v_avg,cot}/{kruskal,dunn,bca}.csv`` — ``shcsnake stats`` of the uneven runs;
* ``learning/weights.json`` — the learned λ (weight phases and amplitudes);
* ``channels/uneven.parquet`` — the uneven channels (width and wander of the Discussion);
* a config (the packaged paper config by default) for the LU λ and the robot geometry.

Verdicts: ``holds``, ``fails`` or ``n/a``. The rules are in :data:`RULES` and in the
header of the Markdown output. An undefined value of ours (NaN, e.g. a COT where the
robot made no progress) *fails*; a missing input is ``n/a``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from shcsnake import STUDY_CONTROLLERS
from shcsnake.io import write_text_atomic
from shcsnake.tables import LABELS, PAPER_TABLE4, PAPER_TABLE5, TABLE5_COLUMNS

__all__ = [
    "ALPHA",
    "CLAIMS",
    "COLUMNS",
    "Check",
    "Claim",
    "Inputs",
    "Missing",
    "Ours",
    "RULES",
    "SECTIONS",
    "format_markdown",
    "scorecard",
    "summary_counts",
    "write_scorecard",
]

ALPHA = 0.05

COLUMNS = (
    "id",
    "section",
    "statement",
    "paper",
    "ours",
    "diff_abs",
    "diff_pct",
    "tolerance",
    "verdict",
    "note",
)

SECTIONS = (
    "3.1.1 Lateral undulation (open water)",
    "3.1.2 Anguilliform gait",
    "3.1.3 Learned gait",
    "Table 4 Obstacle-free swimming",
    "3.2 Straight channels",
    "3.3 Uneven channels",
    "Table 5 Uneven channels",
    "4 Discussion",
)
S311, S312, S313, T4, S32, S33, T5, S4 = SECTIONS

RULES = (
    "A measured number holds when ours is within the row's tolerance of the paper's "
    "(`±10 %` relative, `±3` absolute, `±5 pp` percentage points, ...).",
    'A relative difference ("12.3 % faster") holds when ours has the same sign and, '
    "if a tolerance in pp is given, lies within it.",
    "A comparison or trend (`> 0`, `< 0`, `≥ 90 %`, `yes`) holds when our data satisfy "
    "it; `same sign` means ours points the same way as the paper's number.",
    f"A p-value holds when our test reaches the same conclusion at α = {ALPHA} as the "
    "paper's (both significant or both not); where the paper states a direction "
    '("more efficient"), a significant result must also have that direction '
    "(sign of the Dunn mean-rank difference). p-values get no difference columns.",
    "`n/a`: an input (file, experiment, controller, column) is missing. An undefined "
    "value of ours (NaN) *fails*.",
)


class Missing(Exception):
    """An input a claim needs is absent: the claim reads ``n/a``."""


# ----------------------------------------------------------------------------- inputs


@dataclass
class Inputs:
    """The pipeline outputs a scorecard reads, loaded lazily (missing → :class:`Missing`).

    Parameters
    ----------
    results : directory holding ``runs.parquet``, ``stats/``, ``learning/`` and
        ``channels/`` (the defaults of the other paths).
    runs, stats, weights, channels : explicit paths overriding the defaults.
    cfg : a validated config; default: the packaged paper config.
    frames : in-memory stand-ins (keys ``runs``, ``channels``, ``stats/v_avg/dunn``, …)
        used instead of files (tests).
    """

    results: str | Path = "results"
    runs: str | Path | None = None
    stats: str | Path | None = None
    weights: str | Path | None = None
    channels: str | Path | None = None
    cfg: dict[str, Any] | None = None
    frames: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        r = Path(self.results)
        self.runs_path = Path(self.runs) if self.runs else r / "runs.parquet"
        self.stats_dir = Path(self.stats) if self.stats else r / "stats"
        self.weights_path = (
            Path(self.weights) if self.weights else r / "learning" / "weights.json"
        )
        self.channels_path = (
            Path(self.channels) if self.channels else r / "channels" / "uneven.parquet"
        )
        self._cache: dict[str, Any] = {}

    # -- loaders
    def _load(self, key: str, path: Path, reader: Callable[[Path], Any]) -> Any:
        if key in self.frames:
            return self.frames[key]
        if key not in self._cache:
            if not path.is_file():
                self._cache[key] = Missing(f"missing {path}")
            else:
                try:
                    self._cache[key] = reader(path)
                except Exception as exc:  # unreadable counts as missing
                    self._cache[key] = Missing(f"unreadable {path}: {exc}")
        value = self._cache[key]
        if isinstance(value, Missing):
            raise value
        return value

    def run_rows(self) -> pd.DataFrame:
        df = self._load("runs", self.runs_path, pd.read_parquet)
        return df

    def stat(self, metric: str, name: str) -> pd.DataFrame:
        path = self.stats_dir / metric / f"{name}.csv"
        return self._load(f"stats/{metric}/{name}", path, pd.read_csv)

    def learned_lambda(self) -> np.ndarray:
        from shcsnake.learn import load_weights

        if "weights" in self.frames:
            return np.asarray(self.frames["weights"], dtype=float)
        return self._load("weights", self.weights_path, load_weights)

    def channel_table(self) -> pd.DataFrame:
        return self._load("channels", self.channels_path, pd.read_parquet)

    @cached_property
    def config(self) -> dict[str, Any]:
        if self.cfg is not None:
            return self.cfg
        from shcsnake.config import load_config

        return load_config()


# ---------------------------------------------------------------------------- results


@dataclass(frozen=True)
class Ours:
    """Our value of a claim, an optional extra condition ``ok`` and a note."""

    value: Any
    ok: bool | None = None
    note: str = ""


def _is_num(v: Any) -> bool:
    return isinstance(v, int | float | np.integer | np.floating) and not isinstance(
        v, bool
    )


def _finite(v: Any) -> bool:
    return _is_num(v) and math.isfinite(float(v))


@dataclass(frozen=True)
class Check:
    """How a claim is decided: ``test(ours, paper) -> bool`` and its description."""

    tolerance: str
    test: Callable[[float, Any], bool]
    kind: str = "value"  # value | pval | flag

    # constructors -------------------------------------------------------------
    @staticmethod
    def rel(tol: float) -> Check:
        return Check(f"±{tol * 100:g} %", lambda o, p: abs(o - p) <= tol * abs(p))

    @staticmethod
    def abs(tol: float, unit: str = "") -> Check:
        return Check(f"±{tol:g}{unit}", lambda o, p: abs(o - p) <= tol + 1e-12)

    @staticmethod
    def sign(tol_pp: float | None = None) -> Check:
        def test(o: float, p: float) -> bool:
            same = o != 0 and np.sign(o) == np.sign(p)
            return bool(same and (tol_pp is None or abs(o - p) <= tol_pp))

        text = "same sign" if tol_pp is None else f"same sign, ±{tol_pp:g} pp"
        return Check(text, test)

    @staticmethod
    def above(thr: float, unit: str = "") -> Check:
        return Check(f"> {thr:g}{unit}", lambda o, p: o > thr)

    @staticmethod
    def below(thr: float, unit: str = "") -> Check:
        return Check(f"< {thr:g}{unit}", lambda o, p: o < thr)

    @staticmethod
    def at_least(thr: float, unit: str = "") -> Check:
        return Check(f"≥ {thr:g}{unit}", lambda o, p: o >= thr)

    @staticmethod
    def within(thr: float, unit: str = "") -> Check:
        return Check(f"|ours| ≤ {thr:g}{unit}", lambda o, p: abs(o) <= thr)

    @staticmethod
    def pval() -> Check:
        return Check(
            f"same conclusion at α = {ALPHA}",
            lambda o, p: (o < ALPHA) == (p < ALPHA),
            kind="pval",
        )

    @staticmethod
    def flag() -> Check:
        return Check("yes", lambda o, p: True, kind="flag")


@dataclass(frozen=True)
class Claim:
    """One number or statement of the paper and how to check it."""

    id: str
    section: str
    statement: str
    paper: Any
    ours: Callable[[Inputs], Any]
    check: Check

    def evaluate(self, inp: Inputs) -> dict[str, Any]:
        row: dict[str, Any] = {
            "id": self.id,
            "section": self.section,
            "statement": self.statement,
            "paper": self.paper,
            "ours": None,
            "diff_abs": np.nan,
            "diff_pct": np.nan,
            "tolerance": self.check.tolerance,
            "verdict": "n/a",
            "note": "",
        }
        try:
            r = self.ours(inp)
        except Missing as exc:
            row["note"] = str(exc)
            return row
        except Exception as exc:  # a claim must never crash the scorecard
            row["note"] = f"error: {type(exc).__name__}: {exc}"
            return row
        if not isinstance(r, Ours):
            r = Ours(r)
        v = float(r.value) if _is_num(r.value) else r.value
        row["ours"], row["note"] = v, r.note
        if self.check.kind == "flag":
            holds = bool(r.ok)
        elif not _finite(v):
            holds = False
            row["note"] = "; ".join(x for x in (r.note, "ours undefined") if x)
        else:
            holds = bool(self.check.test(v, self.paper)) and r.ok is not False
        if _finite(v) and _finite(self.paper) and self.check.kind != "pval":
            p = float(self.paper)
            row["diff_abs"] = v - p
            row["diff_pct"] = 100.0 * (v - p) / abs(p) if p != 0 else np.nan
        row["verdict"] = "holds" if holds else "fails"
        return row


# ------------------------------------------------------------------------ data access


def _str(s: pd.Series) -> pd.Series:
    return s.astype(str)


def _experiment(inp: Inputs, name: str) -> pd.DataFrame:
    runs = inp.run_rows()
    for col in ("experiment", "controller"):
        if col not in runs.columns:
            raise Missing(f"runs.parquet has no '{col}' column")
    sel = runs[_str(runs["experiment"]) == name]
    if sel.empty:
        raise Missing(f"no {name} runs in runs.parquet")
    return sel


def _col(df: pd.DataFrame, col: str) -> pd.Series:
    if col not in df.columns:
        raise Missing(f"runs.parquet has no '{col}' column")
    return df[col]


def _ow(inp: Inputs, c: str) -> pd.Series:
    ow = _experiment(inp, "open_water")
    r = ow[_str(ow["controller"]) == c]
    if r.empty:
        raise Missing(f"no open-water run of {c}")
    return r.iloc[0]


def _ow_val(inp: Inputs, c: str, col: str) -> float:
    row = _ow(inp, c)
    if col not in row.index:
        raise Missing(f"runs.parquet has no '{col}' column")
    return float(row[col])


def _ow_vec(inp: Inputs, c: str, prefix: str, n: int) -> np.ndarray:
    return np.array([_ow_val(inp, c, f"{prefix}_{i}") for i in range(1, n + 1)])


def _pct(a: float, b: float) -> float:
    """Relative difference of a over b in %."""
    return 100.0 * (a / b - 1.0) if b != 0 else np.nan


def _straight(inp: Inputs, col: str, controllers: Sequence[str]) -> pd.DataFrame:
    """Width × controller table of ``col`` (status ok; NaN elsewhere)."""
    st = _experiment(inp, "straight")
    _col(st, "width"), _col(st, col)
    ok = st if "status" not in st.columns else st[_str(st["status"]) == "ok"]
    tab = (
        ok.assign(controller=_str(ok["controller"]))
        .pivot_table(index="width", columns="controller", values=col, aggfunc="mean")
        .reindex(sorted(st["width"].astype(float).unique()))
    )
    absent = [c for c in controllers if c not in set(_str(st["controller"]))]
    if absent:
        raise Missing(f"no straight runs of {', '.join(absent)}")
    return tab.reindex(columns=list(controllers))


def _uneven(inp: Inputs, c: str, valid: bool = True) -> pd.DataFrame:
    un = _experiment(inp, "uneven")
    r = un[_str(un["controller"]) == c]
    if r.empty:
        raise Missing(f"no uneven runs of {c}")
    if valid:
        r = r[_str(_col(r, "status")) == "ok"]
    return r


def _progress_pct(inp: Inputs, c: str, cat: str) -> float:
    r = _uneven(inp, c)
    if r.empty:
        return np.nan
    return 100.0 * float((_str(_col(r, "progress")) == cat).mean())


def _bca(inp: Inputs, metric: str, c: str, col: str) -> float:
    b = inp.stat(metric, "bca")
    r = b[_str(b["group"]) == c]
    if r.empty:
        raise Missing(f"stats/{metric}/bca.csv has no group {c}")
    return float(r[col].iloc[0])


def _mean_v(inp: Inputs, c: str) -> float:
    """Mean uneven-channel velocity: from bca.csv, else from the run rows."""
    try:
        return _bca(inp, "v_avg", c, "mean")
    except Missing:
        return float(_col(_uneven(inp, c), "v_avg").mean())


def _dunn(inp: Inputs, metric: str, a: str, b: str) -> tuple[float, float]:
    """(Šidák-adjusted p, mean rank of a − mean rank of b)."""
    d = inp.stat(metric, "dunn")
    ga, gb = _str(d["group_a"]), _str(d["group_b"])
    fwd = d[(ga == a) & (gb == b)]
    if len(fwd):
        return float(fwd["p_adj"].iloc[0]), float(fwd["mean_rank_diff"].iloc[0])
    rev = d[(ga == b) & (gb == a)]
    if len(rev):
        return float(rev["p_adj"].iloc[0]), -float(rev["mean_rank_diff"].iloc[0])
    raise Missing(f"stats/{metric}/dunn.csv has no pair {a}–{b}")


def _lu_w(inp: Inputs) -> np.ndarray:
    from shcsnake.control.shc import lu_lambda, weight_matrix

    return weight_matrix(lu_lambda(inp.config))


def _angu_w(inp: Inputs) -> np.ndarray:
    from shcsnake.control.shc import anguilliform_scale, lu_lambda, weight_matrix

    n = len(inp.config["robot"]["half_length"])
    return weight_matrix(lu_lambda(inp.config) * anguilliform_scale(n)[:, None])


def _learned_w(inp: Inputs) -> np.ndarray:
    from shcsnake.control.shc import weight_matrix

    return weight_matrix(inp.learned_lambda())


def _robot_width(inp: Inputs) -> float:
    return 2.0 * float(inp.config["robot"]["e1"])


def _fmt_list(xs: Iterable[float], digits: int = 3) -> str:
    return "[" + ", ".join(f"{x:.{digits}g}" for x in xs) + "]"


# -------------------------------------------------------------------- claim functions
# Each returns our value (float) or an Ours(value, ok, note).


def _weight_offsets(w_fn: Callable[[Inputs], np.ndarray], target: float, tol: float):
    def f(inp: Inputs) -> Ours:
        from shcsnake.learn import weight_phase_offsets_deg

        offs = weight_phase_offsets_deg(w_fn(inp))
        ok = bool(np.all(np.abs(offs - target) <= tol))
        return Ours(float(np.mean(offs)), ok, f"offsets {_fmt_list(offs)}°")

    return f


def _learned_offsets(inp: Inputs) -> Ours:
    from shcsnake.learn import weight_phase_offsets_deg

    offs = weight_phase_offsets_deg(_learned_w(inp))
    return Ours(float(np.median(offs)), None, f"median of {_fmt_list(offs)}°")


def _phase_prediction(c: str, w_fn: Callable[[Inputs], np.ndarray]):
    def f(inp: Inputs) -> Ours:
        from shcsnake.learn import weight_phase_offsets_deg
        from shcsnake.metrics import wrap_deg as _wrap_deg

        wo = weight_phase_offsets_deg(w_fn(inp))
        jo = _ow_vec(inp, c, "phase", 4)
        dev = np.abs(_wrap_deg(jo - wo))
        return Ours(
            float(np.mean(dev)),
            None,
            f"joint {_fmt_list(jo)}° vs weights {_fmt_list(wo)}°",
        )

    return f


def _angu_amp_decreasing(inp: Inputs) -> Ours:
    amp = _ow_vec(inp, "shc_anguilliform", "amp", 5)
    steps = int(np.sum(np.diff(amp) < 0))
    return Ours(f"{steps}/4 steps down", steps == 4, f"amplitudes {_fmt_list(amp)}°")


def _angu_proportional(inp: Inputs) -> Ours:
    from shcsnake.control.shc import anguilliform_scale

    n = len(inp.config["robot"]["half_length"])
    g = anguilliform_scale(n)
    ratio = _ow_vec(inp, "shc_anguilliform", "amp", 5) / _ow_vec(
        inp, "shc_lu", "amp", 5
    )
    return Ours(
        float(100.0 * np.max(np.abs(ratio - g))),
        None,
        f"ratios {_fmt_list(100 * ratio)} % vs g {_fmt_list(100 * g)} %",
    )


def _learned_weight_amps(inp: Inputs) -> Ours:
    from shcsnake.learn import weight_amplitude

    wl, wu = weight_amplitude(_learned_w(inp)), weight_amplitude(_lu_w(inp))
    post, ant = float(np.mean(wl[:2] - wu[:2])), float(np.mean(wl[3:] - wu[3:]))
    return Ours(
        f"posterior {post:+.3g}, anterior {ant:+.3g}",
        post > 0 and ant < 0,
        f"learned {_fmt_list(wl)} vs LU {_fmt_list(wu)}",
    )


def _learned_amp_slope(inp: Inputs) -> Ours:
    amp = _ow_vec(inp, "shc_learned", "amp", 5)
    slope = float(np.polyfit(np.arange(1, 6), amp, 1)[0])
    return Ours(slope, None, f"amplitudes {_fmt_list(amp)}° (deg per joint)")


def _mean_amp(c: str) -> Callable[[Inputs], float]:
    return lambda inp: float(np.mean(_ow_vec(inp, c, "amp", 5)))


# straight channels ------------------------------------------------------------------


def _narrowest_backwards(inp: Inputs) -> Ours:
    tab = _straight(inp, "v_avg", STUDY_CONTROLLERS)
    w0 = tab.index.min()
    v = tab.loc[w0]
    return Ours(float(v.max()), None, f"W = {w0:.2f} m: {_fmt_list(v.to_numpy())} m/s")


def _w_forward(v: pd.Series) -> float:
    pos = v[v > 0]
    return float(pos.index.min()) if len(pos) else np.inf


def _forward_lower(base: str) -> Callable[[Inputs], Ours]:
    def f(inp: Inputs) -> Ours:
        t = base + "_T"
        tab = _straight(inp, "v_avg", (base, t))
        wt, wb = _w_forward(tab[t]), _w_forward(tab[base])
        return Ours(
            wt if math.isfinite(wt) else "never",
            wt < wb,
            f"first forward width: {t} {wt:g} m, {base} {wb:g} m",
        )

    return f


def _mean_v_gap(a: str, b: str) -> Callable[[Inputs], Ours]:
    def f(inp: Inputs) -> Ours:
        tab = _straight(inp, "v_avg", (a, b)).dropna()
        d = tab[a] - tab[b]
        return Ours(
            float(d.mean()), None, f"{a} faster at {int((d > 0).sum())}/{len(d)} widths"
        )

    return f


def _cot_lower_share(base: str) -> Callable[[Inputs], Ours]:
    def f(inp: Inputs) -> Ours:
        t = base + "_T"
        tab = _straight(inp, "cot", (base, t))
        tab = tab[tab.notna().any(axis=1)].fillna(np.inf)  # undefined COT = worst
        if tab.empty:
            return Ours(np.nan, None, "no width with a defined COT")
        share = 100.0 * float((tab[t] < tab[base]).mean())
        return Ours(share, None, f"{len(tab)} widths with a COT")

    return f


def _learned_fastest(inp: Inputs) -> Ours:
    tab = _straight(inp, "v_avg", STUDY_CONTROLLERS).dropna()
    best = tab.idxmax(axis=1)
    return Ours(
        100.0 * float((best == "shc_learned_T").mean()),
        None,
        f"{len(tab)} widths",
    )


def _cot_ratio(x: str, wide: bool, split: float = 0.45) -> Callable[[Inputs], Ours]:
    def f(inp: Inputs) -> Ours:
        tab = _straight(inp, "cot", (x, "serpenoid_T"))
        sel = tab[tab.index > split] if wide else tab[tab.index < split]
        r = (sel[x] / sel["serpenoid_T"]).replace([np.inf, -np.inf], np.nan).dropna()
        if r.empty:
            return Ours(np.nan, None, "no width with both COTs defined")
        return Ours(
            float(100.0 * (r.median() - 1.0)), None, f"median over {len(r)} widths"
        )

    return f


def _lu_T_beats_learned_somewhere(inp: Inputs) -> Ours:
    tab = _straight(inp, "cot", ("shc_lu_T", "shc_learned_T")).dropna()
    n = int((tab["shc_lu_T"] < tab["shc_learned_T"]).sum())
    return Ours(
        100.0 * n / len(tab) if len(tab) else np.nan, None, f"{n}/{len(tab)} widths"
    )


def _at_width(inp: Inputs, cs: Sequence[str], width: float) -> pd.Series:
    tab = _straight(inp, "v_avg", cs)
    hit = tab[np.isclose(tab.index.astype(float), width)]
    if hit.empty:
        raise Missing(f"no straight runs at W = {width:.2f} m")
    return hit.iloc[0]


def _w030(cs: Sequence[str], how: str) -> Callable[[Inputs], Ours]:
    def f(inp: Inputs) -> Ours:
        v = _at_width(inp, cs, 0.30)
        val = float(v.min() if how == "min" else v.max())
        return Ours(val, None, ", ".join(f"{c} {x:.3g}" for c, x in v.items()))

    return f


def _w030_shc_T_margin(inp: Inputs) -> Ours:
    v = _at_width(inp, STUDY_CONTROLLERS, 0.30)
    top = min(v["shc_lu_T"], v["shc_learned_T"])
    rest = max(v["serpenoid"], v["serpenoid_T"], v["shc_lu"])
    return Ours(
        float(top - rest), None, ", ".join(f"{c} {x:.3g}" for c, x in v.items())
    )


def _v_rises_with_width(inp: Inputs) -> Ours:
    tab = _straight(inp, "v_avg", STUDY_CONTROLLERS)
    rho = {}
    for c in tab.columns:
        v = tab[c].dropna()
        rho[c] = v.rank().corr(pd.Series(v.index, index=v.index).rank())  # Spearman
    text = ", ".join(f"{c} {r:.2f}" for c, r in rho.items())
    return Ours(float(min(rho.values())), None, f"Spearman ρ(width, v): {text}")


# uneven channels --------------------------------------------------------------------


def _n_channels(inp: Inputs) -> Ours:
    un = _experiment(inp, "uneven")
    key = "channel" if "channel" in un.columns else "environment"
    n = un.groupby(_str(un["controller"]), observed=True)[key].nunique()
    return Ours(int(n.max()), None, ", ".join(f"{c} {k}" for c, k in n.items()))


def _n_valid(c: str) -> Callable[[Inputs], float]:
    return lambda inp: float(len(_uneven(inp, c)))


def _distance(r: pd.DataFrame) -> pd.Series:
    """Forward distance after entering the uneven section ≈ v_avg (duration − t_start)."""
    d = _col(r, "v_avg") * (_col(r, "duration") - _col(r, "t_start"))
    return pd.Series(d.to_numpy(), index=_col(r, "channel").to_numpy())


def _paired_further(base: str) -> Callable[[Inputs], Ours]:
    def f(inp: Inputs) -> Ours:
        db, dt = _distance(_uneven(inp, base)), _distance(_uneven(inp, base + "_T"))
        both = db.index.intersection(dt.index)
        if not len(both):
            return Ours(np.nan, None, "no channel valid for both")
        n = int((dt[both] > db[both]).sum())
        return Ours(100.0 * n / len(both), None, f"{n}/{len(both)} paired channels")

    return f


def _most_continual(inp: Inputs) -> Ours:
    pct = {c: _progress_pct(inp, c, "continual") for c in STUDY_CONTROLLERS}
    best = max(pct, key=lambda c: -np.inf if np.isnan(pct[c]) else pct[c])
    return Ours(
        pct["serpenoid_T"],
        best == "serpenoid_T",
        ", ".join(f"{c} {v:.3g}" for c, v in pct.items()),
    )


def _pct_gap(a: str, b: str, cat: str) -> Callable[[Inputs], float]:
    return lambda inp: _progress_pct(inp, a, cat) - _progress_pct(inp, b, cat)


def _untrapped_mean(inp: Inputs, c: str) -> float:
    r = _uneven(inp, c)
    return float(r.loc[_str(_col(r, "progress")) == "continual", "v_avg"].mean())


def _untrapped_gap(a: str, b: str) -> Callable[[Inputs], Ours]:
    def f(inp: Inputs) -> Ours:
        va, vb = _untrapped_mean(inp, a), _untrapped_mean(inp, b)
        return Ours(va - vb, None, f"continual runs: {a} {va:.3g}, {b} {vb:.3g} m/s")

    return f


def _untrapped_learned_best(inp: Inputs) -> Ours:
    v = {c: _untrapped_mean(inp, c) for c in STUDY_CONTROLLERS}
    finite = {c: x for c, x in v.items() if np.isfinite(x)}
    best = max(finite, key=finite.get) if finite else None
    return Ours(
        v["shc_learned_T"],
        best == "shc_learned_T",
        ", ".join(f"{c} {x:.3g}" for c, x in v.items()),
    )


def _sd(inp: Inputs, c: str) -> float:
    return float(_col(_uneven(inp, c), "v_avg").std(ddof=1))


def _sd_ratio(num: Sequence[str], den: str) -> Callable[[Inputs], Ours]:
    def f(inp: Inputs) -> Ours:
        s = {c: _sd(inp, c) for c in (*num, den)}
        return Ours(
            min(s[c] for c in num) / s[den],
            None,
            "SD of v: " + ", ".join(f"{c} {x:.3g}" for c, x in s.items()),
        )

    return f


def _max_v_ratio(inp: Inputs) -> Ours:
    m = {c: float(_col(_uneven(inp, c), "v_avg").max())
         for c in ("shc_lu_T", "shc_learned_T", "serpenoid_T")}  # fmt: skip
    return Ours(
        min(m["shc_lu_T"], m["shc_learned_T"]) / m["serpenoid_T"],
        None,
        "max v: " + ", ".join(f"{c} {x:.3g}" for c, x in m.items()),
    )


def _kruskal_p(metric: str) -> Callable[[Inputs], Ours]:
    def f(inp: Inputs) -> Ours:
        k = inp.stat(metric, "kruskal")
        if k.empty:
            raise Missing(f"stats/{metric}/kruskal.csv is empty")
        r = k.iloc[0]
        return Ours(
            float(r["p"]),
            None,
            f"H = {float(r['H']):.4g}, n = {float(r['n_total']):.0f}",
        )

    return f


def _dunn_p(metric: str, a: str, b: str, direction: int | None):
    """p of a vs b; ``direction`` +1: a ranks higher, −1: lower (when significant)."""

    def f(inp: Inputs) -> Ours:
        p, d = _dunn(inp, metric, a, b)
        ok = None
        if direction is not None and p < ALPHA:
            ok = bool(np.sign(d) == direction)
        return Ours(p, ok, f"mean-rank diff ({a} − {b}) {d:+.4g}")

    return f


def _mean_v_pct(a: Sequence[str], b: str) -> Callable[[Inputs], Ours]:
    def f(inp: Inputs) -> Ours:
        if len(a) == 1:
            va = _mean_v(inp, a[0])
        else:  # pooled runs of several controllers
            va = float(pd.concat([_col(_uneven(inp, c), "v_avg") for c in a]).mean())
        vb = _mean_v(inp, b)
        return Ours(
            _pct(va, vb), None, f"mean v {'+'.join(a)} {va:.4g}, {b} {vb:.4g} m/s"
        )

    return f


def _serp_T_extreme(col: str, how: str) -> Callable[[Inputs], float]:
    def f(inp: Inputs) -> float:
        x = _col(_uneven(inp, "serpenoid_T"), col).replace([np.inf, -np.inf], np.nan)
        return float(x.min() if how == "min" else x.max())

    return f


def _uneven_section(inp: Inputs) -> pd.DataFrame:
    ch = inp.channel_table()
    lead = float(inp.config["uneven"]["lead_in_length"])
    return ch[ch["x"] > lead]


def _width_ratio(how: str) -> Callable[[Inputs], Ours]:
    def f(inp: Inputs) -> Ours:
        from shcsnake.channels import channel_width_profile, read_channel

        ch = inp.channel_table()
        lead = float(inp.config["uneven"]["lead_in_length"])
        vals = []
        for c in sorted(ch["channel"].unique()):
            prof = channel_width_profile(read_channel(ch, int(c)))
            prof = prof[prof["x"] > lead]
            vals.append(
                prof["clearance"].min() if how == "min" else prof["width"].max()
            )
        w = float(min(vals) if how == "min" else max(vals))
        what = "narrowest clearance" if how == "min" else "widest vertical gap"
        return Ours(
            w / _robot_width(inp), None, f"{what} {w:.3g} m, {len(vals)} channels"
        )

    return f


def _lateral_wander(inp: Inputs) -> Ours:
    from shcsnake.robot import Robot

    sec = _uneven_section(inp)
    length = Robot.from_config(inp.config).length
    worst = []
    for _, g in sec.groupby("channel"):
        g = g.sort_values("x")
        x, c = g["x"].to_numpy(), 0.5 * (g["y_upper"] + g["y_lower"]).to_numpy()
        j = np.searchsorted(x, x + length, side="right")
        shifts = [np.ptp(c[i:k]) for i, k in enumerate(j) if k - i > 1]
        worst.append(max(shifts) if shifts else np.nan)
    w = np.asarray(worst) / _robot_width(inp)
    return Ours(
        float(np.nanmax(w)),
        None,
        f"per-channel max {np.nanmin(w):.2f}–{np.nanmax(w):.2f} robot widths",
    )


# ----------------------------------------------------------------------------- claims


def _table4_claims() -> list[Claim]:
    cols = (("v_avg", "average velocity (m/s)"), ("cot", "overall COT"),
            ("cot_after_1s", "COT after t = 1 s"))  # fmt: skip
    text = {
        ("serpenoid", "v_avg"): " (§3.1.1: ≈ 0.28)",
        ("shc_lu", "v_avg"): " (§3.1.1: ≈ 0.28)",
        ("serpenoid", "cot_after_1s"): " (§3.1.1: 0.097; §3.1.2: 0.0972)",
        ("shc_lu", "cot_after_1s"): " (§3.1.1/§3.1.3: 0.087; §3.1.2: 0.0867)",
        ("shc_anguilliform", "cot_after_1s"): " (§3.1.2: 0.0718)",
        ("shc_anguilliform", "v_avg"): " (§3.1.2: 0.166)",
        ("shc_learned", "v_avg"): " (§3.1.3: 0.32)",
        ("shc_learned", "cot_after_1s"): " (§3.1.3: 0.10)",
        ("serpenoid", "cot"): " (§3.1.1: 0.126)",
    }
    out = []
    for c, values in PAPER_TABLE4.items():
        for (col, what), paper in zip(cols, values, strict=True):
            out.append(
                Claim(
                    f"t4.{col}.{c}",
                    T4,
                    f"{LABELS[c]}: {what}" + text.get((c, col), ""),
                    paper,
                    lambda inp, c=c, col=col: _ow_val(inp, c, col),
                    Check.rel(0.10),
                )
            )
    return out


def _table5_claims() -> list[Claim]:
    what = {
        "continual_pct": ("progress continual (%)", None),
        "intermittent_pct": ("progress intermittent (%)", None),
        "ceased_pct": ("progress ceased (%)", None),
        "cot_lower": ("COT 95 % BCa CI lower", ("cot", "lower")),
        "cot_upper": ("COT 95 % BCa CI upper", ("cot", "upper")),
        "v_lower": ("velocity 95 % BCa CI lower (m/s)", ("v_avg", "lower")),
        "v_upper": ("velocity 95 % BCa CI upper (m/s)", ("v_avg", "upper")),
    }
    out = []
    for c, values in PAPER_TABLE5.items():
        for col, paper in zip(TABLE5_COLUMNS, values, strict=True):
            label, src = what[col]
            if src is None:
                cat = col.removesuffix("_pct")
                fn = lambda inp, c=c, cat=cat: _progress_pct(inp, c, cat)  # noqa: E731
                check = Check.abs(10, " pp")
            else:
                fn = lambda inp, c=c, src=src: _bca(inp, src[0], c, src[1])  # noqa: E731
                check = Check.rel(0.20)
            out.append(
                Claim(f"t5.{col}.{c}", T5, f"{LABELS[c]}: {label}", paper, fn, check)
            )
    return out


_VALID = {"serpenoid": 59, "serpenoid_T": 65, "shc_lu": 62, "shc_lu_T": 64,
          "shc_learned_T": 62}  # fmt: skip


def _build() -> tuple[Claim, ...]:
    C = Claim
    ow = _ow_val
    p = 100.0  # for readability of the paper's percentages below
    claims: list[Claim] = [
        # ---------------------------------------------------------------- §3.1.1
        C("ow.lu.v_comparable", S311,
          "v_serpenoid ≈ v_LU-SHC ≈ 0.28 m/s: LU-SHC speed vs serpenoid (%)",
          round(p * (0.281 / 0.284 - 1), 2),
          lambda i: _pct(ow(i, "shc_lu", "v_avg"), ow(i, "serpenoid", "v_avg")),
          Check.within(5, " %")),
        C("ow.lu.cot1_better", S311,
          "LU-SHC slightly better steady-state efficiency (COT₁ 0.087 vs 0.097), % diff",
          round(p * (0.087 / 0.097 - 1), 2),
          lambda i: _pct(ow(i, "shc_lu", "cot_after_1s"), ow(i, "serpenoid", "cot_after_1s")),
          Check.sign()),
        C("ow.serp.transient_30pct", S311,
          "serpenoid overall COT 0.126 is 30 % above its steady-state value",
          30.0,
          lambda i: _pct(ow(i, "serpenoid", "cot"), ow(i, "serpenoid", "cot_after_1s")),
          Check.sign(5)),
        C("ow.lu.transient_1pct", S311,
          "LU-SHC overall COT only 1 % above its steady-state value",
          1.0,
          lambda i: _pct(ow(i, "shc_lu", "cot"), ow(i, "shc_lu", "cot_after_1s")),
          Check.abs(3, " pp")),
        C("ow.lu.overall_cot_lower", S311,
          "SHC avoids the transient cost: overall COT LU-SHC vs serpenoid (%)",
          round(p * (0.088 / 0.126 - 1), 2),
          lambda i: _pct(ow(i, "shc_lu", "cot"), ow(i, "serpenoid", "cot")),
          Check.sign()),
        C("ow.lu.amp_similar", S311,
          "SHC produces joint oscillations similar to serpenoid's: mean amplitude (%)",
          "similar",
          lambda i: _pct(_mean_amp("shc_lu")(i), _mean_amp("serpenoid")(i)),
          Check.within(15, " %")),
        C("ow.serp.amp_near_30", S311,
          "serpenoid joint amplitudes differ (slightly) from α_h = 30°: mean (deg)",
          30.0, _mean_amp("serpenoid"), Check.rel(0.20)),
        C("ow.lu.amp_near_30", S311,
          "LU-SHC joint amplitudes differ (slightly) from α_h = 30°: mean (deg)",
          30.0, _mean_amp("shc_lu"), Check.rel(0.20)),
        # ---------------------------------------------------------------- §3.1.2
        C("ow.angu.g5", S312,
          "anterior-joint weights scaled by g₅ = 14 % (weight amplitude ratio, %)",
          14.0,
          lambda i: p * float(_angu_w(i)[4].max() / _lu_w(i)[4].max()),
          Check.rel(0.05)),
        C("ow.angu.amp5_lu", S312, "LU-SHC anterior (joint 5) amplitude (deg)",
          29.5, lambda i: ow(i, "shc_lu", "amp_5"), Check.rel(0.10)),
        C("ow.angu.amp5_angu", S312, "anguilliform anterior (joint 5) amplitude (deg)",
          4.0, lambda i: ow(i, "shc_anguilliform", "amp_5"), Check.rel(0.25)),
        C("ow.angu.amp5_ratio", S312,
          "anterior amplitude anguilliform / LU = 13.6 % (≈ g₅)",
          13.6,
          lambda i: p * ow(i, "shc_anguilliform", "amp_5") / ow(i, "shc_lu", "amp_5"),
          Check.abs(3, " pp")),
        C("ow.angu.amp_decreasing", S312,
          "anguilliform joint amplitudes decrease from tail to head (like the weights)",
          "decreasing", _angu_amp_decreasing, Check.flag()),
        C("ow.angu.slower", S312,
          "anguilliform swims slower (0.166 m/s) than LU-SHC: % diff",
          round(p * (0.166 / 0.281 - 1), 2),
          lambda i: _pct(ow(i, "shc_anguilliform", "v_avg"), ow(i, "shc_lu", "v_avg")),
          Check.sign()),
        C("ow.angu.eff_vs_serp", S312,
          "anguilliform 26.1 % more efficient than serpenoid (COT₁ 0.0718 vs 0.0972)",
          26.1,
          lambda i: -_pct(ow(i, "shc_anguilliform", "cot_after_1s"),
                          ow(i, "serpenoid", "cot_after_1s")),
          Check.sign(5)),
        C("ow.angu.eff_vs_lu", S312,
          "anguilliform 17 % more efficient than LU-SHC (COT₁ 0.0718 vs 0.0867)",
          17.0,
          lambda i: -_pct(ow(i, "shc_anguilliform", "cot_after_1s"),
                          ow(i, "shc_lu", "cot_after_1s")),
          Check.sign(5)),
        C("ow.weights.lu_40", S312,
          "LU-SHC peak weights consistently 40° apart (Δδ^w, deg; all within ±2°)",
          40.0, _weight_offsets(_lu_w, 40.0, 2.0), Check.abs(2, "°")),
        C("ow.weights.angu_40", S312,
          "anguilliform peak weights consistently 40° apart (Δδ^w, deg)",
          40.0, _weight_offsets(_angu_w, 40.0, 2.0), Check.abs(2, "°")),
        # ---------------------------------------------------------------- §3.1.3
        C("ow.learned.faster", S313,
          "learned SHC 12.3 % faster than LU-SHC (0.32 m/s)",
          12.3,
          lambda i: _pct(ow(i, "shc_learned", "v_avg"), ow(i, "shc_lu", "v_avg")),
          Check.sign(5)),
        C("ow.learned.cot1_up", S313,
          "steady-state COT rises from 0.087 (LU) to 0.10 (learned): % diff",
          round(p * (0.10 / 0.087 - 1), 2),
          lambda i: _pct(ow(i, "shc_learned", "cot_after_1s"), ow(i, "shc_lu", "cot_after_1s")),
          Check.sign()),
        C("ow.learned.weight_amps", S313,
          "learned weights: higher amplitude at posterior joints (1–2), lower at "
          "anterior joints (4–5) than LU",
          "post. ↑, ant. ↓", _learned_weight_amps, Check.flag()),
        C("ow.learned.amp_slope", S313,
          "learned joint amplitudes decrease gradually towards the head (slope)",
          "< 0", _learned_amp_slope, Check.below(0, "°/joint")),
        C("ow.weights.learned_30", S313,
          "learned weight phase offsets mostly near 30° (median Δδ^w, deg)",
          30.0, _learned_offsets, Check.abs(5, "°")),
        *[
            C(f"ow.phase_pred.{c}", S313,
              f"{LABELS[c]}: weight phase offsets predict joint phase offsets "
              "(mean |Δδ − Δδ^w|, deg)",
              "small", _phase_prediction(c, w), Check.below(10, "°"))
            for c, w in (("shc_lu", _lu_w), ("shc_anguilliform", _angu_w),
                         ("shc_learned", _learned_w))
        ],
        # ---------------------------------------------------------------- §3.2
        C("st.narrowest_backwards", S32,
          "all controllers move backwards in the narrowest channel (max v, m/s)",
          "< 0", _narrowest_backwards, Check.below(0, " m/s")),
        *[
            C(f"st.forward_lower_width.{b}", S32,
              f"{LABELS[b + '_T']} makes forward progress at a lower width than "
              f"{LABELS[b]} (first forward width, m)",
              "lower", _forward_lower(b), Check.flag())
            for b in ("serpenoid", "shc_lu")
        ],
        *[
            C(f"st.tactile_faster.{b}", S32,
              f"{LABELS[b + '_T']} keeps a higher velocity than {LABELS[b]} "
              "(mean v difference over widths, m/s)",
              "> 0", _mean_v_gap(b + "_T", b), Check.above(0, " m/s"))
            for b in ("serpenoid", "shc_lu")
        ],
        *[
            C(f"st.tactile_cot_lower.{b}", S32,
              f"COT of {LABELS[b + '_T']} consistently lower than {LABELS[b]}'s "
              "(% of widths)",
              100.0, _cot_lower_share(b), Check.at_least(90, " %"))
            for b in ("serpenoid", "shc_lu")
        ],
        *[
            C(f"st.shc_T_faster_than_serp_T.{x}", S32,
              f"{LABELS[x]} faster than Serpenoid (+T) (mean v difference, m/s)",
              "> 0", _mean_v_gap(x, "serpenoid_T"), Check.above(0, " m/s"))
            for x in ("shc_lu_T", "shc_learned_T")
        ],
        C("st.learned_T_vs_lu_T", S32,
          "speed benefit of gait optimisation retained: learned (+T) vs LU (+T) "
          "(mean v difference, m/s)",
          "> 0", _mean_v_gap("shc_learned_T", "shc_lu_T"), Check.above(0, " m/s")),
        C("st.learned_T_fastest", S32,
          "learned SHC (+T) fastest of all controllers in most regimes (% of widths)",
          "most", _learned_fastest, Check.above(50, " %")),
        C("st.v_rises_with_width", S32,
          "forward velocity generally increases with width (min Spearman ρ)",
          "> 0", _v_rises_with_width, Check.above(0)),
        *[
            C(f"st.cot_narrow_similar.{x}", S32,
              f"{LABELS[x]} efficiency similar to Serpenoid (+T) below ≈ 0.45 m "
              "(median COT ratio − 1, %)",
              "similar", _cot_ratio(x, wide=False), Check.within(25, " %"))
            for x in ("shc_lu_T", "shc_learned_T")
        ],
        *[
            C(f"st.cot_wide_better.{x}", S32,
              f"{LABELS[x]} more efficient than Serpenoid (+T) above ≈ 0.45 m "
              "(median COT ratio − 1, %)",
              "< 0", _cot_ratio(x, wide=True), Check.below(0, " %"))
            for x in ("shc_lu_T", "shc_learned_T")
        ],
        C("st.lu_T_more_efficient_somewhere", S32,
          "LU-SHC (+T) modestly more efficient than learned (+T) in some conditions "
          "(% of widths)",
          "> 0", _lu_T_beats_learned_somewhere, Check.above(0, " %")),
        C("st.w030.tactile_forward", S32,
          "0.3 m channel: tactile controllers move forward (min v of +T, m/s)",
          "> 0", _w030(("serpenoid_T", "shc_lu_T", "shc_learned_T"), "min"),
          Check.above(0, " m/s")),
        C("st.w030.untactile_backward", S32,
          "0.3 m channel: unsensorised controllers push backwards (max v, m/s)",
          "< 0", _w030(("serpenoid", "shc_lu"), "max"), Check.below(0, " m/s")),
        C("st.w030.shc_T_fastest", S32,
          "0.3 m channel: SHC (+T) faster than sensor-free and serpenoid (+T) "
          "(margin, m/s)",
          "> 0", _w030_shc_T_margin, Check.above(0, " m/s")),
        # ---------------------------------------------------------------- §3.3
        C("un.n_channels", S33, "65 uneven channels per controller",
          65, _n_channels, Check.abs(0)),
        *[
            C(f"un.n_valid.{c}", S33, f"{LABELS[c]}: valid runs (of 65)",
              n, _n_valid(c), Check.abs(3))
            for c, n in _VALID.items()
        ],
        C("un.paired_further.shc_lu", S33,
          "LU-SHC (+T) moves further than LU-SHC in 95 % of paired valid channels",
          95.0, _paired_further("shc_lu"), Check.abs(10, " pp")),
        C("un.paired_further.serpenoid", S33,
          "Serpenoid (+T) moves further than serpenoid in 98 % of paired valid channels",
          98.0, _paired_further("serpenoid"), Check.abs(10, " pp")),
        C("un.serp_T_most_continual", S33,
          "Serpenoid (+T) shows continual progress in the most channels (62 %)",
          62.0, _most_continual, Check.flag()),
        C("un.intermittent.learned_gt_lu_T", S33,
          "learned (+T) recovers more often (intermittent 27 %) than LU (+T) (text: "
          "14 %; Table 5: 20 %), pp",
          27.0 - 14.0, _pct_gap("shc_learned_T", "shc_lu_T", "intermittent"),
          Check.sign()),
        *[
            C(f"un.ceased_gt_serp_T.{x}", S33,
              f"{LABELS[x]} trapped more often than Serpenoid (+T) (ceased, pp)",
              PAPER_TABLE5[x][2] - PAPER_TABLE5["serpenoid_T"][2],
              _pct_gap(x, "serpenoid_T", "ceased"), Check.sign())
            for x in ("shc_lu_T", "shc_learned_T")
        ],
        *[
            C(f"un.untrapped_faster.{x}", S33,
              f"when not trapped, {LABELS[x]} swims further than Serpenoid (+T) "
              "(mean v of continual runs, difference m/s)",
              "> 0", _untrapped_gap(x, "serpenoid_T"), Check.above(0, " m/s"))
            for x in ("shc_lu_T", "shc_learned_T")
        ],
        C("un.untrapped_learned_best", S33,
          "learned SHC (+T) gives the greatest progress when not trapped "
          "(mean v of continual runs, m/s)",
          "greatest", _untrapped_learned_best, Check.flag()),
        C("un.shc_T_variable", S33,
          "SHC (+T) controllers vary more than Serpenoid (+T) (min SD ratio of v)",
          "> 1", _sd_ratio(("shc_lu_T", "shc_learned_T"), "serpenoid_T"), Check.above(1)),
        C("un.shc_T_max_progress", S33,
          "SHC (+T) achieve greater maximal progress than Serpenoid (+T) "
          "(min ratio of max v)",
          "> 1", _max_v_ratio, Check.above(1)),
        C("un.kw.v_avg", S33, "Kruskal–Wallis on mean velocity: p = 2.7e-30",
          2.7e-30, _kruskal_p("v_avg"), Check.pval()),
        C("un.v.learned_T_vs_serp_T", S33,
          "learned SHC (+T) 28.8 % faster than Serpenoid (+T) on average",
          28.8, _mean_v_pct(("shc_learned_T",), "serpenoid_T"), Check.sign(10)),
        C("un.dunn.v.learned_T~serpenoid_T", S33,
          "Dunn–Šidák velocity, learned (+T) faster than Serpenoid (+T): p = 0.014",
          0.014, _dunn_p("v_avg", "shc_learned_T", "serpenoid_T", +1), Check.pval()),
        C("un.dunn.v.learned_T~lu_T", S33,
          "Dunn–Šidák velocity, learned (+T) similar to LU (+T): p = 0.31",
          0.31, _dunn_p("v_avg", "shc_learned_T", "shc_lu_T", None), Check.pval()),
        C("un.v.learned_T_vs_lu_T", S33,
          "learned (+T) slightly higher mean velocity than LU (+T) (%)",
          "> 0", _mean_v_pct(("shc_learned_T",), "shc_lu_T"), Check.above(0, " %")),
        C("un.v.learned_T_lower_sd", S33,
          "learned (+T) lower variance than LU (+T) (SD ratio of v)",
          "< 1", _sd_ratio(("shc_learned_T",), "shc_lu_T"), Check.below(1)),
        C("un.kw.cot", S33, "Kruskal–Wallis on COT: p = 6.8e-38",
          6.8e-38, _kruskal_p("cot"), Check.pval()),
        *[
            C(f"un.dunn.cot.{a}~{b}", S33, f"Dunn–Šidák COT, {text}",
              pv, _dunn_p("cot", a, b, d), Check.pval())
            for a, b, d, pv, text in (
                ("shc_learned_T", "shc_lu", -1, 9.0e-8,
                 "learned (+T) more efficient than LU-SHC: p = 9.0e-8"),
                ("shc_lu_T", "shc_lu", -1, 2.3e-8, "LU (+T) more efficient than LU-SHC: p = 2.3e-8"),
                ("shc_learned_T", "shc_lu_T", None, 0.999,
                 "learned (+T) similar to LU (+T): p > 0.999"),
                ("serpenoid_T", "shc_learned_T", -1, 6.9e-4,
                 "Serpenoid (+T) more efficient than learned (+T): p = 6.9e-4"),
                ("serpenoid_T", "shc_lu_T", -1, 1.8e-4,
                 "Serpenoid (+T) more efficient than LU (+T): p = 1.8e-4"),
            )
        ],
        # ---------------------------------------------------------------- §4
        C("disc.learned_12pct", S4,
          "gait optimisation: 12 % speed increase in open water (learned vs LU)",
          12.0,
          lambda i: _pct(ow(i, "shc_learned", "v_avg"), ow(i, "shc_lu", "v_avg")),
          Check.sign(5)),
        C("disc.proportional", S4,
          "weights relate proportionally to joint amplitudes: anguilliform/LU "
          "amplitude ratio vs g(i, n) (max |diff|, pp)",
          "≈ g", _angu_proportional, Check.below(5, " pp")),
        C("disc.width_min", S4, "uneven channels ≥ 1.7 robot widths wide",
          1.7, _width_ratio("min"), Check.rel(0.05)),
        C("disc.width_max", S4, "uneven channels ≤ 2.8 robot widths wide",
          2.8, _width_ratio("max"), Check.rel(0.05)),
        C("disc.wander", S4,
          "centre line wanders up to 3 robot widths over one robot length "
          "(§2.3.3: 1.6–3.0)",
          3.0, _lateral_wander, Check.rel(0.20)),
        C("disc.serp_T_v_min", S4, "Serpenoid (+T) velocity range low end 0.037 m/s",
          0.037, _serp_T_extreme("v_avg", "min"), Check.rel(0.20)),
        C("disc.serp_T_v_max", S4, "Serpenoid (+T) velocity range high end 0.10 m/s",
          0.10, _serp_T_extreme("v_avg", "max"), Check.rel(0.20)),
        C("disc.serp_T_cot_min", S4, "Serpenoid (+T) COT range low end 0.56",
          0.56, _serp_T_extreme("cot", "min"), Check.rel(0.20)),
        C("disc.serp_T_cot_max", S4, "Serpenoid (+T) COT range high end 2.4",
          2.4, _serp_T_extreme("cot", "max"), Check.rel(0.20)),
        C("disc.shc_T_25_3pct", S4,
          "tactile SHC improves mean velocity by 25.3 % over Serpenoid (+T) "
          "(read as LU (+T) and learned (+T) runs pooled)",
          25.3, _mean_v_pct(("shc_lu_T", "shc_learned_T"), "serpenoid_T"),
          Check.sign(10)),
    ]  # fmt: skip
    claims += _table4_claims()
    claims += _table5_claims()
    order = {s: k for k, s in enumerate(SECTIONS)}
    claims.sort(
        key=lambda c: order[c.section]
    )  # stable: registry order within a section
    ids = [c.id for c in claims]
    dup = {i for i in ids if ids.count(i) > 1}
    if dup:  # pragma: no cover - registry sanity
        raise RuntimeError(f"duplicate claim ids: {sorted(dup)}")
    return tuple(claims)


CLAIMS: tuple[Claim, ...] = _build()


# ---------------------------------------------------------------------------- outputs


def scorecard(inp: Inputs, claims: Sequence[Claim] = CLAIMS) -> pd.DataFrame:
    """Evaluate ``claims`` on ``inp``: one row per claim, columns :data:`COLUMNS`."""
    return pd.DataFrame([c.evaluate(inp) for c in claims], columns=list(COLUMNS))


def summary_counts(card: pd.DataFrame) -> dict[str, int]:
    v = card["verdict"].value_counts()
    return {k: int(v.get(k, 0)) for k in ("holds", "fails", "n/a")}


def _cell(v: Any, kind: str = "") -> str:
    if v is None:
        return "—"
    if isinstance(v, bool | np.bool_):
        return "yes" if v else "no"
    if _is_num(v):
        x = float(v)
        if not math.isfinite(x):
            return "NaN" if math.isnan(x) else ("∞" if x > 0 else "−∞")
        if x != 0 and (abs(x) < 1e-3 or abs(x) >= 1e5):
            return f"{x:.2g}"
        return f"{x:.4g}"
    return str(v).replace("|", "\\|").replace("\n", " ")


def format_markdown(card: pd.DataFrame, title: str = "Fidelity scorecard") -> str:
    """The scorecard as Markdown: header with the rules, summary line, table by section."""
    n = summary_counts(card)
    lines = [
        f"# {title}",
        "",
        "Every number and claim of the paper's results (§3.1–3.3), Discussion (§4) and "
        "Tables 4–5, with our value beside the paper's. Generated by `shcsnake "
        "scorecard`; do not edit by hand.",
        "",
        "Columns: **id** (stable claim id), **statement** (the paper's claim, short), "
        "**paper** (the paper's value), **ours** (the same quantity from our results), "
        "**Δ** = ours − paper and **Δ %** = Δ / |paper| (numbers only), **tolerance** "
        "(the rule applied), **verdict** (`holds` / `fails` / `n/a`), **note** (our "
        "inputs, or why a claim is n/a).",
        "",
        "Rules:",
        "",
        *[f"- {r}" for r in RULES],
        "",
        f"**Summary: {n['holds']} holds, {n['fails']} fails, {n['n/a']} n/a** "
        f"(of {len(card)} claims).",
        "",
    ]
    for section in SECTIONS:
        sub = card[card["section"] == section]
        if sub.empty:
            continue
        k = summary_counts(sub)
        lines += [
            f"## {section}",
            "",
            f"{k['holds']} holds, {k['fails']} fails, {k['n/a']} n/a.",
            "",
            "| id | statement | paper | ours | Δ | Δ % | tolerance | verdict | note |",
            "|---|---|---|---|---|---|---|---|---|",
        ]
        for r in sub.itertuples(index=False):
            verdict = {"holds": "holds", "fails": "**fails**"}.get(r.verdict, r.verdict)
            lines.append(
                "| "
                + " | ".join(
                    [
                        f"`{r.id}`",
                        _cell(r.statement),
                        _cell(r.paper),
                        _cell(r.ours),
                        _cell(r.diff_abs) if np.isfinite(r.diff_abs) else "",
                        _cell(r.diff_pct) if np.isfinite(r.diff_pct) else "",
                        _cell(r.tolerance),
                        verdict,
                        _cell(r.note),
                    ]
                )
                + " |"
            )
        lines.append("")
    return "\n".join(lines)


def _csv(card: pd.DataFrame) -> str:
    out = card.copy()
    for col in ("paper", "ours"):
        out[col] = [
            "" if v is None else (repr(float(v)) if _is_num(v) else str(v))
            for v in out[col]
        ]
    return out.to_csv(index=False, float_format="%.6g", lineterminator="\n")


def write_scorecard(card: pd.DataFrame, md_path: str | Path) -> tuple[Path, Path]:
    """Write ``md_path`` and the CSV beside it (same stem, ``.csv``), both atomically."""
    md_path = Path(md_path)
    csv_path = md_path.with_suffix(".csv")
    write_text_atomic(csv_path, _csv(card))
    write_text_atomic(md_path, format_markdown(card))
    return md_path, csv_path
