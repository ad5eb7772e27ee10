"""The named metrics of the fidelity scorecard: our value of each claim, from the results.

A claim of ``data/claims.yaml`` names one metric of :data:`METRICS` and its arguments;
the metric reads the pipeline's outputs through an :class:`Inputs` and returns our value
(a number, or an :class:`Ours` with an extra condition ``ok`` and a note). A metric
raises :class:`Missing` when an input it needs is absent (the claim reads ``n/a``).

Arguments use the paper's vocabulary: ``controller`` (a controller id, SPEC §3),
``column`` (a column of ``runs.parquet``: ``v_avg``, ``cot``, ``cot_after_1s``,
``amp_5``, …), ``a``/``b`` (the two controllers compared, ``a`` relative to ``b``),
``base`` (an unsensorised controller, compared with its tactile variant ``base_T``),
``weights`` (``lu``, ``anguilliform`` or ``learned``: the SHC weight matrix w),
``value`` (the metric of ``shcsnake stats``: ``v_avg`` or ``cot``).

Inputs (all optional; a metric whose input is missing raises :class:`Missing`):

* ``runs.parquet`` — the aggregated run rows (open water, straight, uneven);
* ``stats/{v_avg,cot}/{kruskal,dunn,bca}.csv`` — ``shcsnake stats`` of the uneven runs;
* ``learning/weights.json`` — the learned λ (weight phases and amplitudes);
* ``channels/uneven.parquet`` — the uneven channels (width and wander of the Discussion);
* a config (the packaged paper config by default) for the LU λ and the robot geometry.
"""

from __future__ import annotations

import inspect
import math
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from shcsnake import STUDY_CONTROLLERS, layout
from shcsnake._fixed import line_slope
from shcsnake.progress import (
    PROGRESS_CATEGORIES,
    progress_percentages,
    valid_uneven_runs,
)

__all__ = ["ALPHA", "CONFIG_READS", "METRICS", "Inputs", "Missing", "Ours", "metric"]

#: The config fields the claims' metrics read (``Inputs.config``; a section stands for
#: every field under it), beyond their files: the workflow's rerun param of the
#: scorecard and of a draw's claims (:func:`shcsnake.stages.fields_key`).
#: tests/test_stages.py evaluates every claim on a config that records its reads.
CONFIG_READS = ("robot", "shc.lambda", "uneven.lead_in_length")

ALPHA = 0.05  # significance level of the p-value claims


class Missing(Exception):
    """An input a claim needs is absent: the claim reads ``n/a``."""


@dataclass(frozen=True)
class Ours:
    """Our value of a claim, an optional extra condition ``ok`` and a note.

    ``error`` is the Monte-Carlo standard error of a value that comes from a random
    method (a bootstrap bound); the scorecard then says when the verdict is within
    two errors of flipping.

    Two fields serve the judgement over replicated channel draws (SPEC §11,
    :mod:`shcsnake.replicates`): ``count`` = (runs in the class, runs) of a
    percentage or a count of runs (Fisher's exact test against the paper's count),
    and ``statistic``, the test statistic behind a p-value (Kruskal–Wallis H, or the
    signed Dunn z, positive where ``a`` ranks higher).
    """

    value: Any
    ok: bool | None = None
    note: str = ""
    error: float | None = None
    count: tuple[int, int] | None = None
    statistic: float | None = None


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

    #: What a claim can read that a replicated channel draw changes: the uneven runs,
    #: their statistics and the channels themselves (:attr:`reads`).
    DRAWN = frozenset({"uneven", "stats", "channels"})

    def __post_init__(self) -> None:
        r = Path(self.results)
        self.runs_path = Path(self.runs or r / layout.RUNS)
        self.stats_dir = Path(self.stats or r / layout.STATS)
        self.weights_path = Path(self.weights or r / layout.WEIGHTS)
        self.channels_path = Path(self.channels or r / layout.CHANNELS)
        self._cache: dict[str, Any] = {}
        #: the inputs read so far: experiment names of the run rows, "stats",
        #: "channels", "weights" (:meth:`reading` resets it for one claim)
        self.reads: set[str] = set()

    def reads_draw(self) -> bool:
        """Whether anything read since the last reset depends on the channel draw."""
        return bool(self.reads & self.DRAWN)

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
        """``runs.parquet``."""
        return self._load("runs", self.runs_path, pd.read_parquet)

    def stat(self, value: str, name: str) -> pd.DataFrame:
        """``stats/{value}/{name}.csv`` (``name``: kruskal, dunn or bca)."""
        path = Path(layout.stats_file(value, name, self.stats_dir))
        self.reads.add("stats")
        return self._load(f"stats/{value}/{name}", path, pd.read_csv)

    def learned_lambda(self) -> np.ndarray:
        """The learned λ (5 × 4) of ``learning/weights.json``."""
        from shcsnake.weights import read_weights as load_weights

        self.reads.add("weights")
        if "weights" in self.frames:
            return np.asarray(self.frames["weights"], dtype=float)
        return self._load("weights", self.weights_path, load_weights)

    def channel_table(self) -> pd.DataFrame:
        """``channels/uneven.parquet``: the wall vertices of the uneven channels."""
        self.reads.add("channels")
        return self._load("channels", self.channels_path, pd.read_parquet)

    @cached_property
    def config(self) -> dict[str, Any]:
        """The config given, else the packaged paper config."""
        if self.cfg is not None:
            return self.cfg
        from shcsnake.config import load_config

        return load_config()


