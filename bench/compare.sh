#!/usr/bin/env bash
# Side by side, in one run, on the same inputs: lot, CGAL's advancing front (defaults), Open3D's
# ball pivoting (normals estimated and oriented; radii 1.5/3/6 x mean spacing) and pymeshlab's
# ball pivoting (auto radius). Records time, peak RSS (/usr/bin/time -v) and the quality figures
# of ../shared/tools/meshq.py for each; writes bench/compare.md and bench/compare.json.
#
# usage: bench/compare.sh [--sizes 100k,1M] [--files igea_1M_sampled] [--peers lot,cgal,o3d,pml]
#                         [--timeout S] [--pml-max N] [--peer-max N] [--no-meshq] [--out PREFIX]
#   --sizes     uniform random sphere clouds to generate (seed 1, benches/scaling.rs `gen`)
#   --files     clouds of the data folder (names without .ply; "" for none)
#   --peers     which tools to run
#   --timeout   cap per reconstruction (default 600 s) and per meshq run
#   --pml-max   skip pymeshlab above this many points (default 200000: it grows quadratically,
#               ~39 s at 100k in ../shared/ANCHORS.md)
#   --peer-max  skip every peer but lot above this many points (default 3000000)
# environment:
#   PEERS_VENV   a venv with open3d and pymeshlab (default: bench/.venv, created with
#                python3 -m venv + pip install open3d pymeshlab when missing);
#                /work/meshq-venv-style venvs that have them are fine
#   MESHQ_VENV   meshq's venv (default: PEERS_VENV; must have numpy scipy plyfile trimesh)
#   MESHQ_TOOLS  folder with meshq.py (default ../shared/tools); LOT_DATA_DIR (default ../shared/data)
#   LOT_BIN      a lot binary instead of building one; CARGO_TARGET_DIR is respected
#   SCALING_BIN  a built benches/scaling.rs (the cloud generator) instead of building it
#   CGAL_AFSR    a built bench/cgal_afsr.cpp instead of compiling it (needs libcgal-dev, g++)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
target=${CARGO_TARGET_DIR:-$root/target}
data=${LOT_DATA_DIR:-$root/../shared/data}
tools=${MESHQ_TOOLS:-$root/../shared/tools}
venv=${PEERS_VENV:-$root/bench/.venv}
mq_venv=${MESHQ_VENV:-$venv}
work=${COMPARE_WORK:-$target/compare}
mkdir -p "$work"

source "$root/bench/peers.sh"
peers_venv compare "$venv"
"$mq_venv/bin/python" -c 'import numpy, scipy, plyfile, trimesh' 2>/dev/null ||
  { echo "compare: $mq_venv lacks meshq's packages (see $tools/README.md)" >&2; exit 2; }

if [[ -n ${LOT_BIN:-} ]]; then lot=$LOT_BIN; else
  echo "compare: building lot (release)" >&2
  (cd "$root" && cargo build --release --quiet --bin lot)
  lot=$target/release/lot
fi
if [[ -n ${SCALING_BIN:-} ]]; then gen=$SCALING_BIN; else
echo "compare: building the cloud generator (benches/scaling.rs)" >&2
gen=$(cd "$root" && cargo bench --bench scaling --no-run --message-format=json 2>/dev/null |
      jq -r 'select(.reason=="compiler-artifact" and .target.name=="scaling" and .executable!=null) | .executable' | tail -1)
fi
[[ -x $gen ]] || { echo "compare: cannot build benches/scaling.rs" >&2; exit 1; }
cgal=$(cgal_afsr_bin compare "$root" "$target")

exec python3 "$root/bench/compare.py" --lot "$lot" --gen "$gen" --cgal "$cgal" --peers-python "$venv/bin/python" \
  --meshq-python "$mq_venv/bin/python" --meshq "$tools/meshq.py" --data "$data" --work "$work" \
  --root "$root" "$@"
