#!/usr/bin/env bash
# ctest meshlab_errors: bad layers make the filter fail with lot's explanation, never crash
# meshlabserver, and save nothing: an empty layer, a layer that already has faces, a NaN vertex,
# 2 points. A layer with faces and "Create a new layer" on is triangulated into a new layer.
#
#   meshlab_errors.sh PREFIX CHECKER LOT_MLX WORKDIR
set -uo pipefail
prefix=$1 checker=$2 mlx=$3 work=$4
rm -rf "$work"
mkdir -p "$work"
"$checker" make-inputs "$work" > /dev/null || { echo "FAILED: make-inputs"; exit 1; }
sed 's/value="false" name="new_layer"/value="true" name="new_layer"/' "$mlx" > "$work/new_layer.mlx"

passed=0 failed=0
run() {  # NAME INPUT SCRIPT: runs meshlabserver, leaves $rc and $work/NAME.log
  local name=$1 input=$2 script=$3
  timeout 300 xvfb-run -a -s "-screen 0 1024x768x24" "$prefix/bin/meshlabserver" \
    -i "$work/$input" -o "$work/$name.out.ply" -s "$script" > "$work/$name.log" 2>&1
  rc=$?
}
expect_failure() {  # NAME INPUT NEEDLE
  local name=$1 input=$2 needle=$3
  run "$name" "$input" "$mlx"
  local why=""
  if ((rc > 128 && rc != 255)); then why="meshlabserver crashed (exit $rc)"
  elif ((rc == 0)); then why="meshlabserver succeeded"
  elif ! grep -qF -- "$needle" "$work/$name.log"; then why="the log lacks \"$needle\""
  elif ! grep -q "Problem with filter: Surface Reconstruction: Local Optimum Triangulation" "$work/$name.log"; then why="the filter did not fail"
  elif [[ -e $work/$name.out.ply ]]; then why="a mesh was saved"
  fi
  if [[ -z $why ]]; then
    passed=$((passed + 1))
    echo "ok: $name: exit $rc, $(grep -F -- "$needle" "$work/$name.log" | head -1)"
  else
    failed=$((failed + 1))
    echo "FAILED: $name: $why; the log:"
    cat "$work/$name.log"
  fi
}

expect_failure empty empty.ply "has no vertices"
expect_failure faces faces.ply "already has 162 faces"
expect_failure nan nan.ply "point 17 has a non-finite z coordinate"
expect_failure two two.ply "too few"

run faces_new_layer faces.ply "$work/new_layer.mlx"
if ((rc == 0)) && grep -q "saved as .* (100 vn 162 fn)" "$work/faces_new_layer.log"; then
  passed=$((passed + 1))
  echo "ok: faces_new_layer: $(grep 'saved as' "$work/faces_new_layer.log")"
else
  failed=$((failed + 1))
  echo "FAILED: faces_new_layer: exit $rc, expected a new layer of 100 vertices and 162 faces; the log:"
  cat "$work/faces_new_layer.log"
fi

echo "meshlab_errors: $passed passed, $failed failed"
((failed == 0))
