#!/usr/bin/env bash
# The README's main command: installs what is missing, builds, runs the main job.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
scripts/setup.sh
mkdir -p report
build/tests/make_sweep_recording report
build/bodyschema estimate report/sweep.csv --truth report/sweep_truth.csv \
  -o report/positions.csv --history report/history.csv | tee report/summary.txt
echo "bodyschema: report in report/ (summary.txt, positions.csv, history.csv)"
