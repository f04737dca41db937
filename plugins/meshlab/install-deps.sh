#!/usr/bin/env bash
# Installs what the MeshLab plugin needs on Debian bookworm, non-interactively and only when
# missing: MeshLab 2020.09 itself (meshlab, with meshlabserver and libmeshlab-common.so), Xvfb
# for the headless tests, the Qt 5 / GLEW / Eigen development packages, and the headers of
# MeshLab 2020.09 from Debian's source package (src/ and vcglib/ of `apt-get source meshlab`),
# unpacked into a cache folder (not the repository):
#
#   ${LOT_MESHLAB_SRC_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/lot/meshlab-src}/meshlab-<version>/
#
# plugins/meshlab/CMakeLists.txt looks there (and under LOT_MESHLAB_SOURCE_DIR). To fetch the
# source package, the script adds a deb-src entry for bookworm main on the same mirror as the
# machine's existing Debian entry (/etc/apt/sources.list.d/lot-meshlab-src.sources) when no
# deb-src entry for it exists yet. Runs as root, or through sudo.
set -euo pipefail

cache=${LOT_MESHLAB_SRC_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/lot/meshlab-src}
packages=(meshlab xvfb xauth libgl1-mesa-dri qtbase5-dev libqt5opengl5-dev libqt5xmlpatterns5-dev
          libglew-dev libeigen3-dev cmake g++ pkg-config libopenmesh-dev dpkg-dev)

sudo=()
if [[ $(id -u) -ne 0 ]]; then sudo=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
updated=false
apt_update() {
  if ! $updated; then
    "${sudo[@]}" apt-get -o DPkg::Lock::Timeout=900 update -qq
    updated=true
  fi
}

missing=()
for pkg in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || missing+=("$pkg")
done
if ((${#missing[@]})); then
  echo "meshlab install-deps: installing ${missing[*]}"
  apt_update
  "${sudo[@]}" apt-get -o DPkg::Lock::Timeout=900 install -y -qq --no-install-recommends "${missing[@]}"
fi

# The headers must match the installed MeshLab exactly (the plugin ABI is the C++ classes).
version=$(dpkg-query -W -f='${source:Version}' meshlab)
upstream=${version%-*}      # 2020.09+dfsg1-2 -> 2020.09+dfsg1
upstream=${upstream#*:}
dest="$cache/meshlab-$upstream"
if [[ -f "$dest/.lot-complete" ]]; then
  echo "meshlab install-deps: MeshLab $version headers already in $dest"
  exit 0
fi

# A deb-src entry for bookworm main, on the mirror of the machine's Debian entry.
if ! apt-get source --print-uris -qq meshlab >/dev/null 2>&1; then
  mirror=""
  for f in /etc/apt/sources.list.d/*.sources; do
    [[ -f $f ]] || continue
    # the URIs of a deb822 stanza that serves bookworm (not -security)
    mirror=$(awk 'BEGIN{RS=""; FS="\n"} /Suites:[^\n]*bookworm( |$|\n)/ && /Types:[^\n]*deb/ {
                    for (i = 1; i <= NF; i++) if ($i ~ /^URIs:/) { sub(/^URIs:[ \t]*/, "", $i); split($i, u, " "); print u[1]; exit } }' "$f")
    [[ -n $mirror ]] && break
  done
  if [[ -z $mirror && -f /etc/apt/sources.list ]]; then
    mirror=$(awk '$1 == "deb" && $3 == "bookworm" { for (i = 2; i <= NF; i++) if ($i ~ /^[a-z]+:\/\//) { print $i; exit } }' /etc/apt/sources.list)
  fi
  mirror=${mirror:-http://deb.debian.org/debian}
  echo "meshlab install-deps: adding deb-src $mirror bookworm main"
  printf 'Types: deb-src\nURIs: %s\nSuites: bookworm\nComponents: main\nSigned-By: /usr/share/keyrings/debian-archive-keyring.gpg\n' \
    "$mirror" | "${sudo[@]}" tee /etc/apt/sources.list.d/lot-meshlab-src.sources >/dev/null
  updated=false
  apt_update
fi

work="$cache/download"
rm -rf "$work"
mkdir -p "$work"
(cd "$work" && apt-get source -qq --download-only "meshlab=$version")
dsc=$(ls "$work"/*.dsc)
# Unpack with Debian's patches applied, then keep only what a plugin build reads.
(cd "$work" && dpkg-source --no-check -x "$dsc" unpacked >/dev/null)
rm -rf "$dest"
mkdir -p "$dest"
for d in src/common vcglib; do
  if [[ -d "$work/unpacked/$d" ]]; then
    mkdir -p "$dest/$(dirname "$d")"
    cp -a "$work/unpacked/$d" "$dest/$d"
  fi
done
cp -a "$work/unpacked/debian" "$dest/debian"
cp -a "$work/unpacked/ML_VERSION" "$work/unpacked/LICENSE.txt" "$dest/" 2>/dev/null || true
[[ -f "$dest/src/common/interfaces.h" ]] || { echo "meshlab install-deps: no src/common/interfaces.h in the source package" >&2; exit 1; }
[[ -d "$dest/vcglib/vcg" ]] || { echo "meshlab install-deps: no vcglib/ in the source package" >&2; exit 1; }
echo "$version" > "$dest/.lot-complete"
rm -rf "$work"
echo "meshlab install-deps: MeshLab $version headers in $dest"
