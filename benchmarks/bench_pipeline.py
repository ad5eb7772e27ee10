"""Whole-pipeline timing: runs the Snakemake workflow from scratch and prints seconds.

    python benchmarks/bench_pipeline.py            # quick config (CI scale)
    python benchmarks/bench_pipeline.py --full     # the paper's scale (~3 min on 2 cores)
    python benchmarks/bench_pipeline.py --cores 1
    python benchmarks/bench_pipeline.py --sensitivity [--full]   # every reading too

The run happens in a temporary working directory (snakemake --directory), so the
repository's results/ is left alone.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from _timing import verdict

REPO = Path(__file__).resolve().parent.parent


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--full", action="store_true", help="paper scale instead of quick"
    )
    parser.add_argument("--cores", type=int, default=2)
    parser.add_argument(
        "--sensitivity",
        action="store_true",
        help="the sensitivity study (every reading of config/readings) with the paper",
    )
    args = parser.parse_args()
    config = REPO / "config" / ("config.yaml" if args.full else "quick.yaml")
    with tempfile.TemporaryDirectory() as work:
        cmd = [
            sys.executable, "-m", "snakemake", "--snakefile", str(REPO / "Snakefile"),
            "--directory", work, "--configfile", str(config), "--cores", str(args.cores),
            "--quiet", "rules",
        ]  # fmt: skip
        if args.sensitivity:
            cmd += ["--", "all", "sensitivity"]
        # the rules read the schema and captions relative to the Snakefile; the effective
        # config and every result go to the temporary directory
        t0 = time.perf_counter()
        res = subprocess.run(cmd, cwd=work, capture_output=True, text=True)
        seconds = time.perf_counter() - t0
        if res.returncode != 0:
            print(res.stdout[-2000:], res.stderr[-4000:], sep="\n")
            raise SystemExit(res.returncode)
        n_jobs = sum(1 for _ in Path(work, "logs").rglob("*.log"))
    scale = "full (config.yaml)" if args.full else "quick (quick.yaml)"
    what = "pipeline + sensitivity study" if args.sensitivity else "pipeline"
    target = ""  # issue 14's targets: 2 cores, a warm numba cache
    if not args.sensitivity and args.cores == 2:
        target = " " + verdict(seconds, 90.0 if args.full else 20.0)
    print(
        f"{what} {scale}, --cores {args.cores}: {seconds:.1f} s "
        f"= {seconds / 60:.1f} min ({n_jobs} job logs){target}"
    )


if __name__ == "__main__":
    main()
