#!/usr/bin/env bash
# Installs the Debian packages bodyschema needs (when missing), then
# configures and builds into build/. Sourced by scripts/main.sh and
# scripts/test.sh; run it alone to just build.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

packages=(cmake g++ make ninja-build help2man libeigen3-dev libcli11-dev libgtest-dev libgmock-dev libbenchmark-dev
          nlohmann-json3-dev libmujoco-dev libqhull-dev libgl-dev libopengl-dev gnuplot-nox
          pybind11-dev python3-dev python3-numpy)
# what only the tests need (scripts/test.sh passes --with-test-tools): pytest, the
# sanitizers' and fuzzers' clang, the browser check's Chromium, man to render the man pages
if [[ ${1:-} == --with-test-tools ]]; then
  packages+=(python3-pytest python3-yaml clang libclang-rt-14-dev chromium chromium-driver man-db)
fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  if [[ $(id -u) -ne 0 ]]; then
    echo "bodyschema: missing Debian packages: ${missing[*]}" >&2
    echo "bodyschema: run this script as root, or: sudo apt-get install ${missing[*]}" >&2
    exit 1
  fi
  echo "bodyschema: installing ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

jobs=${BODYSCHEMA_JOBS:-$(nproc)}
# Ninja: it compiles a target's sources while the libraries it links are
# still building (make waits). A build folder made with another generator
# keeps it.
bodyschema_generator() { [[ -f $1/CMakeCache.txt ]] || echo "-GNinja"; }
cmake -S . -B build $(bodyschema_generator build) -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$jobs"
