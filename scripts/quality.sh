#!/usr/bin/env bash
# Measures lot's mesh quality on every cloud of ../shared/data (the *_gt.ply truths are skipped)
# with the project's evaluator ../shared/tools/meshq.py, and writes bench/quality.md (the same
# columns as ../shared/ANCHORS.md, so lot can be shown beside the peers) and bench/quality.json.
# With --peers, the peers run on the same clouds and are judged the same way (truth included);
# that run writes bench/quality_peers.md and .json instead, so the lot-only re-measure that
# follows a change to lot does not drop the peers' rows.
#
# usage: scripts/quality.sh [--clouds a,b,c] [--small] [--keep-meshes DIR]
#                           [--peers lot,cgal,o3d,pml] [--timeout S] [--pml-max N]
#   --clouds a,b,c   only these clouds (file names without .ply)
#   --small          skip the big clouds (more than 200,000 points: the raw bunny scans, igea_1M)
#   --keep-meshes D  keep the output meshes in D (default: a temporary folder, removed)
#   --peers P        besides lot (which always runs): cgal = CGAL's advancing front, o3d = Open3D
#                    ball pivoting, pml = pymeshlab ball pivoting; run by bench/compare.py's runner
#                    (bench/peers.py, bench/cgal_afsr.cpp). Default: lot only
#   --timeout S      cap per peer run and per meshq run (default 600 s); a peer over it gets a row
#                    saying so
#   --pml-max N      skip pymeshlab above N points (default 200000: it grows quadratically)
# environment:
#   LOT_BIN       use this lot binary instead of building one (cargo build --release --bin lot;
#                 CARGO_TARGET_DIR is respected)
#   MESHQ_VENV    the evaluator's venv (default ./.meshq-venv); created with setup.sh when missing
#   PEERS_VENV    a venv with open3d and pymeshlab, for --peers o3d,pml (default: MESHQ_VENV's,
#                 which setup.sh gives both); created by bench/peers.sh when it lacks them
#   CGAL_AFSR     a built bench/cgal_afsr.cpp, for --peers cgal (default: compiled into
#                 $CARGO_TARGET_DIR/cgal/, as bench/compare.sh does; needs libcgal-dev, g++)
#   LOT_DATA_DIR  the clouds (default ../shared/data beside the clone)
#   MESHQ_TOOLS   folder holding meshq.py and setup.sh (default ../shared/tools beside the clone)
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
data=${LOT_DATA_DIR:-$root/../shared/data}
tools=${MESHQ_TOOLS:-$root/../shared/tools}
venv=${MESHQ_VENV:-$root/.meshq-venv}

[[ -f $tools/meshq.py ]] || { echo "quality: no meshq.py in $tools (set MESHQ_TOOLS)" >&2; exit 2; }
[[ -d $data ]] || { echo "quality: no data folder $data (set LOT_DATA_DIR)" >&2; exit 2; }

if [[ -n ${LOT_BIN:-} ]]; then
  lot=$LOT_BIN
else
  echo "quality: building lot (release)" >&2
  (cd "$root" && cargo build --release --quiet --bin lot)
  lot=${CARGO_TARGET_DIR:-$root/target}/release/lot
fi
[[ -x $lot ]] || { echo "quality: lot binary $lot is not executable" >&2; exit 2; }

if ! "$venv/bin/python" -c 'import numpy, scipy, plyfile, trimesh, open3d, pymeshlab' 2>/dev/null; then
  echo "quality: setting up the meshq venv in $venv" >&2
  "$tools/setup.sh" "$venv" >&2
fi

# the peers' prerequisites only when asked for, so a lot-only run needs neither CGAL nor a compiler
peers=lot
for ((i = 1; i <= $#; i++)); do
  case ${!i} in
    --peers) j=$((i + 1)); peers=${!j:-} ;;
    --peers=*) peers=${!i#--peers=} ;;
  esac
done
extra=()
source "$root/bench/peers.sh"
if [[ ,$peers, == *,cgal,* ]]; then
  cgal=$(cgal_afsr_bin quality "$root" "${CARGO_TARGET_DIR:-$root/target}")
  extra+=(--cgal "$cgal")
fi
if [[ ,$peers, == *,o3d,* || ,$peers, == *,pml,* ]]; then
  pvenv=${PEERS_VENV:-$venv}
  peers_venv quality "$pvenv"
  extra+=(--peers-python "$pvenv/bin/python")
fi

mkdir -p "$root/bench"
exec python3 "$root/scripts/quality.py" \
  --lot "$lot" --python "$venv/bin/python" --meshq "$tools/meshq.py" --data "$data" \
  --md "$root/bench/quality.md" --json "$root/bench/quality.json" \
  --peers-md "$root/bench/quality_peers.md" --peers-json "$root/bench/quality_peers.json" "${extra[@]}" "$@"
