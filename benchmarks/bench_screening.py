"""Benchmark of the screening study (``snakemake screening``, docs/screening.md): prints
figures, asserts nothing.

    python benchmarks/bench_screening.py [--sample 6] [--config FILE] [--learning]

Builds the config's Morris design and the points' run plan (which controllers each
point runs itself: shcsnake.screening.run_plan), then times, in this process after a
warm-up, the runs of about ``--sample`` points (every controller of each in its
first ``screening.n_channels`` channels, CPU seconds per controller), stratified by
the level of ``contact.dx_segment`` (the outline's spacing sets the contact's cost:
its points, 10x more at 1 mm), one channel generation, and the start-up of one
``shcsnake`` job (a fresh process running a 1-channel, 1 s point). The total is the
CPU the plan needs (each stratum's per-controller time x the runs it asks for, the
channel and start-up costs of its jobs, the learning of the base tree once) divided
by the 2 cores: the wall time on an idle 2-core machine. ``--learning`` also times one learning iteration (41 open-water
runs) and prints what relearning the gait at every point would cost.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pandas as pd
from _timing import verdict

from shcsnake import controllers, layout, study_controllers
from shcsnake.aggregate import aggregate_runs
from shcsnake.channels import generate_uneven_channels, write_channels
from shcsnake.config import load_config
from shcsnake.experiments import learned_weights, run_experiment
from shcsnake.metrics import apply_readings
from shcsnake.screening import (
    level_quantities,
    point_configs,
    point_quantities,
    run_plan,
)

#: The default descent's recorded iterations (docs/learning.md: 455).
LEARNING_ITERATIONS = 455
TARGET_MIN = 30.0


def _cpu(fn) -> tuple[float, object]:
    t = time.process_time()
    out = fn()
    return time.process_time() - t, out


def _weights(cfg: dict, controller: str) -> np.ndarray | None:
    """The learned λ: the base tree's (results/learning/weights.json) where it exists,
    else the LU λ (the same cost per run)."""
    from shcsnake.learn import _lu_lambda

    if cfg["controllers"][controller].get("weights") != "learned":
        return None
    path = Path(layout.WEIGHTS)
    if (Path("results") / path).is_file():
        return learned_weights(cfg, controller, str(Path("results") / path))
    return np.asarray(_lu_lambda(cfg), dtype=float)


def _startup_seconds(config: str | None, tmp: Path) -> float:
    """CPU seconds of one fresh ``shcsnake screening point`` job of 1 channel, 1 s."""
    ch = tmp / "one.parquet"
    cfg = load_config(config, ["uneven.n_channels=1", "uneven.shards=1"])
    write_channels(generate_uneven_channels(1, cfg["seed"], cfg["uneven"]), ch)
    cmd = [
        sys.executable, "-m", "shcsnake", "screening", "point",
        *(["--config", config] if config else []),
        "--set", "uneven.n_channels=1", "--set", "uneven.shards=1",
        "--set", "uneven.duration=1.0", "--controllers", "serpenoid",
        "--channels", str(ch), "--out", str(tmp / "one_runs.parquet"),
    ]  # fmt: skip
    best = float("inf")
    for _ in range(3):
        before = os.times()
        subprocess.run(cmd, check=True, capture_output=True)
        after = os.times()
        best = min(
            best,
            (after.children_user - before.children_user)
            + (after.children_system - before.children_system),
        )
    return best


def _learning_iteration_seconds(cfg: dict) -> float:
    """CPU seconds of one descent iteration (41 open-water runs of 10 s)."""
    from shcsnake import learn as L

    cost = L.SimulatorCost(cfg)
    lam0 = L._lu_lambda(cfg)
    cost(lam0)  # warm-up
    lc = cfg["learning"]
    sec, _ = _cpu(
        lambda: L.descend(
            cost, lam0, learning_rate=lc["learning_rate"], fd_step=lc["fd_step"],
            tolerance=0.0, max_iterations=1, map_fn=map,
        )
    )  # fmt: skip
    return sec


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sample", type=int, default=6, help="points timed")
    ap.add_argument("--config", default=None, help="config overlay (default: paper)")
    ap.add_argument("--learning", action="store_true", help="time the learning too")
    args = ap.parse_args()
    cfg = load_config(args.config)
    sc = cfg["screening"]
    t0 = time.perf_counter()
    points = point_configs(cfg)
    plan = run_plan(points, cfg["uneven"]["controllers"])
    parse = time.perf_counter() - t0
    study = list(study_controllers(cfg))
    n_channels = int(sc["n_channels"])
    own_channels = [
        p for p, c in points.items() if c["tree"]["from"].get("channels") is None
    ]
    k, r = len(sc["parameters"]), int(sc["trajectories"])
    print(
        f"design: k = {k} parameters, r = {r} trajectories, p = {sc['levels']} "
        f"levels -> {len(points)} points (base included), {n_channels} channels, "
        f"{cfg['uneven']['duration']:g} s runs; built in {parse:.2f} s"
    )
    runs_needed = {c: sum(c in v for v in plan.values()) for c in study}
    print(
        f"run plan: {len(plan)} point jobs, {len(own_channels)} channel jobs; "
        "controller runs sets " + ", ".join(f"{c} {n}" for c, n in runs_needed.items())
    )

    strata: dict[float, list[str]] = {}
    for name, pcfg in points.items():
        strata.setdefault(float(pcfg["contact"]["dx_segment"]), []).append(name)
    each = max(1, -(-args.sample // len(strata)))
    picks = {
        dx: [
            names[int(i)] for i in np.linspace(0, len(names) - 1, min(each, len(names)))
        ]
        for dx, names in sorted(strata.items())
    }
    timed: dict[float, dict[str, list[float]]] = {}
    quantities = []
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        first = points[next(iter(points))]
        gen, ch = _cpu(
            lambda: generate_uneven_channels(n_channels, first["seed"], first["uneven"])
        )
        # warm-up: load or compile the kernels of every controller
        for c in study:
            run_experiment(
                load_config(args.config, ["uneven.n_channels=1", "uneven.shards=1"]),
                "uneven", c, channels=ch, weights=_weights(cfg, c), progress=False,
            )  # fmt: skip
        for dx, names in picks.items():
            cell = timed.setdefault(dx, {c: [] for c in study})
            for name in names:
                pcfg = points[name]
                chn = generate_uneven_channels(n_channels, pcfg["seed"], pcfg["uneven"])
                line, tables = [], []
                for c in study:
                    sec, out = _cpu(
                        lambda c=c, pcfg=pcfg, chn=chn: run_experiment(
                            pcfg, "uneven", c, channels=chn, weights=_weights(pcfg, c),
                            progress=False,
                        )
                    )  # fmt: skip
                    cell[c].append(sec)
                    tables.append(out[0])
                    line.append(f"{c} {sec:5.2f}")
                rows = apply_readings(aggregate_runs(tables, controllers(cfg)), pcfg)
                quantities.append(point_quantities(name, rows, study))
                print(
                    f"  {name} (dx_segment {dx:.4g} m): " + ", ".join(line) + " s CPU"
                )
        startup = _startup_seconds(args.config, tmp)
    runs_cpu = 0.0
    for dx, names in strata.items():
        mean_dx = {c: float(np.mean(v)) for c, v in timed[dx].items()}
        for name in names:
            runs_cpu += sum(mean_dx[c] for c in plan.get(name, []))
        print(
            f"dx_segment {dx:.4g} m: {len(names)} points, "
            f"{sum(mean_dx.values()):.1f} s CPU a point (all controllers)"
        )
    per_controller = {c: [x for d in timed.values() for x in d[c]] for c in study}
    mean = {c: float(np.mean(v)) for c, v in per_controller.items()}
    per_point = runs_cpu / len(points)
    jobs = len(plan) + len(own_channels)
    overhead = jobs * startup + len(own_channels) * gen
    print(
        f"time per point (the plan's runs, {n_channels} channels): {per_point:.1f} s "
        f"CPU; a run {np.mean([x for v in mean.values() for x in [v]]) / n_channels:.3f}"
        " s CPU on average over the timed points"
    )
    print(
        f"job start-up {startup:.2f} s CPU x {jobs} jobs; channel generation "
        f"{gen:.2f} s CPU x {len(own_channels)}"
    )
    learn_it = _learning_iteration_seconds(cfg) if args.learning else None
    learning = (learn_it or 0.0) * LEARNING_ITERATIONS
    total = runs_cpu + overhead + learning
    print(
        f"total: runs {runs_cpu / 60:.1f} min + jobs {overhead / 60:.1f} min"
        + (f" + the base's learning {learning / 60:.1f} min" if learn_it else "")
        + f" = {total / 60:.1f} min CPU -> {total / 120:.1f} min on 2 cores "
        f"{verdict(total / 120, TARGET_MIN)}"
        + ("" if learn_it else " (without the base's learning: --learning)")
    )
    levels = level_quantities(pd.concat(quantities, ignore_index=True))
    p = int(sc["levels"])
    delta = p / (2 * (p - 1))
    for q in ("v_ratio", "cot_ratio"):
        se = float(np.median(levels[f"{q}_se"].dropna()))
        print(
            f"level.{q} over the timed points: {levels[q].min():.3g} .. "
            f"{levels[q].max():.3g}; channel-sample SE {se:.3g} -> noise floor of an "
            f"elementary effect sqrt(2) SE / delta = {np.sqrt(2) * se / delta:.3g}"
        )
    per_trajectory = (total - learning) / max(r, 1)
    fits = int((TARGET_MIN * 120 - learning) // per_trajectory) if per_trajectory else 0
    print(
        f"a trajectory costs {per_trajectory / 120:.2f} min on 2 cores: r <= {fits} "
        f"fits {TARGET_MIN:g} min" + ("" if learn_it else " (learning not counted)")
    )
    if learn_it:
        print(
            f"learning: {learn_it:.2f} s CPU an iteration x {LEARNING_ITERATIONS} "
            f"iterations = {learning / 60:.1f} min CPU; relearning at every point "
            f"would add {len(points) * learning / 2 / 3600:.1f} h on 2 cores "
            f"({learning / 2 / 60:.1f} min a point)"
        )


if __name__ == "__main__":
    main()
