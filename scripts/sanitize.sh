#!/usr/bin/env bash
# Issue 4, item 5: the C and C++ tests of the C ABI under AddressSanitizer and
# UndefinedBehaviorSanitizer, and the C ABI test programs under valgrind memcheck, error and
# cancel paths included. Zero errors and zero leaks, or this script fails.
#
#   scripts/sanitize.sh            # both parts
#   scripts/sanitize.sh asan       # only the sanitizer build
#   scripts/sanitize.sh valgrind   # only memcheck
#
# Two separate CMake build folders under $LOT_SANITIZE_DIR (default ./build-sanitize), so the
# normal ./build is untouched and no CMake file changes:
#   asan/   configured with gcc -fsanitize=address,undefined -fno-sanitize-recover=all for the C
#           and C++ code (lot_c_test, lot_c_test_static, the README examples, the OpenMesh
#           harness); the Rust library itself is the normal release build (Rust is memory-safe
#           outside `unsafe`, and the ABI's `unsafe` edges are what these programs drive). The
#           allocator is ASan's for the whole process, so LeakSanitizer also sees every
#           allocation the library makes and does not free.
#   plain/  an ordinary build whose programs run under valgrind (valgrind and ASan do not mix).
# The harness judges only the small committed clouds here (tests/data): under the sanitizers
# the big ones would take long and add no path the small ones miss.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
out=${LOT_SANITIZE_DIR:-$root/build-sanitize}
export CARGO_TARGET_DIR=${CARGO_TARGET_DIR:-$root/target}
jobs=${JOBS:-2}
parts=("$@")
if ((${#parts[@]} == 0)); then parts=(asan valgrind); fi

missing=()
for pkg in cmake gcc g++ libopenmesh-dev valgrind pkg-config; do
  dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || missing+=("$pkg")
done
if ((${#missing[@]})); then
  echo "sanitize: installing ${missing[*]}"
  sudo=()
  if [[ $(id -u) -ne 0 ]]; then sudo=(sudo); fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo[@]}" apt-get update -qq
  "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

programs=(lot_c_test lot_c_test_static readme_example_c readme_example_cpp lot_harness)
configure() { # DIR [extra cmake args...]
  local dir=$1
  shift
  cmake -S "$root" -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLOT_BUILD_TESTS=ON \
    -DLOT_BUILD_MESHLAB_PLUGIN=OFF -DLOT_DATA_DIR="$root/tests/data" "$@" >"$dir.configure.log" 2>&1 ||
    { cat "$dir.configure.log"; return 1; }
  cmake --build "$dir" --parallel "$jobs" --target "${programs[@]}"
}

run_asan() {
  echo "== sanitize: gcc -fsanitize=address,undefined build in $out/asan"
  local flags="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g"
  mkdir -p "$out"
  configure "$out/asan" -DCMAKE_C_FLAGS="$flags" -DCMAKE_CXX_FLAGS="$flags" \
    -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined"
  export ASAN_OPTIONS=detect_leaks=1:halt_on_error=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  export LSAN_OPTIONS=suppressions=$root/scripts/sanitize-lsan.supp:print_suppressions=0
  # The C program (version, status messages, layouts, errors, cancel), static and shared; the
  # README examples; the harness on the committed clouds, generated shapes, cancellation,
  # progress, every error path and 8 threads against serial runs. Not the valgrind test (ASan and
  # valgrind do not mix), the consumer package test or the plugin hosts (not the ABI's tests),
  # nor abi_progress: it times the gaps between callbacks (100 ms), which the sanitizers'
  # slowdown of the harness and a loaded machine break without any memory error (abi_cancel
  # still drives the callback at every stage).
  ctest --test-dir "$out/asan" --output-on-failure --timeout 1800 \
    -R '^(c_abi|c_abi_static|readme_example_c|readme_example_cpp|openmesh_.*|abi_.*)$' -E '^abi_progress$'
}

memcheck() { # NAME COMMAND...
  local name=$1
  shift
  local log="$out/valgrind-$name.log"
  echo "-- valgrind $name: $*"
  if ! valgrind --tool=memcheck --error-exitcode=99 --leak-check=full \
    --show-leak-kinds=definite,indirect,possible --errors-for-leak-kinds=definite,indirect,possible \
    --track-origins=yes --suppressions="$root/cpp_tests/valgrind.supp" \
    --suppressions="$root/scripts/sanitize-valgrind.supp" "$@" >"$log" 2>&1; then
    tail -60 "$log"
    echo "sanitize: valgrind $name FAILED (full log: $log)"
    return 1
  fi
  grep -E "ERROR SUMMARY|definitely lost|indirectly lost|possibly lost|All heap blocks|passed" "$log" | sed 's/^/   /'
  grep -q "ERROR SUMMARY: 0 errors" "$log"
}

run_valgrind() {
  echo "== sanitize: valgrind memcheck on the plain build in $out/plain"
  mkdir -p "$out"
  configure "$out/plain"
  # lot_c_test: every entry point, NULL arguments, NaN, too few points, bad params, bad
  # struct_size, the point limit, a bad stride, and cancel on the first and on the third call.
  memcheck c_abi "$out/plain/lot_c_test"
  memcheck c_abi_static "$out/plain/lot_c_test_static"
  # The harness's error paths through the C++ wrapper (exceptions carry the status and detail).
  memcheck harness_errors "$out/plain/cpp_tests/lot_harness" errors
  # A whole run on a committed cloud, through C++.
  memcheck harness_cloud "$out/plain/cpp_tests/lot_harness" cloud "$root/tests/data/half.ply"
}

for part in "${parts[@]}"; do
  case $part in
    asan) run_asan ;;
    valgrind) run_valgrind ;;
    *) echo "usage: scripts/sanitize.sh [asan] [valgrind]" >&2; exit 2 ;;
  esac
done
echo "sanitize: all passed"