# --------------------------------------------------------------------------- registry

#: name → metric function ``f(inputs, **args) -> float | Ours``.
METRICS: dict[str, Callable[..., Any]] = {}


def metric(fn: Callable[..., Any]) -> Callable[..., Any]:
    """Register ``fn`` in :data:`METRICS` under its name."""
    params = list(inspect.signature(fn).parameters)
    if not params or params[0] != "inp":
        raise TypeError(f"metric {fn.__name__} must take the Inputs first (inp)")
    METRICS[fn.__name__] = fn
    return fn


# ------------------------------------------------------------------------ data access


def _str(s: pd.Series) -> pd.Series:
    return s.astype(str)


def _experiment(inp: Inputs, name: str) -> pd.DataFrame:
    inp.reads.add(name)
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


def _study_order(*groups: Sequence[str]) -> list[str]:
    """The controllers of ``groups``, once each, in the study's order."""
    wanted = {c for g in groups for c in g}
    return [c for c in STUDY_CONTROLLERS if c in wanted]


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


def _uneven(inp: Inputs, c: str) -> pd.DataFrame:
    """The valid uneven-channel runs of ``c`` (Missing if ``c`` has no uneven run)."""
    un = _experiment(inp, "uneven")
    r = un[_str(un["controller"]) == c]
    if r.empty:
        raise Missing(f"no uneven runs of {c}")
    _col(r, "status")
    return valid_uneven_runs(r)


def _progress_pct(inp: Inputs, c: str, cat: str) -> float:
    return _progress_count(inp, c, cat).value


def _progress_count(inp: Inputs, c: str, cat: str) -> Ours:
    """% of ``c``'s valid uneven runs in ``cat``, with the count (runs in ``cat``, runs)."""
    r = _uneven(inp, c)
    if r.empty:
        return Ours(np.nan, count=(0, 0))
    k = int((_str(_col(r, "progress")) == cat).sum())
    pct = float(progress_percentages(r, [c]).loc[c, cat])
    return Ours(pct, None, f"{k}/{len(r)} valid runs", count=(k, len(r)))


def _bca(inp: Inputs, value: str, c: str, col: str) -> float:
    b = inp.stat(value, "bca")
    r = b[_str(b["group"]) == c]
    if r.empty:
        raise Missing(f"stats/{value}/bca.csv has no group {c}")
    return float(r[col].iloc[0])


def _mean_v(inp: Inputs, c: str) -> float:
    """Mean uneven-channel velocity: from bca.csv, else from the run rows."""
    try:
        return _bca(inp, "v_avg", c, "mean")
    except Missing:
        return float(_col(_uneven(inp, c), "v_avg").mean())


def _dunn(inp: Inputs, value: str, a: str, b: str) -> tuple[float, float, float]:
    """(Šidák-adjusted p, mean rank of a − mean rank of b, signed z: + if a higher)."""
    d = inp.stat(value, "dunn")
    ga, gb = _str(d["group_a"]), _str(d["group_b"])
    for sel, sign in (((ga == a) & (gb == b), 1.0), ((ga == b) & (gb == a), -1.0)):
        hit = d[sel]
        if len(hit):
            diff = sign * float(hit["mean_rank_diff"].iloc[0])
            z = sign * float(hit["z"].iloc[0]) if "z" in hit else np.nan
            return float(hit["p_adj"].iloc[0]), diff, z
    raise Missing(f"stats/{value}/dunn.csv has no pair {a}–{b}")


