#!/usr/bin/env bash
# ctest helper: installs the lot build into a fresh prefix, then builds and runs a consumer
# project outside the tree against that prefix, once with find_package(lot) and once with
# pkg-config. Usage: ctest-consumer.sh BUILD_DIR CONSUMER_SRC WORK_DIR
set -euo pipefail
build_dir=$1 consumer_src=$2 work=$3

rm -rf "$work"
mkdir -p "$work"
prefix="$work/prefix"
cmake --install "$build_dir" --prefix "$prefix" >"$work/install.log"
echo "installed into $prefix:"
(cd "$prefix" && find . \( -type f -o -type l \) | sort)

lib=$(find "$prefix" -name "liblot.so.*.*.*" | head -n1)
soname=$(readelf -d "$lib" | sed -n 's/.*SONAME.*\[\(.*\)\].*/\1/p')
echo "SONAME of $(basename "$lib"): $soname"
[[ "$soname" == liblot.so.* ]]

# 1. CMake: find_package(lot) with only the installed prefix to go on.
cmake -S "$consumer_src" -B "$work/cmake-build" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release >"$work/configure.log"
cmake --build "$work/cmake-build" >"$work/build.log"
for exe in consumer_c consumer_c_static consumer_cpp; do
  "$work/cmake-build/$exe"
done
# the shared consumer loads the installed library, not the build tree's
ldd "$work/cmake-build/consumer_c" | grep liblot | tee "$work/ldd.txt"
grep -q "$prefix" "$work/ldd.txt"

# 2. pkg-config.
export PKG_CONFIG_PATH
PKG_CONFIG_PATH=$(dirname "$(find "$prefix" -name lot.pc | head -n1)")
echo "pkg-config lot: $(pkg-config --modversion lot): $(pkg-config --cflags --libs lot)"
libdir=$(pkg-config --variable=libdir lot)
# shellcheck disable=SC2046
cc -std=c99 -Wall -Wextra -Werror -pedantic "$consumer_src/main.c" -o "$work/pkgconfig_c" \
  $(pkg-config --cflags --libs lot) -Wl,-rpath,"$libdir"
"$work/pkgconfig_c"
# shellcheck disable=SC2046
c++ -std=c++17 -Wall -Wextra "$consumer_src/main.cpp" -o "$work/pkgconfig_cpp" \
  $(pkg-config --cflags --libs lot) -Wl,-rpath,"$libdir"
"$work/pkgconfig_cpp"
echo "consumer: all passed"
