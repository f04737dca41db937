#!/usr/bin/env bash
# ctest meshlab_<cloud>: meshlabserver (under xvfb-run) applies lot.mlx to CLOUD; the saved mesh
# must have the `lot` CLI's triangles on the same cloud, and OpenMesh must accept every face.
#
#   meshlab_cloud.sh PREFIX CHECKER LOT_CLI LOT_MLX CLOUD WORKDIR
#
# PREFIX is the private MeshLab prefix built next to the plugin (PREFIX/bin/meshlabserver, its
# plugins under PREFIX/lib/<arch>/meshlab/plugins). Prints "N passed, M failed".
set -euo pipefail
prefix=$1 checker=$2 cli=$3 mlx=$4 cloud=$5 work=$6
name=$(basename "$cloud" .ply)
if [[ ! -f $cloud ]]; then
  echo "meshlab: $cloud is absent: SKIPPED"
  exit 0
fi
mkdir -p "$work"
rm -f "$work/$name".*

"$cli" "$cloud" -o "$work/$name.cli.ply" --json -q > "$work/$name.cli.json"
expected=$(sed -n 's/.*"triangles":\([0-9]*\).*/\1/p' "$work/$name.cli.json")
echo "meshlab: lot CLI: $expected triangles on $name"

start=$(date +%s.%N)
set +e
timeout 600 xvfb-run -a -s "-screen 0 1024x768x24" "$prefix/bin/meshlabserver" \
  -i "$cloud" -o "$work/$name.meshlab.ply" -s "$mlx" > "$work/$name.meshlab.log" 2>&1
rc=$?
set -e
end=$(date +%s.%N)
grep -E "^LOG:|saved as|Problem|rror|ssert" "$work/$name.meshlab.log" || true
echo "meshlab: meshlabserver exited $rc after $(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.1f", b - a }') s"
if ((rc != 0)); then
  echo "FAILED: meshlabserver exited $rc; its log:"
  cat "$work/$name.meshlab.log"
  echo "meshlab: 0 passed, 1 failed"
  exit 1
fi
# meshlabserver exits 0 even when saving fails: the file is the proof
if [[ ! -s $work/$name.meshlab.ply ]]; then
  echo "FAILED: meshlabserver exited 0 but saved no $work/$name.meshlab.ply; its log:"
  cat "$work/$name.meshlab.log"
  echo "meshlab: 0 passed, 1 failed"
  exit 1
fi
saved=$(sed -n 's/.*saved as .* ([0-9]* vn \([0-9]*\) fn).*/\1/p' "$work/$name.meshlab.log")
if [[ $saved != "$expected" ]]; then
  echo "FAILED: meshlabserver reports ${saved:-no} faces saved, the lot CLI made $expected"
  echo "meshlab: 0 passed, 1 failed"
  exit 1
fi
exec "$checker" mesh "$cloud" "$work/$name.cli.ply" "$work/$name.meshlab.ply"
