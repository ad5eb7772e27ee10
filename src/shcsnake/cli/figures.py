"""``shcsnake figures``: draw one of the paper's figures from a results directory.

::

    shcsnake figures FIG --results DIR --out PATH.png [--config FILE] [--set KEY=VALUE]

FIG is one of ``fig04 … fig10, figS1, figS2, figS3``. The inputs are read from DIR with
the layout of docs/interfaces.md; the PNG is written to PATH.png and the PDF beside it
(same stem), both atomically and with deterministic metadata
(:func:`shcsnake.figures._style.save_figure`). A missing input is a usage error (exit
code 2) that names the file. One line of JSON (figure, png, pdf) goes to stdout.

Without ``--config`` the effective configuration of the run that produced the results,
``DIR/config.effective.yaml``, is used when it exists, else the packaged (paper) config.

Inputs per figure (relative to DIR):

======  ==================================================================================
fig04   channels/uneven.parquet
fig05   open_water/{c}_series.parquet for c in open_water.controllers
fig06   open_water/{c}_series.parquet, runs.parquet, learning/weights.json (learned SHC)
fig07   learning/weights.json
fig08   straight/{c}_series.parquet for c in straight.controllers
fig09   runs.parquet
fig10   runs.parquet, channels/uneven.parquet, uneven/{c}/shard*_series.parquet
        (or uneven/{c}_series.parquet), stats/v_avg/bca.csv, stats/cot/bca.csv
figS1   learning/iterations.parquet
figS2   runs.parquet (+ stats/cot/bca.csv, drawn when present)
figS3   runs.parquet (+ stats/v_avg/bca.csv, drawn when present)
======  ==================================================================================
"""

from __future__ import annotations

import argparse
import importlib
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from shcsnake.cli import UsageError
from shcsnake.cli._common import add_config_options, config_from_args, to_json

__all__ = ["FIGURES", "register", "run"]

