#!/usr/bin/env bash
# The full reproduction (the README's first command, paper scale, 5 channel draws) in a
# scratch directory, compared with the committed full-scale summary reports/full/ that
# the docs' generated numbers come from (docs/fidelity.md, README). A change of the code
# that moves a full-scale number fails here until `shcsnake docs --update results`
# refreshes the summary and the docs. Called by .ci/run inside the venv when the code
# changed since reports/full was made (`shcsnake docs --fingerprint`).
#
#   bash .ci/full.sh            # run and compare
#   bash .ci/full.sh --update   # run, then refresh reports/full, its FINGERPRINT and the
#                               # docs' generated blocks from this run (after an intended
#                               # change; commit the result)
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
  --profile workflow/profiles/default --quiet rules > "$work.log" 2>&1 \
  || { tail -n 60 "$work.log"; exit 2; }
echo "full reproduction: $(( $(date +%s) - t0 )) s"
if [ "$update" = 1 ]; then
  shcsnake docs --update "$work/results"
  echo "full.sh: reports/full, its FINGERPRINT and the docs' blocks refreshed from this run"
  exit 0
fi
# the run's summary (the files reports/full holds), compared with the committed one as
# report-diff compares the quick reference (tolerances: docs/workflow.md)
python -c 'import sys; from shcsnake.docblocks import update_summary; update_summary(*sys.argv[1:])' \
  "$work/results" "$work/summary"
shcsnake report-diff reports/full "$work/summary"
# and byte for byte: the outputs are host-independent, so any difference is a change of
# the code, and the docs quote these files
# (FINGERPRINT records the code that made reports/full, not an output)
if ! diff -r -x FINGERPRINT reports/full "$work/summary" > "$work.diff"; then
  head -n 40 "$work.diff"
  echo "full.sh: reports/full differs from this run; after an intended change run" \
    "\`bash .ci/full.sh --update\` and commit reports/full and the docs"
  exit 1
fi
echo "full.sh: the full-scale summary is byte-identical to reports/full ($(( $(date +%s) - t0 )) s)"
