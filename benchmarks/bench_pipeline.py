"""Whole-pipeline timing: runs the Snakemake workflow from scratch and prints seconds.

    python benchmarks/bench_pipeline.py            # quick config (CI scale)
    python benchmarks/bench_pipeline.py --full     # the paper's scale (~3 min on 2 cores)
    python benchmarks/bench_pipeline.py --cores 1
    python benchmarks/bench_pipeline.py --sensitivity [--full]   # every reading too

After the run it times one channel draw alone (issue 19's target: ≤ 40 s at full
scale): the last draw's results are deleted and the same command rerun, so Snakemake
redoes that draw's channels, simulations and claims and what reads them (the draws'
collection, the scorecard and Figure R1): the marginal cost of one more draw.

The run happens in a temporary working directory (snakemake --directory), so the
repository's results/ is left alone.
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from _timing import verdict

REPO = Path(__file__).resolve().parent.parent


def _timed(cmd: list[str], work: str) -> float:
    """Wall seconds of ``cmd`` run in ``work``; its output, and exit, if it fails."""
    t0 = time.perf_counter()
    res = subprocess.run(cmd, cwd=work, capture_output=True, text=True)
    seconds = time.perf_counter() - t0
    if res.returncode != 0:
        print(res.stdout[-2000:], res.stderr[-4000:], sep="\n")
        raise SystemExit(res.returncode)
    return seconds


def _cpu_seconds(tsv: Path) -> float:
    """The ``cpu_time`` column of a Snakemake benchmark record."""
    head, row = tsv.read_text().splitlines()[:2]
    return float(dict(zip(head.split("\t"), row.split("\t"), strict=True))["cpu_time"])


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
        seconds = _timed(cmd, work)
        n_jobs = sum(1 for _ in Path(work, "logs").rglob("*.log"))
        draw_seconds = None
        draws = sorted(Path(work, "results", "replicates").glob("[1-9]*"))
        if draws and not args.sensitivity:
            shutil.rmtree(draws[-1])
            draw_seconds = _timed(cmd, work)
            # Snakemake's own records of the draw's jobs (benchmark: directives): their
            # CPU seconds, which a busy host inflates far less than the wall time
            records = Path(work, "logs", "benchmarks", "replicates", draws[-1].name)
            draw_cpu = sum(_cpu_seconds(p) for p in records.glob("*.tsv"))
            draw_jobs = len(list(records.glob("*.tsv")))
    scale = "full (config.yaml)" if args.full else "quick (quick.yaml)"
    what = "pipeline + sensitivity study" if args.sensitivity else "pipeline"
    target = ""  # issue 19's targets at full scale (2 cores, a warm numba cache)
    if not args.sensitivity and args.cores == 2 and args.full:
        target = " " + verdict(seconds, 360.0)
    print(
        f"{what} {scale}, --cores {args.cores}: {seconds:.1f} s "
        f"= {seconds / 60:.1f} min ({n_jobs} job logs, {len(draws) + 1} channel "
        f"draws){target}"
    )
    if draw_seconds is not None:
        target = " " + verdict(draw_seconds, 40.0) if args.full else ""
        print(
            f"one more channel draw ({scale}): {draw_seconds:.1f} s (its channels, "
            f"simulations and claims, and what reads them){target}; its {draw_jobs} "
            f"jobs used {draw_cpu:.1f} CPU s ({draw_cpu / args.cores:.1f} s on "
            f"{args.cores} cores)"
        )


if __name__ == "__main__":
    main()