FIGURES = (
    "fig04",
    "fig05",
    "fig06",
    "fig07",
    "fig08",
    "fig09",
    "fig10",
    "figS1",
    "figS2",
    "figS3",
)
UNEVEN_QUERY = "experiment == 'uneven' and status == 'ok'"
EFFECTIVE_CONFIG = "config.effective.yaml"


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``figures`` parser to the ``shcsnake`` sub-commands."""
    p = subparsers.add_parser(
        "figures",
        help="draw one of Figures 4-10, S1-S3 (PNG + PDF)",
        description="Draw one figure of the paper from a results directory and write "
        "it as PNG and, beside it with the same stem, PDF (deterministic metadata). "
        "Without --config, DIR/config.effective.yaml is used when it exists.",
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


def _need(path: Path) -> Path:
    if not path.is_file():
        raise UsageError(f"missing input: {path}")
    return path


def _parquet(path: Path) -> pd.DataFrame:
    _need(path)
    try:
        return pd.read_parquet(path)
    except Exception as exc:  # pyarrow raises several types for a bad file
        msg = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise UsageError(f"cannot read {path} as parquet: {msg}") from None


def _csv(path: Path) -> pd.DataFrame:
    _need(path)
    try:
        return pd.read_csv(path)
    except Exception as exc:
        msg = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise UsageError(f"cannot read {path} as CSV: {msg}") from None


def _optional_csv(path: Path) -> pd.DataFrame | None:
    return _csv(path) if path.is_file() else None


def _concat(frames: list[pd.DataFrame]) -> pd.DataFrame:
    frames = [f for f in frames if not f.empty]
    return pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()


def _series(root: Path, stage: str, controllers: list[str]) -> pd.DataFrame:
    return _concat(
        [_parquet(root / stage / f"{c}_series.parquet") for c in controllers]
    )


def _uneven_series(root: Path, controllers: list[str]) -> pd.DataFrame:
    frames = []
    for c in controllers:
        shards = sorted((root / "uneven" / c).glob("shard*_series.parquet"))
        if not shards:
            merged = root / "uneven" / f"{c}_series.parquet"
            if not merged.is_file():
                raise UsageError(
                    f"missing input: {root / 'uneven' / c / 'shard*_series.parquet'} "
                    f"(no shard series for {c}, nor {merged})"
                )
            shards = [merged]
        frames += [_parquet(p) for p in shards]
    return _concat(frames)


def _runs(root: Path) -> pd.DataFrame:
    return _parquet(root / "runs.parquet")


def _learned_lambda(root: Path) -> np.ndarray:
    from shcsnake.learn import load_weights

    path = _need(root / "learning" / "weights.json")
    try:
        return load_weights(path)
    except ValueError as exc:
        raise UsageError(str(exc)) from None


def _weights(cfg: dict[str, Any], root: Path, controllers: list[str]) -> dict:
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
            learned = _learned_lambda(root) if learned is None else learned
            lam = learned
        out[c] = weight_matrix(controller_lambda(cfg, spec, lam))
    return out


# --------------------------------------------------------------------------- figures


def _fig04(cfg, root):
    try:
        mod = importlib.import_module("shcsnake.figures.fig04")
    except ModuleNotFoundError as exc:
        if exc.name not in ("shcsnake.figures.fig04", "shcsnake.figures"):
            raise
        raise UsageError(
            "fig04 is not available: shcsnake.figures.fig04 is not installed"
        ) from None
    return mod.plot_fig04(_parquet(root / "channels" / "uneven.parquet"))


def _fig05(cfg, root):
    from shcsnake.figures.fig05 import plot_fig05
    from shcsnake.robot import Robot

    series = _series(root, "open_water", list(cfg["open_water"]["controllers"]))
    return plot_fig05(
        series,
        m_total=Robot.from_config(cfg).total_mass,
        gravity=cfg["sim"]["gravity"],
    )


def _fig06(cfg, root):
    from shcsnake.figures.fig06 import plot_fig06

    controllers = list(cfg["open_water"]["controllers"])
    series = _series(root, "open_water", controllers)
    runs = _runs(root)
    weights = _weights(cfg, root, controllers)
    return plot_fig06(
        series,
        runs,
        weights,
        alpha_h_deg=float(np.degrees(cfg["serpenoid"]["alpha_h"])),
        n_links=len(cfg["robot"]["half_length"]),
    )


def _fig07(cfg, root):
    from shcsnake.figures.fig07 import plot_fig07

    controllers = [
        c
        for c in ("shc_lu", "shc_anguilliform", "shc_learned")
        if c in cfg["controllers"]
    ]
    return plot_fig07(_weights(cfg, root, controllers))


def _fig08(cfg, root):
    from shcsnake.figures.fig08 import plot_fig08
    from shcsnake.robot import Robot

    controllers = list(cfg["straight"]["controllers"])
    series = _series(root, "straight", controllers)
    width = float(cfg["straight"]["series_width"])
    return plot_fig08(series, robot=Robot.from_config(cfg), width=width)


def _fig09(cfg, root):
    from shcsnake.figures.fig09 import plot_fig09

    return plot_fig09(_runs(root))


def _fig10(cfg, root):
    from shcsnake.figures.fig10 import plot_fig10
    from shcsnake.robot import Robot

    runs = _runs(root)
    channels = _parquet(root / "channels" / "uneven.parquet")
    series = _uneven_series(root, list(cfg["uneven"]["controllers"]))
    bca_v = _csv(root / "stats" / "v_avg" / "bca.csv")
    bca_cot = _csv(root / "stats" / "cot" / "bca.csv")
    return plot_fig10(
        runs, channels, series, bca_v, bca_cot, robot=Robot.from_config(cfg)
    )


def _figS1(cfg, root):
    from shcsnake.figures.figS1 import plot_figS1

    return plot_figS1(_parquet(root / "learning" / "iterations.parquet"))


def _convergence(cfg, root, value: str):
    from shcsnake.figures.figS2 import convergence_by_group

    runs = _runs(root)
    try:
        df = runs.query(UNEVEN_QUERY)
    except Exception as exc:
        raise UsageError(
            f"{root / 'runs.parquet'}: cannot select uneven runs ({exc})"
        ) from None
    if df.empty:
        raise UsageError(f"{root / 'runs.parquet'} has no uneven runs with status ok")
    st = cfg["stats"]
    conv = convergence_by_group(
        df,
        value,
        seed=int(cfg["seed"]),
        n_resamples=int(st["n_resamples"]),
        confidence=float(st["confidence"]),
    )
    return conv, _optional_csv(root / "stats" / value / "bca.csv")


def _figS2(cfg, root):
    from shcsnake.figures.figS2 import plot_figS2

    return plot_figS2(*_convergence(cfg, root, "cot"))


def _figS3(cfg, root):
    from shcsnake.figures.figS3 import plot_figS3

    return plot_figS3(*_convergence(cfg, root, "v_avg"))


_DRAW: dict[str, Callable[[dict[str, Any], Path], Any]] = {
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
}


def run(args: argparse.Namespace) -> int:
    """Run ``shcsnake figures``; return the exit code."""
    from shcsnake.figures._style import save_figure

    root = Path(args.results)
    if not root.is_dir():
        raise UsageError(f"--results: no such directory: {root}")
    out = Path(args.out)
    if out.suffix.lower() != ".png":
        raise UsageError(f"--out must name a .png file, got {out}")
    if args.config is None and (root / EFFECTIVE_CONFIG).is_file():
        args.config = str(root / EFFECTIVE_CONFIG)
    cfg = config_from_args(args)
    fig = _DRAW[args.figure](cfg, root)
    try:
        png, pdf = save_figure(fig, out)
    except OSError as exc:
        raise UsageError(f"--out {out}: cannot write ({exc.strerror or exc})") from None
    print(to_json({"figure": args.figure, "png": str(png), "pdf": str(pdf)}))
    return 0