def _weights(inp: Inputs, which: str) -> np.ndarray:
    """The SHC weight matrix w of the LU, anguilliform or learned gait (Eqs. 13–17)."""
    from shcsnake.control.shc import anguilliform_scale, lu_lambda, weight_matrix

    if which == "lu":
        return weight_matrix(lu_lambda(inp.config))
    if which == "anguilliform":
        n = len(inp.config["robot"]["half_length"])
        return weight_matrix(lu_lambda(inp.config) * anguilliform_scale(n)[:, None])
    if which == "learned":
        return weight_matrix(inp.learned_lambda())
    raise ValueError(f"unknown weights {which!r} (lu, anguilliform, learned)")


def _robot_width(inp: Inputs) -> float:
    return 2.0 * float(inp.config["robot"]["e1"])


def _fmt_list(xs: Iterable[float], digits: int = 3) -> str:
    return "[" + ", ".join(f"{x:.{digits}g}" for x in xs) + "]"


# ------------------------------------------------------------------ open water (§3.1)


@metric
def open_water(inp: Inputs, controller: str, column: str) -> float:
    """``column`` of the open-water run of ``controller`` (Table 4)."""
    return _ow_val(inp, controller, column)


@metric
def percent_change(
    inp: Inputs, a: str, b: str, column: str, column_b: str | None = None
) -> float:
    """Open water: 100 (a/b − 1) of ``column`` (of ``b``'s ``column_b`` if given)."""
    return _pct(_ow_val(inp, a, column), _ow_val(inp, b, column_b or column))


@metric
def percent_reduction(inp: Inputs, a: str, b: str, column: str) -> float:
    """Open water: how much lower ``a``'s ``column`` is than ``b``'s, in % of ``b``'s."""
    return -_pct(_ow_val(inp, a, column), _ow_val(inp, b, column))


@metric
def percent_ratio(inp: Inputs, a: str, b: str, column: str) -> float:
    """Open water: 100 a/b of ``column``."""
    return 100.0 * _ow_val(inp, a, column) / _ow_val(inp, b, column)


@metric
def mean_amplitude(inp: Inputs, controller: str) -> float:
    """Mean of the five joint amplitudes in open water (deg)."""
    return float(np.mean(_ow_vec(inp, controller, "amp", 5)))


@metric
def mean_amplitude_change(inp: Inputs, a: str, b: str) -> float:
    """100 (a/b − 1) of the mean joint amplitude in open water."""
    return _pct(mean_amplitude(inp, a), mean_amplitude(inp, b))


@metric
def amplitudes_decrease(inp: Inputs, controller: str) -> Ours:
    """Whether the joint amplitudes fall at every step from tail to head."""
    amp = _ow_vec(inp, controller, "amp", 5)
    steps = int(np.sum(np.diff(amp) < 0))
    return Ours(f"{steps}/4 steps down", steps == 4, f"amplitudes {_fmt_list(amp)}°")


@metric
def amplitude_slope(inp: Inputs, controller: str) -> Ours:
    """Least-squares slope of the joint amplitudes over joints 1…5 (deg per joint)."""
    amp = _ow_vec(inp, controller, "amp", 5)
    slope = line_slope(np.arange(1, 6), amp)  # fixed order, no LAPACK (_fixed)
    return Ours(slope, None, f"amplitudes {_fmt_list(amp)}° (deg per joint)")


@metric
def weight_amplitude_ratio(
    inp: Inputs, weights: str, reference: str, joint: int
) -> float:
    """100 × weight amplitude of ``joint`` (max of its row of w) over the reference's."""
    w, ref = _weights(inp, weights), _weights(inp, reference)
    return 100.0 * float(w[joint - 1].max() / ref[joint - 1].max())


@metric
def weight_phase_offsets(
    inp: Inputs, weights: str, target: float, tolerance: float
) -> Ours:
    """Mean weight phase offset Δδ^w (deg); ok when every offset is within tolerance."""
    from shcsnake.control.weight_phases import weight_phase_offsets_deg

    offs = weight_phase_offsets_deg(_weights(inp, weights))
    ok = bool(np.all(np.abs(offs - target) <= tolerance))
    return Ours(float(np.mean(offs)), ok, f"offsets {_fmt_list(offs)}°")


