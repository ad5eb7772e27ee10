"""The figures: which files each reads, which config fields, how it is drawn, where the
report files it.

One :class:`FigureSpec` per figure in :data:`FIGURES`, read by the ``shcsnake figures``
command (:mod:`shcsnake.cli.figures`: its choices, its ``--help`` table of inputs, the
drawing) and by the workflow (``workflow/rules/common.smk``: each figure rule's inputs,
its rerun param and its report grouping), so the two cannot disagree.

Importing this module loads no NumPy, pandas or Matplotlib: each ``draw`` imports its
figure module when it runs.
"""

from __future__ import annotations

import itertools
import string
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from shcsnake import VALID_UNEVEN_QUERY, layout

if TYPE_CHECKING:  # loaded where used: the workflow and the CLI import this at start-up
    import numpy as np
    import pandas as pd
    from matplotlib.figure import Figure

__all__ = ["FIGURES", "FigureInputError", "FigureSpec", "Files", "figure_inputs"]

Files = dict[str, list[Path]]  # the inputs of a figure by role (FigureSpec.inputs)


class FigureInputError(ValueError):
    """An input a figure cannot draw from (missing, unreadable, without the rows it
    needs); the message names the file."""


@dataclass(frozen=True)
class FigureSpec:
    """One figure.

    Attributes
    ----------
    inputs : dict[str, tuple[str, ...]]
        The files it reads, by role, relative to the results directory. A field
        ``{open_water}``, ``{straight}`` or ``{uneven}`` stands for each controller of
        that experiment in the config, ``{shard}`` for each shard of the uneven
        channels (:func:`figure_inputs` expands them).
    reads : tuple[str, ...]
        The config fields its code reads beyond its files (a section stands for every
        field under it): the workflow's rerun param of the figure
        (:func:`shcsnake.stages.fields_key`), so a figure reruns when its inputs'
        bytes or these fields change, not for every edit of the model.
        tests/test_stages.py runs each ``draw`` on a config that records what it reads
        and checks these.
    draw : callable (cfg, files) -> Figure
        Reads ``files`` (the expanded ``inputs``) and returns the figure; an unusable
        input raises :class:`FigureInputError`, a table without a column it draws
        ``KeyError``, inputs the plot's checks refuse ``ValueError``.
    subcategory, label : str
        Its place and name in the Snakemake report.
    """

    inputs: dict[str, tuple[str, ...]]
    reads: tuple[str, ...]
    draw: Callable[[dict[str, Any], Files], Figure]
    subcategory: str
    label: str


def figure_inputs(figure: str, cfg: dict[str, Any]) -> dict[str, list[str]]:
    """The files ``figure`` reads under ``cfg``, by role, relative to the results dir."""
    values = {e: cfg[e]["controllers"] for e in ("open_water", "straight", "uneven")}
    values["shard"] = list(range(cfg["uneven"]["shards"]))
    out = {}
    for role, templates in FIGURES[figure].inputs.items():
        out[role] = []
        for t in templates:
            fields = [f for _, f, _, _ in string.Formatter().parse(t) if f]
            for combo in itertools.product(*(values[f] for f in fields)):
                out[role].append(t.format(**dict(zip(fields, combo, strict=True))))
    return out


# --------------------------------------------------------------------------- inputs


def _need(path: Path) -> Path:
    if not path.is_file():
        raise FigureInputError(f"missing input: {path}")
    return path


def _read(path: Path, kind: str) -> pd.DataFrame:
    import pandas as pd

    _need(path)
    try:
        return pd.read_parquet(path) if kind == "parquet" else pd.read_csv(path)
    except Exception as exc:  # pyarrow and pandas raise several types for a bad file
        msg = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise FigureInputError(f"cannot read {path} as {kind}: {msg}") from None


def _parquet(path: Path) -> pd.DataFrame:
    return _read(path, "parquet")


def _csv(path: Path) -> pd.DataFrame:
    return _read(path, "CSV")


def _optional_csv(path: Path) -> pd.DataFrame | None:
    return _csv(path) if path.is_file() else None


def _concat(paths: list[Path]) -> pd.DataFrame:
    import pandas as pd

    frames = [f for f in map(_parquet, paths) if not f.empty]
    return pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()


def _one(files: Files, role: str) -> Path:
    (path,) = files[role]
    return path


