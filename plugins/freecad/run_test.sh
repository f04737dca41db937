#!/usr/bin/env bash
# Packages the FreeCAD add-on, installs the zip into a scratch FREECAD_USER_HOME's Mod folder and
# runs test_freecad.py in freecadcmd (what ctest's freecad_* tests call).
#
#   LOT_LIBRARY=build/lib/liblot.so plugins/freecad/run_test.sh WORK_DIR [--gui] CLOUD.ply...
#
# --gui runs test_freecad_gui.py in the full FreeCAD under Xvfb instead (workbench, command,
# task panel, undo) on the first cloud.
# LOT_LIBRARY: the liblot.so to package (required). LOT_CLI: the lot command line giving the
# reference counts; default: $CARGO_TARGET_DIR/release/lot, built with cargo when absent.
# freecadcmd 0.20 takes no options with a script (they crash it), so the test reads its
# arguments from the environment.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
work=${1:?usage: run_test.sh WORK_DIR [--gui] CLOUD.ply...}
shift
gui=
if [[ ${1:-} == --gui ]]; then gui=1; shift; fi
(($#)) || { echo "run_test: no cloud given"; exit 2; }
: "${LOT_LIBRARY:?set LOT_LIBRARY to the liblot.so to package}"

cli=${LOT_CLI:-${CARGO_TARGET_DIR:-$root/target}/release/lot}
if [[ -z ${LOT_CLI:-} && ! -x $cli ]]; then
  echo "run_test: building the lot command line for the reference counts"
  (cd "$root" && "${LOT_CARGO:-cargo}" build --release --quiet --bin lot)
fi
[[ -x $cli ]] || { echo "run_test: no lot command line at $cli"; exit 1; }
command -v freecadcmd >/dev/null || { echo "run_test: freecadcmd is not installed (plugins/install-deps-blender-freecad.sh)"; exit 1; }

rm -rf "$work"
zip=$(python3 "$here/package.py" --library "$LOT_LIBRARY" --out "$work/dist")
mkdir -p "$work/home/Mod"
python3 -m zipfile -e "$zip" "$work/home/Mod"

clouds=$(IFS=:; realpath "$@" | paste -sd:)  # absolute: the test runs in $work
# The add-on must find its own liblot.so beside lot.py, not the caller's LOT_LIBRARY.
export FREECAD_USER_HOME=$work/home LOT_TEST_CLI=$cli LOT_TEST_CLOUDS=$clouds LOT_TEST_WORK=$work
unset LOT_LIBRARY
cd "$work"
if [[ -n $gui ]]; then
  command -v xvfb-run >/dev/null || { echo "run_test: xvfb-run is not installed (plugins/install-deps-blender-freecad.sh)"; exit 1; }
  # The Start page's Chromium refuses to run as root (CI) without --no-sandbox.
  QTWEBENGINE_CHROMIUM_FLAGS=--no-sandbox xvfb-run -a freecad "$here/test_freecad_gui.py"
else
  freecadcmd "$here/test_freecad.py"
fi
