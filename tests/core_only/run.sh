#!/usr/bin/env bash
# The build without the simulator, where that option changes anything:
#  1. configures with -DBODYSCHEMA_BUILD_SIM=OFF while find_package(mujoco) and
#     find_package(nlohmann_json) are disabled, so any use of them fails, and
#     checks that the generated build has no simulator or experiment target;
#  2. checks the executable the full build made without the simulator
#     (core_only/bodyschema: main.cpp without simulate and experiment, linked
#     with only core, io, report and the common commands): it links no MuJoCo
#     and offers no simulate. ctest runs the command-line tests against it
#     (label core_only).
# The libraries compile the same either way (nothing in them reads the
# option), so they are not built again.
# usage: run.sh SOURCE_DIR SCRATCH_DIR CORE_ONLY_EXECUTABLE
set -euo pipefail
source=$1
scratch=$2
executable=$3
rm -rf "$scratch"
cmake -S "$source" -B "$scratch" -DCMAKE_BUILD_TYPE=Release \
  -DBODYSCHEMA_BUILD_SIM=OFF -DBODYSCHEMA_BUILD_PYTHON=OFF -DBODYSCHEMA_BUILD_BENCHMARKS=OFF \
  -DCMAKE_DISABLE_FIND_PACKAGE_mujoco=ON -DCMAKE_DISABLE_FIND_PACKAGE_nlohmann_json=ON >/dev/null
targets=$(cmake --build "$scratch" --target help)
for expected in bodyschema bodyschema_core bodyschema_io bodyschema_report bodyschema_cli cli_test; do
  if ! grep -qx "\.\.\. $expected" <<<"$targets"; then
    echo "the core-only build has no target $expected" >&2
    exit 1
  fi
done
if grep -qE '^\.\.\. (bodyschema_sim|bodyschema_experiment|bodyschema_experiment_report|bodyschema_cli_sim|sim_test)$' <<<"$targets"; then
  echo "the core-only build has a simulator target" >&2
  exit 1
fi
libraries=$(ldd "$executable")  # captured: grep -q may stop reading early
if grep -q mujoco <<<"$libraries"; then
  echo "core-only bodyschema links MuJoCo" >&2
  exit 1
fi
if "$executable" simulate --list >/dev/null 2>&1; then
  echo "core-only bodyschema offers simulate" >&2
  exit 1
fi
help=$("$executable" --help)
grep -q "estimate" <<<"$help" || { echo "core-only bodyschema has no estimate" >&2; exit 1; }
echo "core-only: configures without MuJoCo and nlohmann-json; its executable links neither"
