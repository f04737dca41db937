#!/usr/bin/env bash
# ctest meshlab_<cloud>: meshlabserver (under xvfb-run) applies lot.mlx to CLOUD; the saved mesh
# must have the `lot` CLI's triangles on the same cloud, and OpenMesh must accept every face.
#
#   meshlab_cloud.sh PREFIX CHECKER LOT_CLI LOT_MLX CLOUD WORKDIR [--denoise]
#
# PREFIX is the private MeshLab prefix built next to the plugin (PREFIX/bin/meshlabserver, its
# plugins under PREFIX/lib/<arch>/meshlab/plugins). --denoise turns "Denoise raw scans" on in a
# copy of LOT_MLX, compares with `lot --denoise`, and wants the outliers and thinned points in
# the filter's log. Prints "N passed, M failed".
set -euo pipefail
prefix=$1 checker=$2 cli=$3 mlx=$4 cloud=$5 work=$6 denoise=${7:-}
name=$(basename "$cloud" .ply)
if [[ ! -f $cloud ]]; then
  echo "meshlab: $cloud is absent: SKIPPED"
  exit 0
fi
mkdir -p "$work"
flags=()
if [[ $denoise == --denoise ]]; then
  name=$name.denoise
  flags=(--denoise)
  rm -f "$work/$name".*
  grep -q 'value="false" name="denoise"' "$mlx" || { echo "FAILED: $mlx has no denoise parameter off"; exit 1; }
  sed 's/value="false" name="denoise"/value="true" name="denoise"/' "$mlx" > "$work/$name.mlx"
  mlx=$work/$name.mlx
elif [[ -n $denoise ]]; then
  echo "meshlab_cloud.sh: unknown option $denoise" >&2
  exit 2
else
  rm -f "$work/$name".*
fi

"$cli" "$cloud" -o "$work/$name.cli.ply" --json -q "${flags[@]}" > "$work/$name.cli.json"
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
if ((${#flags[@]})); then
  outliers=$(sed -n 's/.*"outliers":\([0-9]*\).*/\1/p' "$work/$name.cli.json")
  thinned=$(sed -n 's/.*"thinned_points":\([0-9]*\).*/\1/p' "$work/$name.cli.json")
  if ! grep -q "unused, $outliers outliers, $thinned thinned)" "$work/$name.meshlab.log"; then
    echo "FAILED: the filter's log lacks \"$outliers outliers, $thinned thinned\" (lot --denoise)"
    echo "meshlab: 0 passed, 1 failed"
    exit 1
  fi
  echo "meshlab: denoise: $outliers outliers, $thinned thinned points, as lot --denoise"
fi
exec "$checker" mesh "$cloud" "$work/$name.cli.ply" "$work/$name.meshlab.ply"
