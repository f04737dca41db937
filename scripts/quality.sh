#!/usr/bin/env bash
# Measures lot's mesh quality on every cloud of ../shared/data (the *_gt.ply truths are skipped)
# with the project's evaluator ../shared/tools/meshq.py, and writes bench/quality.md (the same
# columns as ../shared/ANCHORS.md, so lot can be shown beside the peers) and bench/quality.json.
#
# usage: scripts/quality.sh [--clouds a,b,c] [--small] [--keep-meshes DIR]
#   --clouds a,b,c   only these clouds (file names without .ply)
#   --small          skip the big clouds (more than 200,000 points: the raw bunny scans, igea_1M)
#   --keep-meshes D  keep lot's output meshes in D (default: a temporary folder, removed)
# environment:
#   LOT_BIN       use this lot binary instead of building one (cargo build --release --bin lot;
#                 CARGO_TARGET_DIR is respected)
#   MESHQ_VENV    the evaluator's venv (default ./.meshq-venv); created with setup.sh when missing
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

mkdir -p "$root/bench"
exec python3 "$root/scripts/quality.py" \
  --lot "$lot" --python "$venv/bin/python" --meshq "$tools/meshq.py" --data "$data" \
  --md "$root/bench/quality.md" --json "$root/bench/quality.json" "$@"
