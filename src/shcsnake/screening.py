"""The screening study (issue 31 §3 and §8, SPEC §12): what moves Table 5's levels.

Morris' elementary effects (SALib) of the parameters the paper leaves open or states
loosely (``screening.parameters``: contact, friction, tactile and motor gains, the
channel generator, the start position) on the uneven experiment's Table 5 quantities.
A diagnostic, never a reading: its findings set no default (SPEC §12).

* :func:`design`: SALib's Morris design (:func:`SALib.sample.morris.sample`, r
  trajectories of k + 1 points on a p-level grid), seeded from the config's seed
  through :mod:`shcsnake.seeds` (namespace ``screening``, key (12, 0)), plus the base
  point (the config itself). Every parameter is screened on the unit interval: a
  level j of p maps to a value on a linear or logarithmic scale between its ``low``
  and ``high``, or to one of its ``values`` (a reading's levels, e.g.
  ``contact.force_factor``), so an elementary effect is the change of a quantity per
  whole range of the parameter.
* :func:`point_configs`: each point is a config, the base with the point's values of
  the screened keys and the screening's scale (``uneven.n_channels``: the first N
  channels of the primary draw; ``uneven.shards`` = 1, a point's runs being one job)
  as an overlay, given a results tree ``results/screening/points/<point>/`` by the
  readings' machinery (:func:`shcsnake.readings.tree_configs`): a stage whose key a
  point does not change is shared with the tree that makes it. The learned gait is
  the one exception: every point reuses the base tree's learned weights, even where a
  motor parameter moves (docs/screening.md: relearning would cost about 1.5 min a
  point), so the screening measures shc_learned_T with the base's gait.
* :func:`point_quantities` / :func:`collect`: per point and controller, the valid
  runs, mean velocity, mean COT, the three progress classes (Table 5) and what the
  ordering claims need (the SD and maximum of v, the mean v of continual runs), with
  the standard errors of the channel sample.
* :func:`morris_indices`: SALib's :func:`SALib.analyze.morris.analyze` of every
  quantity (mu, mu*, sigma and mu*'s bootstrap interval, seeded by key (12, 1)), with
  the channel sample's noise floor of an elementary effect beside it.
* :func:`robustness`: for each ordering claim of the paper (:data:`ORDERINGS`, taken
  from the scorecard's claims where they exist), the share of points where it holds.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from shcsnake import layout, seeds

__all__ = [
    "BASE_POINT",
    "LEVEL_QUANTITIES",
    "ORDERINGS",
    "POINT_COLUMNS",
    "QUANTITIES",
    "SCALE_KEYS",
    "Ordering",
    "Parameter",
    "ScreeningError",
    "collect",
    "config_reads",
    "design",
    "format_robustness",
    "format_summary",
    "level_quantities",
    "morris_indices",
    "parameters",
    "point_configs",
    "point_names",
    "point_overlays",
    "point_quantities",
    "robustness",
    "run_file",
    "run_plan",
]

#: The name of the base point: the config itself, at the screening's scale.
BASE_POINT = "base"
#: Where the points' results trees lie, under the results root.
POINTS_DIR = layout.SCREENING_POINTS
#: The keys every point sets besides the screened ones: the screening's scale.
SCALE_KEYS = ("uneven.n_channels", "uneven.shards")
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
#: Spawn-key ids of the screening namespace: the design, the bootstrap of mu*.
DESIGN_ID, BOOTSTRAP_ID = 0, 1


class ScreeningError(ValueError):
    """A screening section, design or table that cannot be used; the message names it."""


# ------------------------------------------------------------------ the parameters


def _get(cfg: Mapping[str, Any], key: str) -> Any:
    node: Any = cfg
    for part in key.split("."):
        if not isinstance(node, Mapping) or part not in node:
            raise ScreeningError(f"screening.parameters: unknown config key '{key}'")
        node = node[part]
    return node


def _set(tree: dict[str, Any], key: str, value: Any) -> None:
    parts = key.split(".")
    for part in parts[:-1]:
        tree = tree.setdefault(part, {})
    tree[parts[-1]] = value


@dataclass(frozen=True)
class Parameter:
    """One screened config key: a range (``low``, ``high``, ``scale``) or ``values``."""

    key: str
    low: float = math.nan
    high: float = math.nan
    scale: str = "lin"
    values: tuple[Any, ...] = ()

    @classmethod
    def from_spec(cls, spec: Mapping[str, Any], cfg: Mapping[str, Any]) -> Parameter:
        """A parameter of ``screening.parameters``, checked against ``cfg``."""
        key = str(spec["key"])
        default = _get(cfg, key)
        if "values" in spec:
            values = tuple(spec["values"])
            if len(set(map(repr, values))) != len(values):
                raise ScreeningError(f"screening.parameters: {key} repeats a value")
            return cls(key, values=values)
        low, high, scale = float(spec["low"]), float(spec["high"]), str(spec["scale"])
        if isinstance(default, bool) or not isinstance(default, int | float):
            raise ScreeningError(
                f"screening.parameters: {key} is not a number ({default!r}): give "
                "it values instead of a range"
            )
        if not high > low:
            raise ScreeningError(
                f"screening.parameters: {key} needs low < high, got {low}, {high}"
            )
        if scale == "log" and not low > 0:
            raise ScreeningError(
                f"screening.parameters: {key} on a log scale needs low > 0, got {low}"
            )
        return cls(key, low, high, scale)

    def value(self, level: int, levels: int) -> Any:
        """The value at grid level ``level`` of ``levels`` (0 ... levels - 1).

        >>> Parameter("a.b", 1.0, 100.0, "log").value(1, 3)
        10.000000000000002
        >>> [Parameter("a.c", values=("x", 0.5)).value(j, 4) for j in range(4)]
        ['x', 'x', 0.5, 0.5]
        """
        if not 0 <= level < levels:
            raise ScreeningError(f"level {level} outside 0 ... {levels - 1}")
        if self.values:  # the levels split evenly among the values
            return self.values[level * len(self.values) // levels]
        if level == 0:
            return self.low
        if level == levels - 1:
            return self.high
        f = level / (levels - 1)
        if self.scale == "log":
            a, b = math.log(self.low), math.log(self.high)
            return math.exp(a + f * (b - a))
        return self.low + f * (self.high - self.low)

    def describe(self) -> str:
        """The range in words (docs, summary)."""
        if self.values:
            return "{" + ", ".join(str(v) for v in self.values) + "}"
        return f"{self.low:.4g} – {self.high:.4g} ({self.scale})"


def parameters(cfg: Mapping[str, Any]) -> list[Parameter]:
    """The screened parameters of ``cfg["screening"]``, in design order."""
    section = _section(cfg)
    params = [Parameter.from_spec(s, cfg) for s in section["parameters"]]
    keys = [p.key for p in params]
    if len(set(keys)) != len(keys):
        raise ScreeningError(f"screening.parameters: a key is given twice ({keys})")
    clash = [k for k in keys if k in SCALE_KEYS]
    if clash:
        raise ScreeningError(
            f"screening.parameters: {clash[0]} is the screening's scale, not a "
            "parameter (screening.n_channels sets it)"
        )
    return params


def config_reads(cfg: Mapping[str, Any]) -> tuple[str, ...]:
    """The config fields the design and the report read (their rerun param,
    :func:`shcsnake.stages.fields_key`): the seed, the screening section, the base's
    values of the screened keys and the uneven controllers and duration they name."""
    section = cfg.get("screening") or {}
    keys = [str(p["key"]) for p in section.get("parameters", [])]
    return ("seed", "screening", "uneven.controllers", "uneven.duration", *keys)


def _section(cfg: Mapping[str, Any]) -> Mapping[str, Any]:
    section = cfg.get("screening")
    if not section:
        raise ScreeningError("the config has no screening section")
    return section


def problem(params: Sequence[Parameter]) -> dict[str, Any]:
    """SALib's problem: every parameter on the unit interval (its grid levels)."""
    return {
        "num_vars": len(params),
        "names": [p.key for p in params],
        "bounds": [[0.0, 1.0]] * len(params),
    }