@metric
def median_weight_phase_offset(inp: Inputs, weights: str) -> Ours:
    """Median weight phase offset Δδ^w (deg)."""
    from shcsnake.control.weight_phases import weight_phase_offsets_deg

    offs = weight_phase_offsets_deg(_weights(inp, weights))
    return Ours(float(np.median(offs)), None, f"median of {_fmt_list(offs)}°")


@metric
def phase_prediction(inp: Inputs, controller: str, weights: str) -> Ours:
    """Mean |joint phase offset − weight phase offset| in open water (deg)."""
    from shcsnake.control.weight_phases import weight_phase_offsets_deg
    from shcsnake.metrics import wrap_deg

    wo = weight_phase_offsets_deg(_weights(inp, weights))
    jo = _ow_vec(inp, controller, "phase", 4)
    dev = np.abs(wrap_deg(jo - wo))
    return Ours(
        float(np.mean(dev)), None, f"joint {_fmt_list(jo)}° vs weights {_fmt_list(wo)}°"
    )


@metric
def learned_weight_amplitudes(inp: Inputs) -> Ours:
    """Learned minus LU weight amplitude at the posterior (1–2) and anterior (4–5) joints."""
    from shcsnake.control.weight_phases import weight_amplitude

    wl = weight_amplitude(_weights(inp, "learned"))
    wu = weight_amplitude(_weights(inp, "lu"))
    post, ant = float(np.mean(wl[:2] - wu[:2])), float(np.mean(wl[3:] - wu[3:]))
    return Ours(
        f"posterior {post:+.3g}, anterior {ant:+.3g}",
        post > 0 and ant < 0,
        f"learned {_fmt_list(wl)} vs LU {_fmt_list(wu)}",
    )


@metric
def anguilliform_proportional(inp: Inputs) -> Ours:
    """Max |anguilliform/LU joint amplitude ratio − g(i, n)| (pp)."""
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


# ------------------------------------------------------------- straight channels (§3.2)


@metric
def narrowest_max_velocity(inp: Inputs) -> Ours:
    """Highest velocity of any controller in the narrowest channel (m/s)."""
    tab = _straight(inp, "v_avg", STUDY_CONTROLLERS)
    w0 = tab.index.min()
    v = tab.loc[w0]
    return Ours(float(v.max()), None, f"W = {w0:.2f} m: {_fmt_list(v.to_numpy())} m/s")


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
    tab = _straight(inp, "v_avg", STUDY_CONTROLLERS).dropna()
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
    v = _at_width(inp, _study_order(top, rest), width)
    margin = min(v[c] for c in top) - max(v[c] for c in rest)
    return Ours(float(margin), None, ", ".join(f"{c} {x:.3g}" for c, x in v.items()))


@metric
def velocity_width_correlation(inp: Inputs) -> Ours:
    """Smallest Spearman ρ(width, v) over the study controllers."""
    tab = _straight(inp, "v_avg", STUDY_CONTROLLERS)
    rho = {}
    for c in tab.columns:
        v = tab[c].dropna()
        rho[c] = v.rank().corr(pd.Series(v.index, index=v.index).rank())  # Spearman
    text = ", ".join(f"{c} {r:.2f}" for c, r in rho.items())
    return Ours(float(min(rho.values())), None, f"Spearman ρ(width, v): {text}")


# --------------------------------------------------------------- uneven channels (§3.3)


@metric
def n_channels(inp: Inputs) -> Ours:
    """Most uneven channels run by any controller."""
    un = _experiment(inp, "uneven")
    key = "channel" if "channel" in un.columns else "environment"
    n = un.groupby(_str(un["controller"]), observed=True)[key].nunique()
    return Ours(int(n.max()), None, ", ".join(f"{c} {k}" for c, k in n.items()))


@metric
def n_valid(inp: Inputs, controller: str) -> Ours:
    """Valid (not excluded) uneven runs of ``controller``, with (valid, channels run)."""
    valid = len(_uneven(inp, controller))
    un = _experiment(inp, "uneven")
    total = int((_str(un["controller"]) == controller).sum())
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
    d = _col(r, "v_avg") * (_col(r, "duration") - _col(r, "t_start"))
    return pd.Series(d.to_numpy(), index=_col(r, "channel").to_numpy())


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
    pct = {c: _progress_pct(inp, c, "continual") for c in STUDY_CONTROLLERS}
    best = max(pct, key=lambda c: -np.inf if np.isnan(pct[c]) else pct[c])
    return Ours(
        pct[controller],
        best == controller,
        ", ".join(f"{c} {v:.3g}" for c, v in pct.items()),
    )


