#!/usr/bin/env bash
# Run by Snakemake inside the new conda environment, from the working directory
# (the repository root): install the shcsnake package without touching its deps.
set -euo pipefail
python -m pip install --no-deps "${SHCSNAKE_SOURCE:-.}"
