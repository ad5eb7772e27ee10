"""Benchmark of the compiled simulation loop: prints figures, asserts nothing.

    python benchmarks/bench_sim.py            # all figures
    python benchmarks/bench_sim.py --quick    # fewer repeats

Prints, after JIT warm-up: µs per step and seconds per 60 s run for every controller in
open water, in a contact-rich 0.25 m straight channel and in an uneven channel; plus the
cold JIT compile time and the warm cache-load time of a fresh process.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile

from _timing import best_of

from shcsnake import ALL_CONTROLLERS
from shcsnake.config import load_config

IMPORT_AND_RUN = (
    "import time; t0 = time.perf_counter(); "
    "from shcsnake.config import load_config; from shcsnake.sim import simulate; "
    "simulate(load_config(), 'shc_lu', 0.01); print(time.perf_counter() - t0)"
)


def _fresh_process_seconds(cache_dir: str) -> float:
    env = {**os.environ, "NUMBA_CACHE_DIR": cache_dir}
    out = subprocess.run(
        [sys.executable, "-c", IMPORT_AND_RUN],
        env=env,
        capture_output=True,
        text=True,
        check=True,
    )
    return float(out.stdout.strip().splitlines()[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    args = parser.parse_args()
    repeats = 2 if args.quick else 5

    with tempfile.TemporaryDirectory() as cache:
        cold = _fresh_process_seconds(cache)
        warm = _fresh_process_seconds(cache)
    print(f"JIT compile (cold cache, fresh process): {cold:6.2f} s")
    print(f"cache load (warm cache, fresh process):  {warm:6.2f} s")

    from shcsnake.channels import generate_uneven_channels
    from shcsnake.experiments import (
        learned_weights,
        open_environment,
        run_environment,
        straight_environment,
        uneven_environment,
    )

    cfg = load_config()
    if not os.path.exists(cfg["learning"]["weights_file"]):
        controllers = [c for c in ALL_CONTROLLERS if "learned" not in c]
    else:
        controllers = list(ALL_CONTROLLERS)
    channels = generate_uneven_channels(1, cfg["seed"], cfg["uneven"])
    envs = {
        "open water": open_environment(),
        "straight 0.25 m": straight_environment(0.25),
        "uneven #0": uneven_environment(cfg, channels, 0),
    }
    duration = 60.0
    n_steps = int(duration / cfg["sim"]["dt"])
    print(
        f"\n{'environment':<16} {'controller':<17} {'µs/step':>8} {'s/60 s run':>11} contact"
    )
    for name, env in envs.items():
        for c in controllers:
            w = learned_weights(cfg, c)
            run_environment(cfg, c, env, 0.1, weights=w, record=False)  # warm-up
            result = {}

            def once(c=c, env=env, result=result, w=w):
                result["run"] = run_environment(
                    cfg, c, env, duration, weights=w, record=False
                )

            secs = best_of(once, repeats)
            frac = result["run"].summary["contact_fraction"]
            print(
                f"{name:<16} {c:<17} {1e6 * secs / n_steps:8.2f} {secs:11.3f} {frac:7.0%}"
            )
    print(
        "\n(best of",
        repeats,
        "repeats; one core; includes the in-loop noise draws and the metrics)",
    )


if __name__ == "__main__":
    main()
