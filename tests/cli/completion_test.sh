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
# (captured first: grep -q stops reading at a match, which with pipefail
# would fail the pipe)
expect() {
  local want=$1 got
  shift
  got=$(completions "$@")
  if ! grep -qx -- "$want" <<<"$got"; then
    echo "completing '${*:2}' gave no '$want' but:" >&2
    echo "$got" >&2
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
  expect merge "$cli" experiment me
  expect --shard "$cli" experiment --sh
fi
got=$(completions "$cli" estimate --st)
if grep -qx -- --steps <<<"$got"; then
  echo "estimate offered simulate's --steps" >&2
  exit 1
fi
echo "completion: commands, options and scenarios complete"