def _learned_lambda(path: Path) -> np.ndarray:
    from shcsnake.weights import WeightsError, read_weights

    try:
        return read_weights(_need(path))
    except (FileNotFoundError, WeightsError) as exc:
        raise FigureInputError(f"learning/weights.json: {exc}") from None


def _weights(cfg: dict[str, Any], weights: Path, controllers: list[str]) -> dict:
    """Weight matrices w (5 × 18) of the SHC controllers among ``controllers``."""
    from shcsnake.control.shc import controller_lambda, weight_matrix
    from shcsnake.study import is_learned

    out = {}
    learned = None
    for c in controllers:
        spec = cfg["controllers"].get(c, {})
        if spec.get("family") != "shc":
            continue
        lam = None
        if is_learned(spec):
            learned = _learned_lambda(weights) if learned is None else learned
            lam = learned
        out[c] = weight_matrix(controller_lambda(cfg, spec, lam))
    return out


# --------------------------------------------------------------------------- drawing


def _fig04(cfg, files):
    from shcsnake.figures.fig04 import plot_fig04

    return plot_fig04(_parquet(_one(files, "channels")))


def _fig05(cfg, files):
    from shcsnake.figures.fig05 import plot_fig05
    from shcsnake.metrics import Readings
    from shcsnake.robot import Robot

    return plot_fig05(
        _concat(files["series"]),
        m_total=Robot.from_config(cfg).total_mass,
        gravity=cfg["sim"]["gravity"],
        distance=Readings.from_config(cfg).cot_distance,
    )


def _fig06(cfg, files):
    import numpy as np

    from shcsnake.figures.fig06 import plot_fig06

    controllers = list(cfg["open_water"]["controllers"])
    series = _concat(files["series"])
    runs = _parquet(_one(files, "runs"))
    weights = _weights(cfg, _one(files, "weights"), controllers)
    return plot_fig06(
        series,
        runs,
        weights,
        alpha_h_deg=float(np.degrees(cfg["serpenoid"]["alpha_h"])),
        n_links=len(cfg["robot"]["half_length"]),
    )


def _fig07(cfg, files):
    from shcsnake.figures.fig07 import plot_fig07

    controllers = [
        c
        for c in ("shc_lu", "shc_anguilliform", "shc_learned")
        if c in cfg["controllers"]
    ]
    return plot_fig07(_weights(cfg, _one(files, "weights"), controllers))


def _fig08(cfg, files):
    from shcsnake.figures.fig08 import plot_fig08
    from shcsnake.robot import Robot

    width = float(cfg["straight"]["series_width"])
    return plot_fig08(
        _concat(files["series"]), robot=Robot.from_config(cfg), width=width
    )


def _fig09(cfg, files):
    from shcsnake.figures.fig09 import plot_fig09

    return plot_fig09(_parquet(_one(files, "runs")))


def _fig10(cfg, files):
    from shcsnake.figures.fig10 import plot_fig10
    from shcsnake.robot import Robot

    return plot_fig10(
        _parquet(_one(files, "runs")),
        _parquet(_one(files, "channels")),
        _concat(files["series"]),
        _csv(_one(files, "bca_v")),
        _csv(_one(files, "bca_cot")),
        robot=Robot.from_config(cfg),
    )


def _figS1(cfg, files):
    from shcsnake.figures.figS1 import plot_figS1

    return plot_figS1(_parquet(_one(files, "iterations")))


def _convergence(cfg, files, value: str):
    from shcsnake.figures.figS2 import convergence_by_group

    path = _one(files, "runs")
    runs = _parquet(path)
    try:
        df = runs.query(VALID_UNEVEN_QUERY)
    except Exception as exc:
        raise FigureInputError(f"{path}: cannot select uneven runs ({exc})") from None
    if df.empty:
        raise FigureInputError(f"{path} has no uneven runs with status ok")
    st = cfg["stats"]
    conv = convergence_by_group(
        df,
        value,
        seed=int(cfg["seed"]),
        n_resamples=int(st["n_resamples"]),
        confidence=float(st["confidence"]),
    )
    return conv, _optional_csv(_one(files, "bca"))


def _figS2(cfg, files):
    from shcsnake.figures.figS2 import plot_figS2

    return plot_figS2(*_convergence(cfg, files, "cot"))


def _figS3(cfg, files):
    from shcsnake.figures.figS3 import plot_figS3

    return plot_figS3(*_convergence(cfg, files, "v_avg"))


