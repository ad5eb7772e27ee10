"""Convergence of the uneven-channel results in the contact time step (issue 20 §2).

    python tools/stiction_convergence.py [--channels 12] [--substeps 1 4 16 64]
        [--fine-from 64 --fine-channels 6] [--weights results/learning/weights.json]
        [--workers 2] [--out-dir docs/img]

Runs a fixed subset of the study's uneven channels (channels 0 … N−1 of the config's
seed: the first N of the study's draw, since a channel depends only on its index and
the seed) with every study controller, at each number of contact sub-steps
(``contact.substeps``), under both stiction updates (``contact.stiction``: the
explicit step of Eq. (23) and the implicit one, :mod:`shcsnake.contact`), through the
pipeline's own runs (:func:`shcsnake.experiments.run_environment`, the run's seed as
in the study). Sub-step counts from ``--fine-from`` on run on the first
``--fine-channels`` channels only (their cost grows with the sub-steps).

Writes to ``--out-dir``: ``stiction_convergence_runs.csv`` (one row per run),
``stiction_convergence.csv`` (per stiction update, sub-steps, controller and channel
subset: the progress categories' counts and the mean of v_avg over the valid runs)
and ``stiction_convergence.png`` (categories and mean velocity against sub-steps, per
controller). ``--table`` prints the summary as a Markdown table. The learned
controller needs ``--weights`` (the learned weights file); without a readable one it
is left out, with a warning.
"""

from __future__ import annotations

import argparse
import sys
import time
from multiprocessing import Pool
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from shcsnake import CONTROLLER_LABELS, study_controllers
from shcsnake.config import load_config

MODES = ("explicit", "implicit")
CATEGORIES = ("continual", "intermittent", "ceased")

_WORKER: dict[str, Any] = {}


def _init(cfg: dict[str, Any], n_channels: int, weights: dict[str, Any]) -> None:
    from shcsnake.channels import generate_uneven_channels

    _WORKER["cfg"] = cfg
    _WORKER["weights"] = weights
    _WORKER["channels"] = generate_uneven_channels(
        n_channels, int(cfg["seed"]), cfg["uneven"]
    )


def _one(task: tuple[str, int, str, int]) -> dict[str, Any]:
    """One uneven run: (stiction, sub-steps, controller, channel) → its row."""
    import copy

    from shcsnake.experiments import run_environment, uneven_environment

    mode, sub, controller, channel = task
    cfg = copy.deepcopy(_WORKER["cfg"])
    cfg["contact"]["substeps"] = sub
    cfg["contact"]["stiction"] = mode
    env = uneven_environment(cfg, _WORKER["channels"], channel)
    t0 = time.perf_counter()
    run = run_environment(
        cfg, controller, env, float(cfg["uneven"]["duration"]),
        weights=_WORKER["weights"].get(controller), record=False,
    )  # fmt: skip
    s = run.summary
    return {
        "stiction": mode,
        "substeps": sub,
        "controller": controller,
        "channel": channel,
        "status": run.status,
        "progress": s.get("progress") if run.status == "ok" else None,
        "v_avg": s["v_avg"],
        "contact_fraction": s["contact_fraction"],
        "wall_s": time.perf_counter() - t0,
    }


def summarise(runs: pd.DataFrame, subsets: list[int]) -> pd.DataFrame:
    """Per stiction update, sub-steps, controller and channel subset (the first k
    channels, for each k of ``subsets`` all its runs cover): category counts and the
    mean v_avg over the runs with a category (the valid ones)."""
    rows = []
    for k in subsets:
        sub = runs[runs["channel"] < k]
        for (mode, n_sub, ctrl), g in sub.groupby(
            ["stiction", "substeps", "controller"], sort=False
        ):
            if g["channel"].nunique() < k:
                continue
            valid = g[g["progress"].isin(CATEGORIES)]
            row = {"stiction": mode, "substeps": n_sub, "controller": ctrl,
                   "channels": k, "valid": len(valid),
                   "diverged": int((g["status"] == "diverged").sum())}  # fmt: skip
            for c in CATEGORIES:
                row[c] = int((valid["progress"] == c).sum())
            row["v_mean"] = float(valid["v_avg"].mean()) if len(valid) else np.nan
            row["contact_fraction"] = float(valid["contact_fraction"].mean())
            row["wall_s_per_run"] = float(g["wall_s"].mean())
            rows.append(row)
    out = pd.DataFrame(rows)
    return out.sort_values(["channels", "controller", "stiction", "substeps"],
                           ignore_index=True)  # fmt: skip


