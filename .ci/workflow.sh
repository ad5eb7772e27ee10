#!/usr/bin/env bash
# The quick-scale workflow and its report diff (called by .ci/run inside the venv).
set -euo pipefail
cd "$(dirname "$0")/.."
snakefmt --check Snakefile workflow/
snakemake --lint
t0=$(date +%s)
snakemake --cores 2 --configfile config/quick.yaml --profile workflow/profiles/default --quiet rules
echo "quick workflow: $(( $(date +%s) - t0 )) s"
# what changed against the committed reference (exit 1 = something did)
shcsnake report-diff reports/reference results
