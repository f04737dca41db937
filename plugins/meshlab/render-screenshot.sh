#!/usr/bin/env bash
# Renders a picture of a lot result in the MeshLab GUI under Xvfb: meshlabserver applies the
# plugin (lot.mlx) to a cloud, then MeshLab 2020.09 opens the mesh in a virtual 1280x960 screen
# and the screen is saved as a PNG.
#
#   plugins/meshlab/render-screenshot.sh [CLOUD.ply] [OUT.png]
#
# Defaults: ../shared/data/stanford_bunny_35947.ply -> docs/img/meshlab-bunny.png. Needs the
# CMake build with the plugin (LOT_BUILD_DIR, default ./build: scripts/test-cmake.sh makes it);
# installs xvfb, x11-apps (xwd), netpbm (pnmtopng) and xdotool when missing.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cloud=${1:-$root/../shared/data/stanford_bunny_35947.ply}
out=${2:-$root/docs/img/meshlab-bunny.png}
build=${LOT_BUILD_DIR:-$root/build}
prefix=$build/plugins/meshlab/prefix
[[ -x $prefix/bin/meshlab && -f $prefix/lib/x86_64-linux-gnu/meshlab/plugins/libfilter_lot.so ]] || {
  echo "render-screenshot: no plugin build in $build (run scripts/test-cmake.sh, or set LOT_BUILD_DIR)" >&2
  exit 1
}
[[ -f $cloud ]] || { echo "render-screenshot: $cloud is absent" >&2; exit 1; }

missing=()
for pkg in xvfb xauth x11-apps netpbm xdotool; do
  dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || missing+=("$pkg")
done
if ((${#missing[@]})); then
  sudo=()
  if [[ $(id -u) -ne 0 ]]; then sudo=(sudo); fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo[@]}" apt-get -o DPkg::Lock::Timeout=900 update -qq
  "${sudo[@]}" apt-get -o DPkg::Lock::Timeout=900 install -y -qq --no-install-recommends "${missing[@]}"
fi

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
name=$(basename "$cloud" .ply)
mesh="$work/$name-lot.ply"
xvfb-run -a -s "-screen 0 1280x960x24" "$prefix/bin/meshlabserver" -i "$cloud" -o "$mesh" -m vn \
  -s "$root/plugins/meshlab/lot.mlx" > "$work/server.log" 2>&1 || true
grep -E "lot |saved as" "$work/server.log" || true
[[ -s $mesh ]] || { echo "render-screenshot: meshlabserver saved no mesh:" >&2; cat "$work/server.log" >&2; exit 1; }

mkdir -p "$(dirname "$out")"
# Inside the virtual screen: open the mesh, wait for MeshLab's window, fill the screen with it,
# give the renderer time, grab the root window.
cat > "$work/inside.sh" <<'EOS'
set -euo pipefail
prefix=$1 mesh=$2 png=$3
"$prefix/bin/meshlab" "$mesh" > /dev/null 2>&1 &
pid=$!
trap 'kill $pid 2>/dev/null || true' EXIT
win=$(timeout 60 xdotool search --sync --onlyvisible --name "MeshLab" | head -1)
xdotool windowmove "$win" 0 0 windowsize "$win" 1280 960
sleep 8
xwd -root -silent | xwdtopnm 2>/dev/null | pnmtopng > "$png"
EOS
xvfb-run -a -s "-screen 0 1280x960x24" bash "$work/inside.sh" "$prefix" "$mesh" "$out"
echo "render-screenshot: wrote $out"
