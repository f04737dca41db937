#!/usr/bin/env bash
# Configures, builds and tests the C ABI, the C/C++ tests, the OpenMesh harness and the installed
# package with CMake and ctest, into ./build (or $LOT_BUILD_DIR). Installs what it needs from
# Debian when missing (cmake, g++, libopenmesh-dev, valgrind, pkg-config), non-interactively.
# Needs cargo on PATH. Test clouds are read from ../shared/data beside the clone when present
# (override with LOT_DATA_DIR); without them only the generated and committed clouds are judged.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${LOT_BUILD_DIR:-$root/build}

missing=()
for pkg in cmake gcc g++ libopenmesh-dev valgrind pkg-config; do
  dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || missing+=("$pkg")
done
if ((${#missing[@]})); then
  echo "test-cmake: installing ${missing[*]}"
  sudo=()
  if [[ $(id -u) -ne 0 ]]; then sudo=(sudo); fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo[@]}" apt-get update -qq
  "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

configure=(-S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release)
if [[ -n ${LOT_DATA_DIR:-} ]]; then configure+=(-DLOT_DATA_DIR="$LOT_DATA_DIR"); fi
cmake "${configure[@]}"
cmake --build "$build" --parallel "${JOBS:-2}"
# serially: the cancel-latency and progress-gap tests measure time
ctest --test-dir "$build" --output-on-failure --timeout 3000
