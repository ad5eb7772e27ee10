"""Batched runs vs the single-run path: prints figures, asserts nothing.

    python benchmarks/bench_batch.py [--quick] [--pipeline]

Measured in one process, side by side (issue 14):

* per-run µs per step: one run alone vs a batch of runs in ``threads`` threads
  (``sim.simulate_many``; the compiled loop releases the GIL), in open water and in a
  contact-rich 0.25 m straight channel;
* one learning iteration: the 41 runs of 10 s of the finite-difference stencil, as one
  batch (what ``shcsnake learn`` does) vs one after another;
* ``shcsnake simulate --duration 300`` in a fresh process vs the kernel's time for the
  same steps, and the start-up of ``shcsnake --help`` and of a 0.05 s simulation;
* the peak resident memory of that 300 s simulation;
* with ``--pipeline``, the whole quick and full reproductions from scratch
  (``bench_pipeline.py`` and ``bench_pipeline.py --full``, ~4 min more).

Wall times are the best of a few repeats (the machine may be shared). Each figure is
printed beside issue 14's target for it on a 2-core machine, and whether it meets it.
"""

from __future__ import annotations

import argparse
import os
import resource
import subprocess
import sys
import time

import numpy as np
from _timing import best_of, verdict

from shcsnake.channels import straight_channel
from shcsnake.config import load_config
from shcsnake.learn import SimulatorCost, _stencil
from shcsnake.sim import RunSpec, simulate_many

SHCSNAKE = os.path.join(os.path.dirname(sys.executable), "shcsnake")


def _per_step(cfg, controller, walls, n_runs, threads, duration, repeats) -> float:
    """µs per step per run of ``n_runs`` runs, ``threads`` at a time."""
    specs = [RunSpec(walls=walls, seed_key=(9, k)) for k in range(n_runs)]
    simulate_many(cfg, controller, 0.05, specs[:1], record=False)  # JIT warm-up
    secs = best_of(
        lambda: simulate_many(
            cfg, controller, duration, specs, threads=threads, record=False
        ),
        repeats,
    )
    return 1e6 * secs / (n_runs * duration / cfg["sim"]["dt"])


def _fresh(args: list[str]) -> tuple[float, int]:
    """Wall seconds and peak RSS (kB) of one fresh ``shcsnake`` process."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    t0 = time.perf_counter()
    subprocess.run([SHCSNAKE, *args], check=True, capture_output=True)
    wall = time.perf_counter() - t0
    return wall, max(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss, before)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="shorter runs")
    parser.add_argument("--threads", type=int, default=os.cpu_count() or 2)
    parser.add_argument(
        "--pipeline", action="store_true", help="also time the quick and full pipeline"
    )
    args = parser.parse_args()
    cfg = load_config()
    repeats = 2 if args.quick else 3
    dur = 5.0 if args.quick else 20.0
    t = args.threads

    print(f"per-run µs per step ({t} threads; {dur:g} s runs)")
    print(f"{'case':<34} {'single':>8} {'batched':>8} {'ratio':>6}")
    for label, controller, walls, target in (
        ("open water, serpenoid", "serpenoid", None, 0.6),
        ("open water, SHC", "shc_lu", None, 0.6),
        ("straight 0.25 m, SHC (+T)", "shc_lu_T", straight_channel(0.25), 1.2),
        ("straight 0.25 m, serpenoid (+T)", "serpenoid_T", straight_channel(0.25), 1.2),
    ):
        one = _per_step(cfg, controller, walls, 1, 1, dur, repeats)
        many = _per_step(cfg, controller, walls, 4 * t, t, dur, repeats)
        print(
            f"{label:<34} {one:8.3f} {many:8.3f} {one / many:6.2f}  "
            f"{verdict(many, target)}"
        )

    cost = SimulatorCost(cfg)
    lam = np.tile(np.asarray(cfg["shc"]["lambda"], dtype=float), (5, 1))
    points = _stencil(lam, float(cfg["learning"]["fd_step"]))
    cost.many(points[:1])
    batched = best_of(lambda: cost.many(points, threads=t), repeats)
    serial = best_of(lambda: cost.many(points, threads=1), 1)
    print(
        f"\nlearning iteration ({len(points)} runs of {cost.duration:g} s): "
        f"{batched:.3f} s batched in {t} threads, {serial:.3f} s one by one "
        f"{verdict(batched, 0.3)}"
    )

    kernel = _per_step(cfg, "shc_lu", None, 1, 1, 300.0, 1) * 300.0 / cfg["sim"]["dt"]
    sim300, rss = _fresh(["simulate", "--controller", "shc_lu", "--duration", "300"])
    help_s, _ = _fresh(["--help"])
    first, _ = _fresh(["simulate", "--controller", "shc_lu", "--duration", "0.05"])
    ratio = (sim300 - first) / (kernel / 1e6)
    print(
        f"\nshcsnake simulate --duration 300: {sim300:.2f} s wall in a fresh process; "
        f"the kernel alone {kernel / 1e6:.2f} s\n"
        f"  ratio (wall − start-up) / kernel {ratio:.2f} {verdict(ratio, 1.2)}\n"
        f"  start-up (--duration 0.05) {first:.2f} s {verdict(first, 1.0)}"
    )
    print(
        f"shcsnake --help: {help_s:.2f} s {verdict(help_s, 1.0)}; peak RSS of the "
        f"300 s run: {rss / 1024:.0f} MB {verdict(rss / 1024, 1024)}"
    )
    if args.pipeline:
        print()
        script = os.path.join(
            os.path.dirname(os.path.abspath(__file__)), "bench_pipeline.py"
        )
        for extra in ([], ["--full"]):
            subprocess.run([sys.executable, script, *extra], check=True)


if __name__ == "__main__":
    main()