def _figR1(cfg, files):
    from shcsnake.figures.figR1 import plot_figR1

    return plot_figR1(_csv(_one(files, "table5")), _csv(_one(files, "spread")))


def _figE1(cfg, files):
    from shcsnake.figures.figE1 import plot_figE1

    path = _one(files, "runs")
    runs = _parquet(path)
    try:
        return plot_figE1(runs)
    except ValueError as exc:  # runs without the energy accounts
        raise FigureInputError(f"{path}: {exc}") from None


# --------------------------------------------------------------------------- the table

_RUNS = (layout.RUNS,)
_CHANNELS = (layout.CHANNELS,)
_WEIGHTS = (layout.WEIGHTS,)
_OPEN_WATER_SERIES = (layout.series("open_water", "{open_water}"),)


def _convergence_spec(metric: str, draw: Callable, label: str) -> FigureSpec:
    """Figs. S2 (COT) and S3 (v_avg): the uneven runs' bootstrap convergence, with the
    reported BCa interval when its file exists."""
    return FigureSpec(
        inputs={"runs": _RUNS, "bca": (layout.stats_file(metric, "bca"),)},
        reads=("seed", "stats.n_resamples", "stats.confidence"),
        draw=draw,
        subcategory="Supplementary",
        label=label,
    )


#: Every figure, in ``shcsnake figures --help`` order.
FIGURES: dict[str, FigureSpec] = {
    "fig04": FigureSpec(
        inputs={"channels": _CHANNELS},
        reads=(),
        draw=_fig04,
        subcategory="Uneven channels",
        label="Figure 4",
    ),
    "fig05": FigureSpec(
        inputs={"series": _OPEN_WATER_SERIES},
        reads=(
            "robot",
            "sim.gravity",
            "metrics.v_avg_divisor",
            "metrics.cot_distance",
            "metrics.window",
        ),
        draw=_fig05,
        subcategory="Open water",
        label="Figure 5",
    ),
    "fig06": FigureSpec(
        inputs={"series": _OPEN_WATER_SERIES, "runs": _RUNS, "weights": _WEIGHTS},
        reads=(
            "open_water.controllers",
            "controllers",
            "robot.half_length",
            "serpenoid.alpha_h",
            "shc.lambda",
        ),
        draw=_fig06,
        subcategory="Open water",
        label="Figure 6",
    ),
    "fig07": FigureSpec(
        inputs={"weights": _WEIGHTS},
        reads=("controllers", "robot.half_length", "shc.lambda"),
        draw=_fig07,
        subcategory="Open water",
        label="Figure 7",
    ),
    "fig08": FigureSpec(
        inputs={"series": (layout.series("straight", "{straight}"),)},
        reads=("robot", "straight.series_width"),
        draw=_fig08,
        subcategory="Straight channels",
        label="Figure 8",
    ),
    "fig09": FigureSpec(
        inputs={"runs": _RUNS},
        reads=(),
        draw=_fig09,
        subcategory="Straight channels",
        label="Figure 9",
    ),
    "fig10": FigureSpec(
        inputs={
            "runs": _RUNS,
            "channels": _CHANNELS,
            "series": (layout.shard("{uneven}", "{shard}", series=True),),
            "bca_v": (layout.stats_file("v_avg", "bca"),),
            "bca_cot": (layout.stats_file("cot", "bca"),),
        },
        reads=("robot",),
        draw=_fig10,
        subcategory="Uneven channels",
        label="Figure 10",
    ),
    "figS1": FigureSpec(
        inputs={"iterations": (layout.ITERATIONS,)},
        reads=(),
        draw=_figS1,
        subcategory="Supplementary",
        label="Figure S1",
    ),
    "figS2": _convergence_spec("cot", _figS2, "Figure S2"),
    "figS3": _convergence_spec("v_avg", _figS3, "Figure S3"),
    "figR1": FigureSpec(
        inputs={
            "table5": (layout.REPLICATE_TABLE5,),
            "spread": (layout.REPLICATE_SPREAD,),
        },
        reads=(),
        draw=_figR1,
        subcategory="Uneven channels",
        label="Figure R1",
    ),
    "figE1": FigureSpec(
        inputs={"runs": _RUNS},
        reads=(),
        draw=_figE1,
        subcategory="Energy accounts",
        label="Figure E1",
    ),
}
