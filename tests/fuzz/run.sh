#!/usr/bin/env bash
# A short fuzz run: new inputs go to a scratch folder, the seed corpus in the
# tree is only read. Any crash, sanitizer report, timeout or leak fails it.
# usage: run.sh FUZZER SECONDS SCRATCH_DIR SEED_DIR
set -euo pipefail
fuzzer=$1; seconds=$2; scratch=$3; seeds=$4
rm -rf "$scratch" && mkdir -p "$scratch"
cd "$scratch"
"$fuzzer" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
  -print_final_stats=1 "$scratch" "$seeds" 2>&1 | tail -n 12