# ---------------------------------------------------------------------- the design


def _levels(cfg: Mapping[str, Any], params: Sequence[Parameter]) -> np.ndarray:
    """SALib's Morris design as grid levels: (r (k + 1), k) integers in 0 ... p - 1."""
    from SALib.sample.morris import sample

    section = _section(cfg)
    p = int(section["levels"])
    rng = seeds.rng(int(cfg["seed"]), "screening", DESIGN_ID)
    x = sample(problem(params), int(section["trajectories"]), num_levels=p, seed=rng)
    # the design's values are exact multiples of 1/(p - 1); keep them as integers
    level = np.rint(x * (p - 1))
    if np.abs(x * (p - 1) - level).max() > 1e-9:
        raise ScreeningError("SALib's design is off its grid (unexpected)")
    return level.astype(np.int64)


def point_names(cfg: Mapping[str, Any]) -> list[str]:
    """The points of the design: the base, then ``p000`` ... in SALib's order."""
    section = _section(cfg)
    n = int(section["trajectories"]) * (len(section["parameters"]) + 1)
    width = max(3, len(str(n - 1)))
    return [BASE_POINT] + [f"p{i:0{width}d}" for i in range(n)]


def design(cfg: Mapping[str, Any]) -> pd.DataFrame:
    """The points: one row each, the base first, then SALib's trajectories.

    Columns ``point``, ``trajectory``, ``step`` (-1 for the base), ``changed`` (the key
    a trajectory's step moved; empty at its first point and the base), then for every
    parameter its value (column named by the key) and its grid level (``level:KEY``,
    -1 for the base, whose values are the config's own).
    """
    params = parameters(cfg)
    levels = _levels(cfg, params)
    p = int(_section(cfg)["levels"])
    k = len(params)
    names = point_names(cfg)
    rows = [
        {
            "point": BASE_POINT,
            "trajectory": -1,
            "step": -1,
            "changed": "",
            **{q.key: _get(cfg, q.key) for q in params},
            **{f"level:{q.key}": -1 for q in params},
        }
    ]
    for i, row in enumerate(levels):
        step = i % (k + 1)
        changed = ""
        if step:
            moved = np.flatnonzero(row != levels[i - 1])
            if len(moved) != 1:
                raise ScreeningError("a step of SALib's design moves more than one key")
            changed = params[int(moved[0])].key
        rows.append(
            {
                "point": names[i + 1],
                "trajectory": i // (k + 1),
                "step": step,
                "changed": changed,
                **{q.key: q.value(int(j), p) for q, j in zip(params, row, strict=True)},
                **{f"level:{q.key}": int(j) for q, j in zip(params, row, strict=True)},
            }
        )
    return pd.DataFrame(rows)


