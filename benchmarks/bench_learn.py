"""Benchmark of the learning loop (§2.2.6): one descent iteration = 41 open-water runs
(λ and λ ± h e_k for the 20 parameters) of ``learning.duration`` = 10 s each.

Times one iteration with 1 and 2 worker processes (after a warm-up that compiles or
loads the numba kernels and starts the pool) and extrapolates the full descent
(155 iterations, the paper's count). Target: ≤ 3 min on 2 cores.

    python benchmarks/bench_learn.py [--workers 1 2] [--iterations 2] [--config FILE]
"""

from __future__ import annotations

import argparse
import time

from shcsnake import learn as L
from shcsnake.config import load_config

PAPER_ITERATIONS = 155


def time_iteration(cfg: dict, workers: int, repeats: int) -> tuple[float, float]:
    """(pool start + warm-up seconds, best seconds per iteration)."""
    lc = cfg["learning"]
    cost = L.SimulatorCost(cfg)
    lam0 = L._lu_lambda(cfg)
    t0 = time.perf_counter()
    with L.parallel_map(workers) as map_fn:
        list(map_fn(cost, [lam0] * workers))  # compile / load kernels in every worker
        warm = time.perf_counter() - t0
        best = float("inf")
        for _ in range(repeats):
            t = time.perf_counter()
            L.descend(
                cost,
                lam0,
                learning_rate=lc["learning_rate"],
                fd_step=lc["fd_step"],
                tolerance=0.0,
                max_iterations=1,
                map_fn=map_fn,
            )
            best = min(best, time.perf_counter() - t)
    return warm, best


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--iterations", type=int, default=2, help="timed repeats (best)")
    ap.add_argument("--config", default=None)
    args = ap.parse_args()
    cfg = load_config(args.config)
    dur = cfg["learning"]["duration"]
    print(f"one iteration = 41 runs x {dur:g} s simulated")
    for j in args.workers:
        warm, it = time_iteration(cfg, j, args.iterations)
        full = warm + PAPER_ITERATIONS * it
        print(
            f"workers={j}: start-up {warm:6.2f} s, {it:6.2f} s/iteration "
            f"({it / 41 * 1e3:6.1f} ms/run), {PAPER_ITERATIONS} iterations ≈ "
            f"{full:7.1f} s ({full / 60:.1f} min)"
        )


if __name__ == "__main__":
    main()
