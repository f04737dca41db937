#!/usr/bin/env bash
# Packages the Blender add-on, installs the zip into a scratch BLENDER_USER_SCRIPTS and runs
# test_blender.py in a headless Blender (what ctest's blender_* tests call).
#
#   LOT_LIBRARY=build/lib/liblot.so plugins/blender/run_test.sh WORK_DIR [--render OUT.png] CLOUD.ply...
#
# LOT_LIBRARY: the liblot.so to package (required). LOT_CLI: the lot command line giving the
# reference face count; default: $CARGO_TARGET_DIR/release/lot, built with cargo when absent.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
work=${1:?usage: run_test.sh WORK_DIR [--render OUT.png] CLOUD.ply...}
shift
: "${LOT_LIBRARY:?set LOT_LIBRARY to the liblot.so to package}"

cli=${LOT_CLI:-${CARGO_TARGET_DIR:-$root/target}/release/lot}
if [[ -z ${LOT_CLI:-} && ! -x $cli ]]; then
  echo "run_test: building the lot command line for the reference counts"
  (cd "$root" && "${LOT_CARGO:-cargo}" build --release --quiet --bin lot)
fi
[[ -x $cli ]] || { echo "run_test: no lot command line at $cli"; exit 1; }
command -v blender >/dev/null || { echo "run_test: blender is not installed (plugins/install-deps-blender-freecad.sh)"; exit 1; }

rm -rf "$work"
zip=$(python3 "$here/package.py" --library "$LOT_LIBRARY" --out "$work/dist")
mkdir -p "$work/scripts/addons"
python3 -m zipfile -e "$zip" "$work/scripts/addons"

# The add-on must find its own liblot.so beside lot.py, not the caller's LOT_LIBRARY.
BLENDER_USER_SCRIPTS=$work/scripts env -u LOT_LIBRARY \
  blender -b --factory-startup --python-exit-code 2 --python "$here/test_blender.py" -- --cli "$cli" "$@"