def point_overlays(
    cfg: Mapping[str, Any], table: pd.DataFrame | None = None
) -> dict[str, dict[str, Any]]:
    """Each point's overlay of the config: its screened keys and the screening's scale."""
    params = parameters(cfg)
    table = design(cfg) if table is None else table
    n = int(_section(cfg)["n_channels"])
    out = {}
    for row in table.to_dict("records"):
        overlay: dict[str, Any] = {}
        for q in params:
            _set(overlay, q.key, _plain(row[q.key]))
        _set(overlay, "uneven.n_channels", n)
        _set(overlay, "uneven.shards", 1)
        out[str(row["point"])] = overlay
    return out


def _plain(v: Any) -> Any:
    """A design cell as a plain Python value (a config holds no numpy scalars)."""
    if isinstance(v, np.generic):
        return v.item()
    return v


def point_configs(
    cfg: Mapping[str, Any], root: str = "results"
) -> dict[str, dict[str, Any]]:
    """The config of every point, validated (its contact and channel generator too),
    with its results tree.

    The readings' machinery (:func:`shcsnake.readings.tree_configs`) gives each point
    the tree ``<root>/screening/points/<point>`` and sends every stage whose key it
    does not change to the tree that makes it. The learning always comes from the
    base's tree ``root``: the points reuse the base's learned gait (module docstring).
    """
    from shcsnake.channels import channel_params
    from shcsnake.config import ConfigError, validate_config
    from shcsnake.contact import pack
    from shcsnake.readings import tree_configs

    base = copy.deepcopy(dict(cfg))
    base.pop("tree", None)
    out = tree_configs(base, point_overlays(cfg), root, subdir=POINTS_DIR)
    for name, point in out.items():
        point["tree"]["from"]["learning"] = root
        try:  # a config that validates, with walls and channels that can be built
            validate_config(point)
            pack(point["contact"])
            channel_params(point["uneven"])
        except (ConfigError, ValueError) as exc:
            raise ScreeningError(f"screening point {name}: {exc}") from None
    return out


