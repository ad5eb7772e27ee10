#!/usr/bin/env bash
# The full reproduction (the README's first command, paper scale, 5 channel draws) in a
# scratch directory, compared byte for byte with the committed full-scale summary
# reports/full/ that the docs' generated numbers come from (docs/fidelity.md, README).
# Called by .ci/run inside the venv whenever `shcsnake docs --fingerprint` says
# reports/full is not current and verified: the code or the summary changed since its
# run, or no run of a commit holding the summary has reproduced it yet.
#
#   bash .ci/full.sh            # run and compare
#   bash .ci/full.sh --update   # run, then refresh reports/full, its FINGERPRINT and the
#                               # docs' generated blocks from this run (after an intended
#                               # change, on a clean checkout; commit the result). A
#                               # second --update after that commit reproduces the same
#                               # bytes at a commit that holds them: its FINGERPRINT then
#                               # records a verified summary, and CI skips the rerun.
set -euo pipefail
update=0
[ "${1:-}" = --update ] && update=1
cd "$(dirname "$0")/.."
repo=$(pwd)
t0=$(date +%s)
work=$(mktemp -d "${TMPDIR:-/tmp}/full.XXXXXX")
# KEEP_SCRATCH=1 keeps the run (its path printed), e.g. to compare it file by file with
# another run: python tools/compare_results.py A/results B/results
trap '[ "${KEEP_SCRATCH:-0}" = 1 ] && echo "full run kept: $work" || rm -rf "$work"' EXIT
snakemake -s "$repo/Snakefile" --directory "$work" --cores 2 \
  --profile workflow/profiles/default --quiet rules > "$work/snakemake.log" 2>&1 \
  || { tail -n 60 "$work/snakemake.log"; exit 2; }
echo "full reproduction: $(( $(date +%s) - t0 )) s"
if [ "$update" = 1 ]; then
  shcsnake docs --update "$work/results"
  shcsnake docs
  echo "full.sh: reports/full, its FINGERPRINT and the docs' blocks refreshed from this run"
  exit 0
fi
# the run's summary (the files reports/full holds), compared with the committed one as
# report-diff explains it, then byte for byte (the outputs are host-independent, so
# any difference is a change of the code; FINGERPRINT records provenance, not output)
python - "$repo" "$work/results" "$work/summary" <<'EOF'
import sys
from pathlib import Path
from shcsnake_dev.summaries import SUMMARIES, update
repo, results, out = map(Path, sys.argv[1:])
update(repo, results, SUMMARIES["full"], directory=out)
EOF
shcsnake report-diff reports/full "$work/summary" || true
if ! diff -r -x FINGERPRINT reports/full "$work/summary" > "$work/summary.diff"; then
  head -n 40 "$work/summary.diff"
  echo "full.sh: reports/full differs from this run; after an intended change run" \
    "\`bash .ci/full.sh --update\` and commit reports/full and the docs"
  exit 1
fi
echo "full.sh: the full-scale summary is byte-identical to reports/full ($(( $(date +%s) - t0 )) s)"
