#!/usr/bin/env bash
# Host independence (docs/guarantees.md): the quick pipeline run twice in scratch
# directories, once plainly and once with NumPy's dispatched SIMD paths switched off
# (NPY_DISABLE_CPU_FEATURES = every feature this host has beyond NumPy's baseline,
# asked of NumPy at run time) and numba compiling for a generic x86-64 CPU
# (NUMBA_CPU_NAME=generic, with its own kernel cache), must write byte-identical
# outputs. Lists the files that differ and exits 1 if any do.
#
#   bash .ci/host_independence.sh [VAR=VALUE ...]   # extra environment for run 2
#   bash .ci/host_independence.sh --plain DIR [VAR=VALUE ...]
#
# With --plain DIR, DIR (a directory holding results/ of a plain quick run of this
# checkout, as .ci/workflow.sh leaves it) stands for run 1, and only the switched run
# happens (CI: one quick run fewer). SWITCHED_CORES=N runs the switched run with
# --cores N (default 2); CI sets 1, so the same byte comparison also shows that one and
# two cores give the same outputs (tests/test_workflow.py's one-core test, which CI
# then deselects).
#
# With MODULE=1 the switched run is also the workflow deployed as a Snakemake module
# (issue 29): a project directory holding the Snakefile that docs/workflow.md documents
# ("Using shcsnake as a module", this clone's path in it) and this clone's config/, run
# with config/quick.yaml as its only configfile. Its results/ must then equal the plain
# run's byte for byte too; CI sets it, so one run checks both (and deselects the slow
# module test, tests/test_workflow.py::test_module_quick_run_matches_the_plain_run).
#
# The scratch directory is removed on success and kept (its path printed) when files
# differ or with KEEP_SCRATCH=1, so the two result trees can be compared.
#
# Called by .ci/run inside the venv. It never sets OPENBLAS_CORETYPE or
# OPENBLAS_L2_SIZE (some machines set them for correctness); BLAS kernel choice is
# kept off every output path by tests/test_host_independence.py instead.
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$(pwd)
t0=$(date +%s)
scratch=$(mktemp -d "${TMPDIR:-/tmp}/host-independence.XXXXXX")
keep=${KEEP_SCRATCH:-0}
trap '[ "$keep" = 1 ] && echo "scratch kept: $scratch" || rm -rf "$scratch"' EXIT

features=$(python - <<'EOF'
try:
    from numpy._core import _multiarray_umath as m
except ImportError:  # NumPy 1.x
    from numpy.core import _multiarray_umath as m
print(" ".join(f for f in m.__cpu_dispatch__ if m.__cpu_features__.get(f)))
EOF
)
echo "CPU features beyond NumPy's baseline on this host: ${features:-none}"

run() {  # run CORES DIR [VAR=VALUE ...]: the quick pipeline with results under DIR
  local cores=$1 dir=$2
  shift 2
  mkdir -p "$dir"
  env "$@" snakemake -s "$repo/Snakefile" --directory "$dir" --cores "$cores" \
    --configfile "$repo/config/quick.yaml" --profile workflow/profiles/default \
    --quiet rules > "$dir.log" 2>&1 || { tail -n 40 "$dir.log"; exit 2; }
}
run_module() {  # run_module CORES DIR [VAR=VALUE ...]: the same, as a module of DIR
  local cores=$1 dir=$2
  shift 2
  mkdir -p "$dir/workflow"
  cp -r "$repo/config" "$dir/config"
  python - "$repo" "$dir/workflow/Snakefile" <<'PY'
import sys
from pathlib import Path
repo, out = Path(sys.argv[1]), Path(sys.argv[2])
doc = (repo / "docs" / "workflow.md").read_text()
text = doc.split("## Using shcsnake as a module", 1)[1].split("```python\n", 1)[1]
text = text.split("```", 1)[0].replace("/path/to/shcsnake/Snakefile", str(repo / "Snakefile"))
out.write_text(text.replace('"config/config.yaml"', '"config/quick.yaml"'))
PY
  (cd "$dir" && env "$@" snakemake --cores "$cores" --profile "$repo/workflow/profiles/default" \
    --quiet rules > "$dir.log" 2>&1) || { tail -n 40 "$dir.log"; exit 2; }
}

if [ "${1:-}" = --plain ]; then
  plain=$(cd "${2:?--plain needs a directory}" && pwd)
  shift 2
  [ -d "$plain/results" ] || { echo "host_independence: no $plain/results"; exit 2; }
  echo "plain run: the results of $plain"
else
  plain="$scratch/plain"
  run 2 "$plain"
  echo "plain run: $(( $(date +%s) - t0 )) s"
fi
switched=(NUMBA_CPU_NAME=generic NUMBA_CACHE_DIR="$scratch/numba-generic")
if [ -n "$features" ]; then
  switched+=(NPY_DISABLE_CPU_FEATURES="$features")
fi
switched+=("$@")
cores=${SWITCHED_CORES:-2}
if [ "${MODULE:-0}" = 1 ]; then
  echo "switched run, deployed as a module (--cores $cores): ${switched[*]}"
  run_module "$cores" "$scratch/switched" "${switched[@]}"
else
  echo "switched run (--cores $cores): ${switched[*]}"
  run "$cores" "$scratch/switched" "${switched[@]}"
fi
echo "both runs: $(( $(date +%s) - t0 )) s"

# every output file (benchmarks/ holds timings, not results)
list() { (cd "$1" && find results -type f ! -path 'results/benchmarks/*' | LC_ALL=C sort); }
differ=0
n=0
while read -r f; do
  n=$((n + 1))
  if ! cmp -s "$plain/$f" "$scratch/switched/$f"; then
    echo "DIFFERS: $f"
    differ=$((differ + 1))
  fi
done < <(list "$plain" | LC_ALL=C sort -u - <(list "$scratch/switched"))
if [ "$differ" -gt 0 ]; then
  echo "host independence: $differ of $n output files differ"
  keep=1
  exit 1
fi
echo "host independence: all $n output files byte-identical ($(( $(date +%s) - t0 )) s)"