def run_plan(
    points: Mapping[str, Mapping[str, Any]], controllers: Sequence[str]
) -> dict[str, list[str]]:
    """The controllers each point runs itself: those whose uneven stage key no earlier
    tree has (:func:`shcsnake.readings.tree_source`). A step that moves only the
    serpenoid's tactile gain reruns serpenoid (+T) alone; the others' runs are the
    previous point's. Points that run nothing are left out."""
    from shcsnake.readings import tree_source

    out = {}
    for name, cfg in points.items():
        own = cfg["tree"]["results"]
        mine = [c for c in controllers if tree_source(dict(cfg), "uneven", c) == own]
        if mine:
            out[name] = mine
    return out


def run_file(
    points: Mapping[str, Mapping[str, Any]], name: str, controller: str
) -> str:
    """The file holding point ``name``'s uneven runs of ``controller``: the screening
    runs file (:data:`shcsnake.layout.SCREENING_RUNS`) of the point tree that makes
    them, or the run table of another tree (the default's) that does."""
    from shcsnake.readings import tree_path, tree_source

    cfg = dict(points[name])
    tree = tree_source(cfg, "uneven", controller)
    if tree in {p["tree"]["results"] for p in points.values()}:
        return f"{tree}/{layout.SCREENING_RUNS}"
    return tree_path(cfg, layout.runs("uneven", controller))


# --------------------------------------------------------------- the quantities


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


def _wide(points: pd.DataFrame) -> pd.DataFrame:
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
    section = _section(cfg)
    p = int(section["levels"])
    grid = table[table["point"] != BASE_POINT]
    x = grid[[f"level:{q.key}" for q in params]].to_numpy(dtype=float) / (p - 1)
    wide = _wide(points)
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


# ------------------------------------------------------------- the ordering claims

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


# ------------------------------------------------------------------- the reports


def _num(x: float, digits: int = 3) -> str:
    return "–" if not math.isfinite(x) else f"{x:.{digits}g}"


def _pct(x: float) -> str:
    return "–" if not math.isfinite(x) else f"{100.0 * x:.0f} %"


def format_robustness(rob: pd.DataFrame, cfg: Mapping[str, Any]) -> str:
    """``robustness.md``: the table of :func:`robustness`, with what it measures."""
    section = _section(cfg)
    n = int(rob["points"].iloc[0]) if len(rob) else 0
    lines = [
        "# How robust are the paper's ordering claims? (issue 31 §8)",
        "",
        f"The share of the screening's {n} design points (r = "
        f"{section['trajectories']} Morris trajectories over "
        f"{len(section['parameters'])} parameters, {section['n_channels']} channels "
        "each; docs/screening.md) at which each ordering claim of the paper about the "
        "uneven channels holds, compared on the points' means and shares (no "
        "significance test: a point has few channels). *at base*: the claim at the "
        "config itself, at the screening's scale. Generated by `shcsnake screening "
        "report`; do not edit by hand.",
        "",
        "| claim | source | holds | share | at base |",
        "|---|---|---|---|---|",
    ]
    for r in rob.itertuples(index=False):
        lines.append(
            f"| {r.statement} | {r.source} | {r.holds} of {r.evaluable} | "
            f"{_pct(r.share)} | {r.holds_at_base or '–'} |"
        )
    return "\n".join(lines) + "\n"


