#!/usr/bin/env bash
# The bash completion completes commands, each command's own options, the
# built-in scenarios and nothing of another command.
# usage: completion_test.sh COMPLETION_SCRIPT BODYSCHEMA
set -euo pipefail
# shellcheck source=/dev/null
source "$1"
cli=$2
completions() {
  COMP_WORDS=("$@")
  COMP_CWORD=$(($# - 1))
  _bodyschema
  printf '%s\n' "${COMPREPLY[@]}"
}
expect() {
  local want=$1
  shift
  if ! completions "$@" | grep -qx -- "$want"; then
    echo "completing '${*:2}' gave no '$want' but:" >&2
    completions "$@" >&2
    exit 1
  fi
}
expect estimate "$cli" est
expect --window "$cli" estimate --win
expect --max-lag "$cli" estimate --max
expect --diagnostics "$cli" estimate --diag
expect --sensors "$cli" bench --sen
if "$cli" simulate --list >/dev/null 2>&1; then
  expect khepera-rotate "$cli" simulate khepera-r
  expect --steps "$cli" simulate --st
fi
if completions "$cli" estimate --st | grep -qx -- --steps; then
  echo "estimate offered simulate's --steps" >&2
  exit 1
fi
echo "completion: commands, options and scenarios complete"
