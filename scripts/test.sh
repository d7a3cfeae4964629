#!/usr/bin/env bash
# The README's test command: installs what is missing, builds, runs every
# test; then the same suite under ASan + UBSan with short fuzz runs, and a
# parallel experiment under TSan (scripts/sanitize.sh). The sanitizer builds
# compile at a lower priority while the ordinary suite runs: its tests leave
# the cores idle a fifth of the time.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
scripts/setup.sh --with-test-tools
builds_log=build/sanitizer_builds.log
nice -n 10 scripts/sanitize.sh --build-only >"$builds_log" 2>&1 &
builds=$!
suite=0
(cd build && ctest --output-on-failure -j "${BODYSCHEMA_JOBS:-$(nproc)}" --timeout 600) || suite=$?
if ! wait "$builds"; then
  tail -n 40 "$builds_log" >&2
  echo "bodyschema: the sanitizer builds failed (the whole log: $builds_log)" >&2
  exit 1
fi
((suite == 0)) || exit "$suite"
scripts/sanitize.sh
