"""SLURM vs local: the same workflow run both ways, side by side; prints both times.

    python benchmarks/bench_slurm.py                 # quick config, once each
    python benchmarks/bench_slurm.py --repeat 3      # alternating order, median ratio
    python benchmarks/bench_slurm.py --full          # the paper's scale
    python benchmarks/bench_slurm.py --target sensitivity   # another target
    python benchmarks/bench_slurm.py --keep /tmp/b   # keep both working directories
    python benchmarks/bench_slurm.py --against results   # SLURM only, vs a local run's results

Runs ``snakemake --cores N`` (local) and ``snakemake --profile workflow/profiles/slurm``
(through SLURM; needs a cluster, e.g. the one-node cluster of .ci/slurm.sh), each from
scratch in its own working directory (snakemake --directory), and prints the two wall
times and their ratio (SLURM / local; the target of issue 13 is <= 1.3 for the quick
run on the one-node cluster). Then compares the outputs byte for byte: the tables' and
statistics' CSVs, fidelity.csv and every parquet file of every results tree, and the
sensitivity study's CSVs. Exit code 0 when both runs succeeded and their outputs are
identical, 1 otherwise, 2 without SLURM.

Before timing, a few short simulations load (or compile) the numba cache, so that
neither run pays for compilation; with --repeat the order alternates. With --against
DIR (CI, after .ci/workflow.sh made results/ locally) only the SLURM run happens and
its outputs are compared with DIR.
"""

from __future__ import annotations

import argparse
import filecmp
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
COMPARED = ("**/tables/*.csv", "**/stats/*/*.csv", "**/fidelity.csv", "**/*.parquet",
            "sensitivity/*.csv")  # fmt: skip
JOB_ID = re.compile(r"submitted with SLURM jobid (\d+)")


def warm_numba_cache() -> None:
    """Load (or build) the numba cache that every simulation job uses."""
    subprocess.run([sys.executable, str(REPO / "tools" / "warm_numba.py")],
                   check=True, capture_output=True)  # fmt: skip


def run_workflow(how: str, work: Path, args: argparse.Namespace) -> float:
    """Run the workflow from scratch in ``work`` (local or SLURM); return seconds."""
    config = REPO / "config" / ("config.yaml" if args.full else "quick.yaml")
    base = [sys.executable, "-m", "snakemake", *args.target,
            "--snakefile", str(REPO / "Snakefile"), "--directory", str(work),
            "--configfile", str(config)]  # fmt: skip
    if how == "local":
        cmd = [*base, "--cores", str(args.cores)]
    else:
        cmd = [*base, "--profile", str(REPO / "workflow" / "profiles" / "slurm")]
        # a killed earlier run may have left a lock (harmless in a fresh directory)
        subprocess.run([*cmd, "--unlock"], cwd=work, capture_output=True, check=True)
    log = work / "snakemake.out"
    t0 = time.perf_counter()
    with log.open("w") as out:
        try:
            res = subprocess.run(
                cmd, cwd=work, stdout=out, stderr=subprocess.STDOUT,
                timeout=args.timeout,
            )  # fmt: skip
            failed = res.returncode != 0
        except subprocess.TimeoutExpired:
            failed = True
    seconds = time.perf_counter() - t0
    if failed:
        print(log.read_text()[-4000:], file=sys.stderr)
        raise SystemExit(f"bench_slurm: the {how} run failed (log: {log})")
    return seconds


def slurm_job_ids(work: Path) -> list[str]:
    """The SLURM job ids that Snakemake reported for the run in ``work``."""
    return JOB_ID.findall((work / "snakemake.out").read_text())


def compare(local: Path, slurm: Path) -> tuple[int, list[str]]:
    """Byte comparison of the compared outputs: (files compared, differences)."""
    files = sorted({p for pattern in COMPARED for p in local.glob(pattern)})
    diffs = []
    for path in files:
        other = slurm / path.relative_to(local)
        if not other.exists():
            diffs.append(f"missing under SLURM: {other.relative_to(slurm)}")
        elif not filecmp.cmp(path, other, shallow=False):
            diffs.append(f"differs: {path.relative_to(local)}")
    return len(files), diffs


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--full", action="store_true", help="paper scale, not quick")
    parser.add_argument("--cores", type=int, default=2, help="local run (default 2)")
    parser.add_argument(
        "--target", nargs="*", default=[], help="Snakemake targets (default: all)"
    )
    parser.add_argument("--repeat", type=int, default=1, help="pairs of runs")
    parser.add_argument("--timeout", type=float, default=1800, help="s per run")
    parser.add_argument("--keep", type=Path, help="keep the working directories here")
    parser.add_argument(
        "--against",
        type=Path,
        help="no local run: compare with this results/ directory",
    )
    args = parser.parse_args()
    if (
        shutil.which("sinfo") is None
        or subprocess.run(["sinfo"], capture_output=True).returncode
    ):
        print("bench_slurm: no SLURM cluster answers (sinfo); nothing to compare")
        return 2
    os.environ.setdefault("MPLBACKEND", "Agg")
    warm_numba_cache()

    root = args.keep or Path(tempfile.mkdtemp(prefix="bench_slurm."))
    scale = "full (config.yaml)" if args.full else "quick (quick.yaml)"

    def fresh(name: str) -> Path:
        work = root / name
        shutil.rmtree(work, ignore_errors=True)
        work.mkdir(parents=True)
        return work

    ratios, ok = [], True
    pairs = 0 if args.against is not None else args.repeat
    if args.against is not None:  # SLURM only, against a local run made before
        work = fresh("slurm-0")
        seconds = run_workflow("slurm", work, args)
        ids = slurm_job_ids(work)
        n_files, diffs = compare(args.against.resolve(), work / "results")
        ok = not diffs and n_files > 0
        print(
            f"{scale}: SLURM {seconds:.1f} s ({len(ids)} SLURM jobs: {' '.join(ids)}); "
            f"outputs {'byte-identical to' if ok else 'DIFFER from'} {args.against} "
            f"({n_files} files compared)"
        )
        for line in diffs:
            print(f"  {line}")
    for k in range(pairs):
        order = ("local", "slurm") if k % 2 == 0 else ("slurm", "local")
        dirs = {how: fresh(f"{how}-{k}") for how in order}
        seconds = {how: run_workflow(how, dirs[how], args) for how in order}
        ratio = seconds["slurm"] / seconds["local"]
        ratios.append(ratio)
        ids = slurm_job_ids(dirs["slurm"])
        n_files, diffs = compare(dirs["local"] / "results", dirs["slurm"] / "results")
        ok = ok and not diffs and n_files > 0
        print(
            f"run {k + 1} ({scale}): local --cores {args.cores} "
            f"{seconds['local']:.1f} s, SLURM {seconds['slurm']:.1f} s "
            f"({len(ids)} SLURM jobs: {' '.join(ids)}), ratio {ratio:.2f}; outputs "
            + ("byte-identical" if not diffs else "DIFFER")
            + f" ({n_files} files compared)"
        )
        for line in diffs:
            print(f"  {line}")
    if pairs > 1:
        print(f"median ratio SLURM / local: {statistics.median(ratios):.2f}")
    if args.keep is None:
        shutil.rmtree(root, ignore_errors=True)
    else:
        print(f"working directories kept under {root}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
