#!/usr/bin/env bash
# The second half of the README's test command (scripts/test.sh runs it):
#  1. the whole test suite built with clang under ASan + UBSan (every report
#     is fatal), with the libFuzzer targets and a short fuzz run of each;
#  2. a parallel experiment and a threaded lag search under TSan (clang:
#     GCC's TSan breaks on the target_clones resolvers of the lag search).
# Build folders: build-asan/, build-tsan/.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
jobs=${BODYSCHEMA_JOBS:-$(nproc)}

asan="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -gline-tables-only"
# -O1: a quicker build; MuJoCo (not instrumented) does most of the tests' work anyway
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O1 -DNDEBUG" \
  -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_CXX_FLAGS="$asan -fsanitize=fuzzer-no-link" -DBODYSCHEMA_FUZZ=ON -DBODYSCHEMA_BUILD_PYTHON=OFF \
  -DBODYSCHEMA_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-asan -j "$jobs"
# by ctest label: not the golden sums (bits of the GCC build), the
# installed-package consumer (it builds again without the sanitizers), and
# the four whole 20,000-step estimates (20 s to a minute each under ASan),
# whose code the shorter estimate tests run too (and TSan checks the
# threads); the ordinary build runs all of them
(cd build-asan &&
  ASAN_OPTIONS="abort_on_error=1:detect_leaks=1" UBSAN_OPTIONS="print_stacktrace=1" \
  ctest --output-on-failure -j "$jobs" --timeout 900 -LE '^(golden|package|long)$')

cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O1 -DNDEBUG" \
  -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_CXX_FLAGS="-fsanitize=thread -gline-tables-only" -DBODYSCHEMA_BUILD_TESTS=OFF -DBODYSCHEMA_BUILD_PYTHON=OFF \
  -DBODYSCHEMA_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-tsan -j "$jobs" --target bodyschema
TSAN_OPTIONS="halt_on_error=1:exitcode=66" build-tsan/bodyschema experiment all --runs 2 \
  --steps 600 --jobs 2 --method paper --out build-tsan/experiment >/dev/null
# both methods on each run (the robust one needs 720 steps on the Khepera)
TSAN_OPTIONS="halt_on_error=1:exitcode=66" build-tsan/bodyschema experiment khepera --runs 1 \
  --steps 800 --jobs 2 --out build-tsan/experiment-both >/dev/null
# and the lag search split over threads (64 sensors: large enough to split)
for backend in direct float32 fft; do
  TSAN_OPTIONS="halt_on_error=1:exitcode=66" build-tsan/bodyschema bench --sensors 64 \
    --window 40 --max-lag 40 --backend $backend --threads 2 --seconds 0.2 >/dev/null
done
echo "sanitizers: ASan+UBSan suite and fuzz runs passed; TSan: parallel experiment and threaded lag search clean"
