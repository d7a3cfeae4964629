#!/usr/bin/env bash
# The core builds alone: configures with -DBODYSCHEMA_BUILD_SIM=OFF while
# find_package(mujoco) and find_package(nlohmann_json) are disabled (so any
# use of them fails the configure), builds core, io, report, the command line
# and its tests, runs those, and checks that simulate is not offered. The
# libraries' own tests (core_test, io_test, report_test) are the ordinary
# build's: their code and the libraries' do not change with the option, and
# building them again took most of this test's time. Neither the Python
# module (the ordinary build tests it).
# usage: run.sh SOURCE_DIR SCRATCH_DIR
set -euo pipefail
source=$1
scratch=$2
rm -rf "$scratch"
# -O1: a quicker build; what is checked here is what builds and links, and
# that the tests pass, not speed
cmake -S "$source" -B "$scratch" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O1 -DNDEBUG" \
  -DBODYSCHEMA_BUILD_SIM=OFF -DBODYSCHEMA_BUILD_PYTHON=OFF \
  -DBODYSCHEMA_BUILD_BENCHMARKS=OFF \
  -DCMAKE_DISABLE_FIND_PACKAGE_mujoco=ON -DCMAKE_DISABLE_FIND_PACKAGE_nlohmann_json=ON >/dev/null
cmake --build "$scratch" -j "${BODYSCHEMA_JOBS:-2}" --target bodyschema cli_test >/dev/null
# nothing of the simulator was built or linked
if ls "$scratch"/libbodyschema_sim* "$scratch"/libbodyschema_experiment* >/dev/null 2>&1; then
  echo "core-only build produced a simulator library" >&2
  exit 1
fi
if ldd "$scratch/bodyschema" | grep -q mujoco; then
  echo "core-only bodyschema links MuJoCo" >&2
  exit 1
fi
if "$scratch/bodyschema" simulate --list >/dev/null 2>&1; then
  echo "core-only bodyschema offers simulate" >&2
  exit 1
fi
cd "$scratch"
# (gtest_discover_tests stands a failing *_NOT_BUILT test in for each test
# executable not built)
ctest --output-on-failure -j "${BODYSCHEMA_JOBS:-2}" -E '_NOT_BUILT$' 2>&1 | tail -n 3
