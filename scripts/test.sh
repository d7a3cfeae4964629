#!/usr/bin/env bash
# The README's test command: installs what is missing, builds, runs every
# test; then the same suite under ASan + UBSan with short fuzz runs, and a
# parallel experiment under TSan (scripts/sanitize.sh).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
scripts/setup.sh --with-test-tools
(cd build && ctest --output-on-failure -j "${BODYSCHEMA_JOBS:-$(nproc)}" --timeout 600)
scripts/sanitize.sh
