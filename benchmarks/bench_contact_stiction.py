"""Cost of the stiction updates (``contact.stiction``): prints figures, asserts nothing.

    python benchmarks/bench_contact_stiction.py [--channel 0] [--duration 20]
        [--controller shc_lu_T] [--repeat 3]

Times the whole compiled loop (:func:`shcsnake.sim.simulate`, no series kept) of one
controller in one of the study's uneven channels, in ms of wall time per simulated
second (best of ``--repeat``, after a warm-up), for: explicit 1 ms (today's default),
explicit with 4 and 16 contact sub-steps, and implicit with 1 and 4. It also prints
each run's contact fraction and v_avg, so the cost is read next to the result.
"""

from __future__ import annotations

import argparse

from _timing import best_of

from shcsnake.channels import generate_uneven_channels
from shcsnake.config import load_config
from shcsnake.experiments import run_environment, uneven_environment

CASES = (("explicit", 1), ("explicit", 4), ("explicit", 16), ("implicit", 1),
         ("implicit", 4))  # fmt: skip


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--channel", type=int, default=0)
    p.add_argument("--duration", type=float, default=20.0, help="simulated s")
    p.add_argument("--controller", default="shc_lu_T")
    p.add_argument("--repeat", type=int, default=3)
    args = p.parse_args()
    base = load_config()
    channels = generate_uneven_channels(args.channel + 1, base["seed"], base["uneven"])
    print(f"{args.controller}, uneven channel {args.channel}, {args.duration:g} s")
    print(f"{'stiction':>9} {'sub-steps':>9} {'ms per sim s':>13} {'contact':>8} "
          f"{'v_avg (m/s)':>12}")  # fmt: skip
    for mode, sub in CASES:
        cfg = load_config(overrides=[f"contact.stiction={mode}",
                                     f"contact.substeps={sub}"])  # fmt: skip
        env = uneven_environment(cfg, channels, args.channel)

        def run(cfg=cfg, env=env):
            return run_environment(cfg, args.controller, env, args.duration,
                                   record=False)  # fmt: skip

        out = run()  # warm-up (JIT cache load)
        t = best_of(run, args.repeat)
        s = out.summary
        print(f"{mode:>9} {sub:>9} {1e3 * t / args.duration:>13.2f} "
              f"{s['contact_fraction']:>8.3f} {s['v_avg']:>12.5f}")  # fmt: skip


if __name__ == "__main__":
    main()