def _untrapped_mean(inp: Inputs, c: str) -> float:
    r = _uneven(inp, c)
    return float(r.loc[_str(_col(r, "progress")) == "continual", "v_avg"].mean())


@metric
def untrapped_velocity_gap(inp: Inputs, a: str, b: str) -> Ours:
    """Mean velocity of the continual runs: a − b (m/s)."""
    va, vb = _untrapped_mean(inp, a), _untrapped_mean(inp, b)
    return Ours(va - vb, None, f"continual runs: {a} {va:.3g}, {b} {vb:.3g} m/s")


@metric
def untrapped_best(inp: Inputs, controller: str) -> Ours:
    """Mean velocity of ``controller``'s continual runs; ok when it is the highest."""
    v = {c: _untrapped_mean(inp, c) for c in STUDY_CONTROLLERS}
    finite = {c: x for c, x in v.items() if np.isfinite(x)}
    best = max(finite, key=finite.get) if finite else None
    return Ours(
        v[controller],
        best == controller,
        ", ".join(f"{c} {x:.3g}" for c, x in v.items()),
    )


def _sd(inp: Inputs, c: str) -> float:
    return float(_col(_uneven(inp, c), "v_avg").std(ddof=1))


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
    m = {c: float(_col(_uneven(inp, c), "v_avg").max())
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
            pd.concat([_col(_uneven(inp, c), "v_avg") for c in controllers]).mean()
        )
    vb = _mean_v(inp, reference)
    return Ours(
        _pct(va, vb),
        None,
        f"mean v {'+'.join(controllers)} {va:.4g}, {reference} {vb:.4g} m/s",
    )


@metric
def uneven_extreme(inp: Inputs, controller: str, column: str, how: str) -> float:
    """``min`` or ``max`` of ``column`` over ``controller``'s valid uneven runs."""
    x = _col(_uneven(inp, controller), column).replace([np.inf, -np.inf], np.nan)
    return float(x.min() if how == "min" else x.max())


# --------------------------------------------------------------- the channels (§2.3.3)


@metric
def width_ratio(inp: Inputs, how: str) -> Ours:
    """Narrowest (``min``) or widest (``max``) channel width in robot widths, each
    measured by the rule the generator bounds it with: the W_max rule is the vertical
    gap y_upper − y_lower (§2.3.3), the W_min rule the config's
    ``uneven.width_min_rule`` (vertical gap by default, Euclidean clearance under
    ``wmin_euclidean``). Before issue 31 §7 the minimum was always the Euclidean
    clearance, a rule the default generator does not apply."""
    from shcsnake.channels import channel_width_profile, read_channel

    if how not in ("min", "max"):
        raise ValueError(f"how must be 'min' or 'max', got {how!r}")
    ch = inp.channel_table()
    uneven = inp.config["uneven"]
    lead = float(uneven["lead_in_length"])
    rule = uneven.get("width_min_rule", "vertical") if how == "min" else "vertical"
    col = "clearance" if rule == "euclidean" else "width"
    vals = []
    for c in sorted(ch["channel"].unique()):
        prof = channel_width_profile(read_channel(ch, int(c)))
        prof = prof[prof["x"] > lead]
        vals.append(prof[col].min() if how == "min" else prof[col].max())
    w = float(min(vals) if how == "min" else max(vals))
    what = {"clearance": "Euclidean clearance", "width": "vertical gap"}[col]
    word = "narrowest" if how == "min" else "widest"
    return Ours(
        w / _robot_width(inp), None, f"{word} {what} {w:.3g} m, {len(vals)} channels"
    )


@metric
def lateral_wander(inp: Inputs, how: str = "max") -> Ours:
    """Each channel's largest centre-line shift over one robot length (robot widths):
    their maximum over the channels (``max``, the text's "up to … 3.0") or minimum
    (``min``, its "1.6", §2.3.3 "1.6–3.0 robot widths … depending on the channel")."""
    if how not in ("min", "max"):
        raise ValueError(f"how must be 'min' or 'max', got {how!r}")
    from shcsnake.robot import Robot

    ch = inp.channel_table()
    sec = ch[ch["x"] > float(inp.config["uneven"]["lead_in_length"])]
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
        float(np.nanmax(w) if how == "max" else np.nanmin(w)),
        None,
        f"per-channel max {np.nanmin(w):.2f}–{np.nanmax(w):.2f} robot widths",
    )
