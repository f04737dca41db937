#!/usr/bin/env bash
# Every test of lot, on a fresh Debian bookworm machine: installs what it needs (Debian packages
# via apt-get, nothing by hand), then runs the formatting and lint gates, the Rust tests (unit,
# property, real clouds, CLI, C ABI from C) and the CMake/ctest suite (C/C++ tests, valgrind,
# the OpenMesh harness on every cloud of ../shared/data, the installed package, and the
# MeshLab, Blender and FreeCAD plugins run headless in the real applications).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"

missing=()
for pkg in cmake gcc g++ libopenmesh-dev valgrind pkg-config; do
  dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || missing+=("$pkg")
done
if ((${#missing[@]})); then
  echo "test-all: installing ${missing[*]}"
  sudo=()
  if [[ $(id -u) -ne 0 ]]; then sudo=(sudo); fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo[@]}" apt-get update -qq
  "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
rustup component add rustfmt clippy >/dev/null 2>&1 || true

if [[ ! -d ../shared/data ]]; then
  echo "test-all: WARNING: ../shared/data is absent: the tests on the large real clouds are SKIPPED"
fi

echo "== cargo fmt --check"
cargo fmt --check
echo "== cargo clippy"
cargo clippy --all-targets --release -- -D warnings
echo "== cargo test"
cargo test --release
echo "== plugin hosts (Debian's Blender, FreeCAD, MeshLab and its headers)"
plugins/install-deps-blender-freecad.sh
plugins/meshlab/install-deps.sh
echo "== cmake + ctest"
CARGO_TARGET_DIR=${CARGO_TARGET_DIR:-$root/target} scripts/test-cmake.sh
echo "== sanitizers (ASan + UBSan build of the C/C++ tests) and valgrind on the C ABI programs"
CARGO_TARGET_DIR=${CARGO_TARGET_DIR:-$root/target} scripts/sanitize.sh