def markdown(summary: pd.DataFrame) -> str:
    """The summary as one Markdown table per channel subset: a row per controller, a
    column per stiction update and sub-steps, cells "continual / intermittent /
    ceased; mean v_avg (cm/s)"."""
    out = []
    for k, g in summary.groupby("channels"):
        cols = sorted({(m, int(n)) for m, n in zip(g["stiction"], g["substeps"],
                                                   strict=True)},
                      key=lambda c: (MODES.index(c[0]), c[1]))  # fmt: skip
        head = " | ".join(f"{m} ×{n}" for m, n in cols)
        lines = [f"Channels 0–{k - 1} ({k} per controller):", "",
                 f"| controller | {head} |", "|---" * (len(cols) + 1) + "|"]  # fmt: skip
        for ctrl, gc in g.groupby("controller", sort=False):
            cells = []
            for m, n in cols:
                r = gc[(gc["stiction"] == m) & (gc["substeps"] == n)]
                if r.empty:
                    cells.append("")
                    continue
                r = r.iloc[0]
                cells.append(f"{r['continual']} / {r['intermittent']} / {r['ceased']};"
                             f" {100 * r['v_mean']:.2f}")  # fmt: skip
            label = CONTROLLER_LABELS.get(ctrl, ctrl)
            lines.append(f"| {label} | " + " | ".join(cells) + " |")
        out.append("\n".join(lines))
    return "\n\n".join(out)


def plot(summary: pd.DataFrame, controllers: list[str], path: Path) -> None:
    """Categories (top) and mean velocity (bottom) against sub-steps per controller:
    solid explicit, dashed implicit; thick the full subset, thin the fine one."""
    from matplotlib.figure import Figure

    from shcsnake.figures._style import save_figure

    n = len(controllers)
    fig = Figure(figsize=(2.6 * n, 5.4), layout="constrained")
    axes = fig.subplots(2, n, sharex=True, squeeze=False)
    colors = {"continual": "tab:green", "intermittent": "tab:orange",
              "ceased": "tab:red"}  # fmt: skip
    styles = {"explicit": "-", "implicit": "--"}
    subsets = sorted(summary["channels"].unique())
    for j, ctrl in enumerate(controllers):
        top, bottom = axes[0, j], axes[1, j]
        for k in subsets:
            lw = 1.8 if k == max(subsets) else 0.8
            for mode in MODES:
                g = summary[(summary["controller"] == ctrl) & (summary["channels"] == k)
                            & (summary["stiction"] == mode)].sort_values("substeps")  # fmt: skip
                if g.empty:
                    continue
                x = g["substeps"].to_numpy()
                for c in CATEGORIES:
                    top.plot(x, g[c] / g["valid"], styles[mode], color=colors[c], lw=lw, marker="o",
                             ms=3)  # fmt: skip
                bottom.plot(x, g["v_mean"] * 100, styles[mode], color="k", lw=lw,
                            marker="o", ms=3)  # fmt: skip
        top.set_title(CONTROLLER_LABELS.get(ctrl, ctrl), fontsize=9)
        top.set_ylim(-0.05, 1.05)
        bottom.set_xscale("log", base=2)
        subs = summary["substeps"]
        bottom.set_xlim(subs.min() / 1.5, subs.max() * 1.5)
    fig.supxlabel("contact sub-steps per 1 ms step", fontsize=9)
    axes[0, 0].set_ylabel("share of valid runs")
    axes[1, 0].set_ylabel("mean v_avg (cm/s)")
    from matplotlib.lines import Line2D

    keys = [Line2D([], [], color=colors[c], label=c) for c in CATEGORIES]
    keys += [Line2D([], [], color="k", ls=styles[m], label=f"{m} stiction")
             for m in MODES]  # fmt: skip
    keys += [Line2D([], [], color="k", lw=1.8 if k == max(subsets) else 0.8,
                    label=f"channels 0-{k - 1}") for k in subsets]  # fmt: skip
    fig.legend(handles=keys, loc="outside right upper", fontsize=7)
    save_figure(fig, path)
    path.with_suffix(".pdf").unlink(missing_ok=True)  # the docs take the PNG


