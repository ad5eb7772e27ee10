"""Compile the project's numba cache once, before its parallel consumers.

    python tools/warm_numba.py    # about 55 s on a cold cache, 2 s on a warm one

On a fresh clone the cache is empty, and the test suite's two workers (and every
subprocess they start) would each compile the same kernels at once: about 100 s of a
cold CI's test run. This runs every controller of the quick config (the paper's) a few
steps in each kind of environment (open water, a straight channel, an uneven channel,
an S and a T channel: x-monotone and polyline walls), so each kernel is compiled for
the types the runs give it, once (the x-monotone and the polyline walls in two
processes). .ci/run runs it beside the linters; benchmarks/bench_slurm.py before it
times anything. It asserts nothing: the tests and the workflow check what the runs
compute.
"""

from __future__ import annotations

import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from shcsnake.bend_channels import generate_table
from shcsnake.channels import generate_uneven_channels
from shcsnake.config import load_config
from shcsnake.environments.bends import bends_environment
from shcsnake.experiments import (
    open_environment,
    run_environment,
    straight_environment,
    uneven_environment,
)
from shcsnake.study import Study

REPO = Path(__file__).resolve().parents[1]


def _run_all(kind: str) -> None:
    """Every controller for a few steps in the environments of ``kind``: "monotone"
    (open water, a straight and an uneven channel) or "polyline" (an S and a T)."""
    cfg = load_config(REPO / "config" / "quick.yaml")
    if kind == "monotone":
        uneven = generate_uneven_channels(1, cfg["seed"], cfg["uneven"])
        envs = [open_environment(), straight_environment(0.25),
                uneven_environment(cfg, uneven, 0)]  # fmt: skip
    else:
        bends = generate_table(cfg["seed"], cfg["bends"])
        envs = [bends_environment(cfg, bends, k, 0) for k in ("s", "t")]
    study = Study.from_config(cfg)
    for name in study.controllers:
        weights = np.zeros((5, 4)) if study.controller(name).learned else None
        for env in envs:
            run_environment(cfg, name, env, 0.02, weights=weights)


def main() -> None:
    t0 = time.perf_counter()
    # the two wall kinds in two processes: they share the dynamics, fluid and
    # controller kernels (both compile those), and each compiles its own walls' loop
    with ProcessPoolExecutor(2) as pool:
        list(pool.map(_run_all, ("monotone", "polyline")))
    print(f"numba cache ready in {time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    main()
