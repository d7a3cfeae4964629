#!/usr/bin/env bash
# The second half of the README's test command (scripts/test.sh runs it):
#  1. the library's tests built with clang under ASan + UBSan (every report
#     is fatal), with the libFuzzer targets and a short fuzz run of each (the
#     command-line tests, which run the executable as a user would, run in the
#     ordinary build: under ASan they were half of this suite's time, running
#     the library code the library's tests run here), then the executable end
#     to end under ASan;
#  2. a parallel experiment and a threaded lag search under TSan (clang:
#     GCC's TSan breaks on the target_clones resolvers of the lag search).
# Build folders: build-asan/, build-tsan/. --build-only: configure and build
# both, run nothing (scripts/test.sh builds them while the ordinary suite runs).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
jobs=${BODYSCHEMA_JOBS:-$(nproc)}
bodyschema_generator() { [[ -f $1/CMakeCache.txt ]] || echo "-GNinja"; }

# UBSan without object-size: ASan reports every access past an object that
# check can see, and the check cost a tenth of the build. And on our code
# only, not the system's headers (scripts/ubsan_ignorelist.txt).
asan="-fsanitize=address,undefined -fno-sanitize=object-size -fno-sanitize-recover=all -fno-omit-frame-pointer -gline-tables-only"
asan+=" -fsanitize-ignorelist=$PWD/scripts/ubsan_ignorelist.txt"
# -O1: a quicker build; MuJoCo (not instrumented) does most of the tests' work
# anyway. The command line and the reports at -O0 (both builds): CLI11's
# templates at -O1 were a third of the build, and none of that code is hot.
# libFuzzer's coverage instrumentation only in the code the fuzzers read
# (tests/fuzz/CMakeLists.txt): everywhere, it made the suite twice as slow.
# core_reference_test's own code (Eigen's solvers as references) without
# the sanitizers: half its compile time; the library code it tests has them.
cmake -S . -B build-asan $(bodyschema_generator build-asan) -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O1 -DNDEBUG" \
  -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_CXX_FLAGS="$asan" -DBODYSCHEMA_FUZZ=ON -DBODYSCHEMA_BUILD_PYTHON=OFF \
  -DBODYSCHEMA_BUILD_BENCHMARKS=OFF -DBODYSCHEMA_CORE_ONLY_CHECK=OFF -DBODYSCHEMA_CLI_TESTS=OFF \
  -DBODYSCHEMA_REFERENCE_TEST_COMPILE_OPTIONS=-fno-sanitize=all -DBODYSCHEMA_CLI_COMPILE_OPTIONS=-O0 >/dev/null
cmake --build build-asan -j "$jobs"
# TSan at -O0: its runs take seconds either way (9 s at -O1), and the build
# compiles in two thirds of the time (core: 30 s against 51 s).
cmake -S . -B build-tsan $(bodyschema_generator build-tsan) -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O0 -DNDEBUG" \
  -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_CXX_FLAGS="-fsanitize=thread -gline-tables-only" -DBODYSCHEMA_BUILD_TESTS=OFF -DBODYSCHEMA_BUILD_PYTHON=OFF \
  -DBODYSCHEMA_BUILD_BENCHMARKS=OFF -DBODYSCHEMA_CLI_COMPILE_OPTIONS=-O0 >/dev/null
cmake --build build-tsan -j "$jobs" --target bodyschema
[[ ${1:-} == --build-only ]] && exit 0

# by ctest label, not: golden (the GCC build's bits), package (it builds
# again without the sanitizers), long (whole-length simulations and
# estimates, 10 s to a minute each under ASan: shorter runs execute the same
# code, and TSan checks the threads), browser (Chromium's part is the same;
# the reports are written under ASan below) and cli (the completion and man
# page checks). The core-only executable is not built: the option changes
# which code is linked, not the code. The ordinary build runs all.
export ASAN_OPTIONS="abort_on_error=1:detect_leaks=1" UBSAN_OPTIONS="print_stacktrace=1"
(cd build-asan &&
  ctest --output-on-failure -j "$jobs" --timeout 900 -LE '^(golden|package|long|browser|cli)$')
# the executable end to end under ASan, as a user runs it: an experiment of
# every method on both robots with its report, and an estimate saved, then
# resumed with every output
e2e=build-asan/end_to_end
rm -rf $e2e && mkdir $e2e
asan_run() { build-asan/bodyschema "$@" >/dev/null; }
asan_run experiment all --runs 1 --steps 1500 --jobs "$jobs" --out $e2e/experiment
asan_run simulate khepera-rotate --steps 3000 -o $e2e/r.csv --truth $e2e/t.csv
head -n 2001 $e2e/r.csv >$e2e/first.csv
(head -n 1 $e2e/r.csv && tail -n +2002 $e2e/r.csv) >$e2e/rest.csv
asan_run estimate $e2e/first.csv --method fused --save-state $e2e/s.state -o $e2e/first_positions.csv
asan_run estimate $e2e/rest.csv --truth $e2e/t.csv --resume $e2e/s.state --history $e2e/h.csv \
  --report $e2e/report --plot $e2e/p.svg --parts $e2e/parts.csv -o $e2e/p.csv

export TSAN_OPTIONS="halt_on_error=1:exitcode=66"
build-tsan/bodyschema experiment all --runs 2 --steps 600 --jobs 2 --method paper \
  --out build-tsan/experiment >/dev/null
# both methods on each run (the robust one needs 720 steps on the Khepera)
build-tsan/bodyschema experiment khepera --runs 1 --steps 800 --jobs 2 \
  --out build-tsan/experiment-both >/dev/null
# and the lag search split over threads (64 sensors: large enough to split)
for backend in direct float32 fft; do
  build-tsan/bodyschema bench --sensors 64 --window 40 --max-lag 40 --backend $backend \
    --threads 2 --seconds 0.2 >/dev/null
done
echo "sanitizers: ASan+UBSan suite, fuzz runs and end-to-end runs passed; TSan: parallel experiment and threaded lag search clean"
