#!/usr/bin/env bash
# Installs the build tree into a scratch prefix, then configures, builds and
# runs the consumers against it. usage: run.sh BUILD_DIR SCRATCH_DIR
set -euo pipefail
build=$1; scratch=$2; here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$scratch" && mkdir -p "$scratch"
cmake --install "$build" --prefix "$scratch/prefix" >/dev/null
# the bash completion, and the man pages when help2man made them
[[ -f $scratch/prefix/share/bash-completion/completions/bodyschema ]] ||
  { echo "the bash completion was not installed" >&2; exit 1; }
if [[ -f $build/man/bodyschema-estimate.1 && ! -f $scratch/prefix/share/man/man1/bodyschema-estimate.1 ]]; then
  echo "the man pages were not installed" >&2
  exit 1
fi
cmake -S "$here" -B "$scratch/build" -DCMAKE_PREFIX_PATH="$scratch/prefix" >/dev/null
cmake --build "$scratch/build" >/dev/null
"$scratch/build/consumer"
# the Python package, installed where Debian's python3 looks under a prefix
package=$(ls -d "$scratch"/prefix/lib/python3*/dist-packages/bodyschema 2>/dev/null || true)
if [[ -n "$package" ]]; then
  PYTHONPATH=$(dirname "$package") /usr/bin/python3 -c \
    'import bodyschema, numpy; print("python", bodyschema.__version__, bodyschema.procrustes_error(numpy.eye(3), numpy.eye(3)))'
elif grep -q "BODYSCHEMA_BUILD_PYTHON:BOOL=ON" "$build/CMakeCache.txt"; then
  echo "the Python package was not installed" >&2
  exit 1
fi
if [[ -x "$scratch/build/sim_consumer" ]]; then
  # the installed models, as an installed program would find them
  BODYSCHEMA_MODELS="$scratch/prefix/share/bodyschema/models" "$scratch/build/sim_consumer"
elif [[ -f "$scratch/prefix/include/bodyschema/sim.hpp" ]]; then
  echo "sim.hpp installed without bodyschema::sim" >&2
  exit 1
fi
