#!/usr/bin/env bash
# Installs what the Blender and FreeCAD add-on tests need, from Debian, when missing:
# Blender 3.4 (with Cycles), FreeCAD 0.20, and Xvfb for the one FreeCAD GUI test (the meshing
# tests run headless: `blender -b`, `freecadcmd`). Non-interactive; uses sudo when not
# root. Safe to run again: it installs nothing when everything is there.
set -euo pipefail

missing=()
for pkg in blender freecad xvfb xauth; do
  dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || missing+=("$pkg")
done
if ((${#missing[@]})); then
  echo "install-deps-blender-freecad: installing ${missing[*]}"
  sudo=()
  if [[ $(id -u) -ne 0 ]]; then sudo=(sudo); fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo[@]}" apt-get update -qq
  # Recommends are skipped: they pull in documentation and desktop extras, not what runs here.
  "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
