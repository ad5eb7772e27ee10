"""``shcsnake figures``: draw one of the paper's figures from a results directory.

::

    shcsnake figures FIG --results DIR --out PATH.png [--config FILE] [--set KEY=VALUE]

FIG is one of ``fig04 … fig10, figS1, figS2, figS3, figR1, figE1``. The files each figure reads are
listed once, in :data:`FIGURE_INPUTS` (paths relative to DIR; the workflow's rules take
their inputs from the same table, and ``shcsnake figures --help`` prints it). The PNG is
written to PATH.png and the PDF beside it (same stem), both atomically and with
deterministic metadata (:func:`shcsnake.figures._style.save_figure`). A missing input is
a usage error (exit code 2) that names the file. One line of JSON (figure, png, pdf)
goes to stdout.

Without ``--config`` the packaged (paper) config is used; the workflow passes the
config of its run, ``results/config/HASH.yaml``.
"""

from __future__ import annotations

import argparse
import importlib
import itertools
import string
import textwrap
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

from shcsnake import VALID_UNEVEN_QUERY, layout
from shcsnake.cli import UsageError
from shcsnake.cli._common import (
    add_config_options,
    config_from_args,
    read_weights_file,
    to_json,
)

if TYPE_CHECKING:  # loaded where used: start-up
    import numpy as np
    import pandas as pd

__all__ = [
    "FIGURES",
    "FIGURE_INPUTS",
    "FIGURE_READS",
    "figure_inputs",
    "register",
    "run",
]

_RUNS = (layout.RUNS,)
_CHANNELS = (layout.CHANNELS,)
_WEIGHTS = (layout.WEIGHTS,)
_OPEN_WATER_SERIES = (layout.series("open_water", "{open_water}"),)

#: The files each figure reads, by role, relative to the results directory. A field
#: ``{open_water}``, ``{straight}`` or ``{uneven}`` stands for each controller of that
#: experiment in the config, ``{shard}`` for each shard of the uneven channels
#: (:func:`figure_inputs` expands them). figS2 and figS3 draw the reported BCa interval
#: when their ``bca`` file exists.
FIGURE_INPUTS: dict[str, dict[str, tuple[str, ...]]] = {
    "fig04": {"channels": _CHANNELS},
    "fig05": {"series": _OPEN_WATER_SERIES},
    "fig06": {"series": _OPEN_WATER_SERIES, "runs": _RUNS, "weights": _WEIGHTS},
    "fig07": {"weights": _WEIGHTS},
    "fig08": {"series": (layout.series("straight", "{straight}"),)},
    "fig09": {"runs": _RUNS},
    "fig10": {
        "runs": _RUNS,
        "channels": _CHANNELS,
        "series": (layout.shard("{uneven}", "{shard}", series=True),),
        "bca_v": (layout.stats_file("v_avg", "bca"),),
        "bca_cot": (layout.stats_file("cot", "bca"),),
    },
    "figS1": {"iterations": (layout.ITERATIONS,)},
    "figS2": {"runs": _RUNS, "bca": (layout.stats_file("cot", "bca"),)},
    "figS3": {"runs": _RUNS, "bca": (layout.stats_file("v_avg", "bca"),)},
    "figR1": {
        "table5": (layout.REPLICATE_TABLE5,),
        "spread": (layout.REPLICATE_SPREAD,),
    },
    "figE1": {"runs": _RUNS},
}
FIGURES = tuple(FIGURE_INPUTS)

#: The config fields each figure's code reads beyond its files (a section stands for
#: every field under it): the workflow's rerun param of the figure
#: (:func:`shcsnake.stages.fields_key`), so a figure reruns when its inputs' bytes or
#: these fields change, not for every edit of the model. tests/test_stages.py runs
#: each figure on a config that records what it reads and checks this table.
FIGURE_READS: dict[str, tuple[str, ...]] = {
    "fig04": (),
    "fig05": (
        "robot",
        "sim.gravity",
        "metrics.v_avg_divisor",
        "metrics.cot_distance",
        "metrics.window",
    ),
    "fig06": (
        "open_water.controllers",
        "controllers",
        "robot.half_length",
        "serpenoid.alpha_h",
        "shc.lambda",
    ),
    "fig07": ("controllers", "robot.half_length", "shc.lambda"),
    "fig08": ("robot", "straight.series_width"),
    "fig09": (),
    "fig10": ("robot",),
    "figS1": (),
    "figS2": ("seed", "stats.n_resamples", "stats.confidence"),
    "figS3": ("seed", "stats.n_resamples", "stats.confidence"),
    "figR1": (),
    "figE1": (),
}


def figure_inputs(figure: str, cfg: dict[str, Any]) -> dict[str, list[str]]:
    """The files ``figure`` reads under ``cfg``, by role, relative to the results dir."""
    values = {e: cfg[e]["controllers"] for e in ("open_water", "straight", "uneven")}
    values["shard"] = list(range(cfg["uneven"]["shards"]))
    out = {}
    for role, templates in FIGURE_INPUTS[figure].items():
        out[role] = []
        for t in templates:
            fields = [f for _, f, _, _ in string.Formatter().parse(t) if f]
            for combo in itertools.product(*(values[f] for f in fields)):
                out[role].append(t.format(**dict(zip(fields, combo, strict=True))))
    return out


