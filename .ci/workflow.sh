#!/usr/bin/env bash
# The quick-scale workflow and its report diff (called by .ci/run inside the venv).
set -euo pipefail
cd "$(dirname "$0")/.."
snakefmt --check Snakefile workflow/
snakemake --lint
t0=$(date +%s)
snakemake --cores 2 --configfile config/quick.yaml --profile workflow/profiles/default --quiet rules
echo "quick workflow: $(( $(date +%s) - t0 )) s"
# what changed against the committed reference, explained (exit 1 = something did),
# then byte for byte: the outputs are host-independent, so every CSV and Markdown file
# must be the reference's bytes on any host (figures: report-diff's region rule)
shcsnake report-diff reports/reference results
shcsnake report-diff --exact reports/reference results