def format_summary(
    cfg: Mapping[str, Any],
    points: pd.DataFrame,
    morris: pd.DataFrame,
    rob: pd.DataFrame,
    top: int = 5,
) -> str:
    """``summary.md``: the design, the levels at the base and their range over the
    points, the top parameters for the velocity and COT levels (and per controller),
    and the ordering claims' robustness in brief."""
    section = _section(cfg)
    params = parameters(cfg)
    k, r, p = len(params), int(section["trajectories"]), int(section["levels"])
    lv = level_quantities(points).set_index("point")
    grid = lv.drop(index=BASE_POINT, errors="ignore")
    lines = [
        "# Screening: what moves Table 5's levels (issue 31 §3)",
        "",
        f"Morris elementary effects (SALib): k = {k} parameters, r = {r} trajectories, "
        f"p = {p} levels (a step moves a parameter {p / (2 * (p - 1)):.3g} of its "
        f"range): {r * (k + 1)} points and the base, each the uneven experiment's "
        f"first {section['n_channels']} channels for each of the "
        f"{len(cfg['uneven']['controllers'])} controllers, "
        f"{cfg['uneven']['duration']:g} s runs. An elementary effect is the change "
        "of a quantity per whole range of the parameter; mu* is the mean of their "
        "absolute values, sigma their spread (interactions, non-linearity), "
        f"mu_star_conf the half-width of mu*'s {100 * float(section['conf_level']):g} "
        "% bootstrap interval. The learned gait is the base's at every point "
        "(docs/screening.md). A diagnostic: nothing here sets a default (SPEC §12). "
        "Generated by `shcsnake screening report`; do not edit by hand.",
        "",
        "## The levels",
        "",
        "`v_ratio` (`cot_ratio`): our mean velocity (COT) over the midpoint of the "
        "paper's Table 5 interval, averaged over the five controllers (1 = the "
        "paper's level).",
        "",
        "| level | base | min over the points | max over the points |",
        "|---|---|---|---|",
    ]
    for q in LEVEL_QUANTITIES:
        base = lv[q].get(BASE_POINT, math.nan)
        lines.append(
            f"| `{q}` | {_num(base)} ± {_num(lv[f'{q}_se'].get(BASE_POINT, math.nan), 2)}"
            f" | {_num(grid[q].min())} | {_num(grid[q].max())} |"
        )
    for q, title in (("v_ratio", "velocity"), ("cot_ratio", "COT")):
        lines += ["", f"## Top parameters for the {title} level (`level.{q}`)", ""]
        lines += _top_table(morris, f"level.{q}", top, params)
    lines += [
        "",
        "## Top parameter per controller and quantity",
        "",
        "| quantity | "
        + " | ".join(str(c) for c in cfg["uneven"]["controllers"])
        + " |",
        "|---|" + "---|" * len(cfg["uneven"]["controllers"]),
    ]
    for q in QUANTITIES:
        cells = []
        for c in cfg["uneven"]["controllers"]:
            m = morris[morris["quantity"] == f"{c}.{q}"].dropna(subset=["mu_star"])
            if m.empty or not (m["mu_star"] > 0).any():
                cells.append("–" if m.empty else "no effect")
                continue
            best = m.loc[m["mu_star"].idxmax()]
            cells.append(
                f"`{best['parameter']}` {_num(best['mu_star'])} "
                f"(± {_num(best['mu_star_conf'], 2)})"
            )
        lines.append(f"| `{q}` | " + " | ".join(cells) + " |")
    lines += [
        "",
        "## Ordering claims (robustness.md)",
        "",
        "| claim | holds at |",
        "|---|---|",
    ]
    for o in rob.itertuples(index=False):
        lines.append(f"| {o.statement} | {_pct(o.share)} of {o.evaluable} points |")
    return "\n".join(lines) + "\n"


def _top_table(
    morris: pd.DataFrame, quantity: str, top: int, params: Sequence[Parameter]
) -> list[str]:
    m = morris[morris["quantity"] == quantity]
    if m.empty or m["mu_star"].isna().all():
        reason = m["reason"].iloc[0] if len(m) else "no such quantity"
        return [f"No indices: {reason}."]
    ranges = {q.key: q.describe() for q in params}
    noise = float(m["noise_ee"].iloc[0])
    m = m.sort_values("mu_star", ascending=False, kind="mergesort").head(top)
    lines = [
        f"Channel-sample noise floor of an elementary effect: {_num(noise)}.",
        "",
        "| parameter | range | mu* | ± conf | mu | sigma |",
        "|---|---|---|---|---|---|",
    ]
    for r in m.itertuples(index=False):
        lines.append(
            f"| `{r.parameter}` | {ranges.get(r.parameter, '')} | {_num(r.mu_star)} | "
            f"{_num(r.mu_star_conf, 2)} | {_num(r.mu)} | {_num(r.sigma)} |"
        )
    return lines