def _weights(cfg: dict[str, Any], controllers: list[str], path: str | None):
    from shcsnake.experiments import learned_weights

    out, keep = {}, []
    for c in controllers:
        if path is None and cfg["controllers"][c].get("weights") == "learned":
            print(f"warning: {c} left out (no --weights)", file=sys.stderr)
            continue
        try:
            out[c] = learned_weights(cfg, c, path)
        except (OSError, ValueError) as exc:
            print(f"warning: {c} left out ({exc})", file=sys.stderr)
            continue
        keep.append(c)
    return out, keep


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(
        description=__doc__.splitlines()[0],
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog="\n".join(__doc__.splitlines()[2:]),
    )
    p.add_argument("--config", help="config overlay (default: the paper config)")
    p.add_argument("--channels", type=int, default=12, help="channels 0 … N−1")
    p.add_argument("--substeps", type=int, nargs="+", default=[1, 4, 16, 64])
    p.add_argument("--fine-from", type=int, default=64,
                   help="sub-step counts >= this run on --fine-channels only")  # fmt: skip
    p.add_argument("--fine-channels", type=int, default=6)
    p.add_argument("--modes", nargs="+", choices=MODES, default=list(MODES))
    p.add_argument("--controllers", nargs="+", help="default: the study's")
    p.add_argument("--duration", type=float,
                   help="s (default: uneven.duration of the config)")  # fmt: skip
    p.add_argument("--weights", help="learned weights file for the learned controllers")
    p.add_argument("--workers", type=int, default=2, choices=(1, 2))
    p.add_argument("--out-dir", default="docs/img")
    p.add_argument("--table", action="store_true", help="print the summary (Markdown)")
    p.add_argument("--resume", action="store_true",
                   help="keep the runs already in the runs CSV, run the others")  # fmt: skip
    p.add_argument("--summarise-only", action="store_true",
                   help="only summarise and plot the runs CSV")  # fmt: skip
    args = p.parse_args(argv)
    cfg = load_config(args.config)
    if args.duration is not None:
        cfg["uneven"]["duration"] = float(args.duration)
    controllers = list(args.controllers or study_controllers(cfg))
    weights, controllers = _weights(cfg, controllers, args.weights)
    fine = min(args.fine_channels, args.channels)
    tasks = [
        (mode, sub, ctrl, ch)
        for sub in sorted(args.substeps)  # the cheap first: a cut-short run is usable
        for mode in args.modes
        for ctrl in controllers
        for ch in range(fine if sub >= args.fine_from else args.channels)
    ]
    out = Path(args.out_dir)
    out.mkdir(parents=True, exist_ok=True)
    runs_csv = out / "stiction_convergence_runs.csv"
    done = pd.DataFrame()
    if (args.resume or args.summarise_only) and runs_csv.exists():
        done = pd.read_csv(runs_csv)
        have = set(done[["stiction", "substeps", "controller", "channel"]]
                   .itertuples(index=False, name=None))  # fmt: skip
        tasks = [] if args.summarise_only else [t for t in tasks if t not in have]
    elif runs_csv.exists():
        runs_csv.unlink()
    t0 = time.perf_counter()
    if not args.summarise_only and tasks:
        init = (cfg, args.channels, weights)
        with runs_csv.open("a") as f:  # each run's row as it finishes
            header = f.tell() == 0

            def keep(row: dict[str, Any]) -> None:
                nonlocal header
                pd.DataFrame([row]).to_csv(f, header=header, index=False)
                f.flush()
                header = False

            if args.workers == 1:
                _init(*init)
                for t in tasks:
                    keep(_one(t))
            else:
                with Pool(args.workers, initializer=_init, initargs=init) as pool:
                    for row in pool.imap_unordered(_one, tasks):
                        keep(row)
    runs = pd.read_csv(runs_csv).sort_values(
        ["stiction", "substeps", "controller", "channel"], ignore_index=True
    )
    runs.to_csv(runs_csv, index=False)
    subsets = sorted({args.channels, fine})
    summary = summarise(runs, subsets)
    summary.to_csv(out / "stiction_convergence.csv", index=False, float_format="%.6g")
    plot(summary, controllers, out / "stiction_convergence.png")
    print(f"{len(runs)} runs ({len(tasks)} new, {time.perf_counter() - t0:.0f} s)"
          f" -> {out}")  # fmt: skip
    if args.table:
        print(markdown(summary))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