def _inputs_table() -> str:
    lines = [
        "inputs per figure (relative to --results; {open_water}, {straight}, "
        "{uneven}: each controller of that experiment in the config; {shard}: "
        "0 ... uneven.shards - 1):"
    ]
    for fig, roles in FIGURE_INPUTS.items():
        paths = ", ".join(p for t in roles.values() for p in t)
        lines.append(f"  {fig}  {paths}")
    return "\n".join(lines)


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``figures`` parser to the ``shcsnake`` sub-commands."""
    p = subparsers.add_parser(
        "figures",
        help="draw one of Figures 4-10, S1-S3, R1 (Table 5 over channel draws) and E1 "
        "(energy accounts; PNG + PDF)",
        description=textwrap.fill(
            "Draw one figure of the paper from a results directory and write it as "
            "PNG and, beside it with the same stem, PDF (deterministic metadata), "
            "under the config given by --config (default: the paper's)."
        ),
        epilog=_inputs_table(),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument(
        "figure", metavar="FIG", choices=FIGURES, help=f"one of {', '.join(FIGURES)}"
    )
    p.add_argument(
        "--results",
        default="results",
        metavar="DIR",
        help="results directory (layout of docs/interfaces.md; default: results)",
    )
    p.add_argument("--out", required=True, metavar="PATH.png", help="output PNG")
    add_config_options(p)  # --config, --set, --seed
    p.set_defaults(func=run)


# --------------------------------------------------------------------------- inputs

Files = dict[str, list[Path]]  # the inputs of a figure by role (FIGURE_INPUTS)


def _need(path: Path) -> Path:
    if not path.is_file():
        raise UsageError(f"missing input: {path}")
    return path


def _parquet(path: Path) -> pd.DataFrame:
    import pandas as pd

    _need(path)
    try:
        return pd.read_parquet(path)
    except Exception as exc:  # pyarrow raises several types for a bad file
        msg = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise UsageError(f"cannot read {path} as parquet: {msg}") from None


def _csv(path: Path) -> pd.DataFrame:
    import pandas as pd

    _need(path)
    try:
        return pd.read_csv(path)
    except Exception as exc:
        msg = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise UsageError(f"cannot read {path} as CSV: {msg}") from None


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
    return read_weights_file(_need(path), "learning/weights.json")


def _weights(cfg: dict[str, Any], weights: Path, controllers: list[str]) -> dict:
    """Weight matrices w (5 × 18) of the SHC controllers among ``controllers``."""
    from shcsnake.control.shc import controller_lambda, weight_matrix

    out = {}
    learned = None
    for c in controllers:
        spec = cfg["controllers"].get(c, {})
        if spec.get("family") != "shc":
            continue
        lam = None
        if spec.get("weights") == "learned":
            learned = _learned_lambda(weights) if learned is None else learned
            lam = learned
        out[c] = weight_matrix(controller_lambda(cfg, spec, lam))
    return out


# --------------------------------------------------------------------------- figures


def _fig04(cfg, files):
    try:
        mod = importlib.import_module("shcsnake.figures.fig04")
    except ModuleNotFoundError as exc:
        if exc.name not in ("shcsnake.figures.fig04", "shcsnake.figures"):
            raise
        raise UsageError(
            "fig04 is not available: shcsnake.figures.fig04 is not installed"
        ) from None
    return mod.plot_fig04(_parquet(_one(files, "channels")))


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
        raise UsageError(f"{path}: cannot select uneven runs ({exc})") from None
    if df.empty:
        raise UsageError(f"{path} has no uneven runs with status ok")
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
    try:
        return plot_figE1(_parquet(path))
    except ValueError as exc:
        raise UsageError(f"{path}: {exc}") from None


_DRAW: dict[str, Callable[[dict[str, Any], Files], Any]] = {
    "fig04": _fig04,
    "fig05": _fig05,
    "fig06": _fig06,
    "fig07": _fig07,
    "fig08": _fig08,
    "fig09": _fig09,
    "fig10": _fig10,
    "figS1": _figS1,
    "figS2": _figS2,
    "figS3": _figS3,
    "figR1": _figR1,
    "figE1": _figE1,
}


def run(args: argparse.Namespace) -> int:
    """Run ``shcsnake figures``; return the exit code."""
    from shcsnake.figures._style import save_figure
    from shcsnake.io import check_output, output_set

    root = Path(args.results)
    if not root.is_dir():
        raise UsageError(f"--results: no such directory: {root}")
    out = Path(args.out)
    if out.suffix.lower() != ".png":
        raise UsageError(f"--out must name a .png file, got {out}")
    png, pdf = check_output(out), check_output(out.with_suffix(".pdf"))
    cfg = config_from_args(args)
    from shcsnake.readings import tree_path

    # a reading's tree takes the stages it shares from the tree that made them
    files = {
        role: [Path(tree_path(cfg, p, str(root))) for p in paths]
        for role, paths in figure_inputs(args.figure, cfg).items()
    }
    try:
        fig = _DRAW[args.figure](cfg, files)
    except KeyError as exc:  # a table without a column the figure draws
        raise UsageError(
            f"{args.figure}: an input table has no column {exc} "
            f"(inputs: {', '.join(str(p) for f in files.values() for p in f)})"
        ) from None
    except ValueError as exc:  # inputs the figure's checks refuse (require_columns)
        raise UsageError(f"{args.figure}: {exc}") from None
    with output_set(png, pdf) as temps:
        save_figure(fig, temps[0])
    print(to_json({"figure": args.figure, "png": str(png), "pdf": str(pdf)}))
    return 0
