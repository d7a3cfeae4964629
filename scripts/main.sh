#!/usr/bin/env bash
# The README's main command: installs what is missing, builds, and reproduces
# the paper's experiment I with default settings into report/.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
scripts/setup.sh
build/bodyschema experiment "$@"
