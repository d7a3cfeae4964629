#!/usr/bin/env bash
# Each man page help2man made renders, names its options and no build folder.
# usage: man_pages_test.sh MAN_DIR COMMAND...
set -euo pipefail
dir=$1
shift
check() {
  local page=$1 pattern=$2 text
  text=$(MANWIDTH=100 man -l "$dir/$page.1" 2>&1)
  grep -q -- "$pattern" <<<"$text" || { echo "$page.1 lacks '$pattern'" >&2; exit 1; }
  if grep -q "/bodyschema \[OPTIONS\]" <<<"$text"; then
    echo "$page.1 names a folder in its synopsis" >&2
    exit 1
  fi
}
check bodyschema "^ *bodyschema \[OPTIONS\] SUBCOMMAND$"
for command in "$@"; do check "bodyschema-$command" "^ *bodyschema $command \[OPTIONS\]"; done
check bodyschema-estimate "--max-lag"
echo "man pages: bodyschema and ${*/#/bodyschema-}"
