#!/usr/bin/env bash
# Whole-pipeline scaling of lot: uniform random points on a sphere and a torus (seeded, generated
# in-process by benches/scaling.rs) plus two real clouds, one process per cloud. Prints, per
# cloud: points/s of every stage and of the whole triangulation, wall time, peak RSS, bytes per
# point and the thread count; writes bench/scaling.md and bench/scaling.json.
#
# usage: bench/scaling.sh [--sizes 10k,100k,1M,3M,10M] [--shapes sphere,torus] [--no-files]
#                         [--threads T] [--timeout SECONDS] [--extra "SHAPE N"]... [--out PREFIX]
#   --sizes     point counts of the synthetic clouds (k/M suffixes allowed)
#   --shapes    synthetic shapes (sphere, torus)
#   --no-files  skip igea_1M_sampled and stanford_bunny_rawscans_362272
#   --threads   lot's worker threads (0 = all cores, the default)
#   --timeout   cap per cloud (default 900 s); a capped run is reported as such
#   --extra     one more synthetic cloud, e.g. --extra "sphere 10M" (repeatable; run last)
#   --out       output files PREFIX.md / PREFIX.json (default bench/scaling)
# environment: CARGO_TARGET_DIR is respected; SCALING_BIN: a built benches/scaling.rs to use; LOT_DATA_DIR (default ../shared/data beside the clone).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
data=${LOT_DATA_DIR:-$root/../shared/data}
sizes=10k,100k,1M,3M,10M shapes=sphere,torus files=1 threads=0 cap=900 out=$root/bench/scaling
extra=()
while [[ $# -gt 0 ]]; do
  case $1 in
    --sizes) sizes=$2; shift 2 ;;
    --shapes) shapes=$2; shift 2 ;;
    --no-files) files=0; shift ;;
    --threads) threads=$2; shift 2 ;;
    --timeout) cap=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --extra) extra+=("$2"); shift 2 ;;
    *) echo "scaling: unknown option $1 (see the header of $0)" >&2; exit 2 ;;
  esac
done

if [[ -n ${SCALING_BIN:-} ]]; then exe=$SCALING_BIN; else
echo "scaling: building benches/scaling.rs (cargo bench --no-run)" >&2
exe=$(cd "$root" && cargo bench --bench scaling --no-run --message-format=json 2>/dev/null |
      jq -r 'select(.reason=="compiler-artifact" and .target.name=="scaling" and .executable!=null) | .executable' | tail -1)
fi
[[ -x $exe ]] || { echo "scaling: build failed (run: cargo bench --bench scaling --no-run)" >&2; exit 1; }

jobs=()
IFS=, read -ra S <<<"$shapes"; IFS=, read -ra N <<<"$sizes"
for s in "${S[@]}"; do for n in "${N[@]}"; do jobs+=("$s $n"); done; done
if [[ $files == 1 ]]; then
  for f in igea_1M_sampled stanford_bunny_rawscans_362272; do jobs+=("$data/$f.ply"); done
fi
jobs+=("${extra[@]}")

load_start=$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo '?')
export SCALING_STARTED=$(date -Iseconds)
lines=$(mktemp)
trap 'rm -f "$lines"' EXIT
for j in "${jobs[@]}"; do
  echo "scaling: $j ..." >&2
  set +e
  # shellcheck disable=SC2086
  res=$(timeout -k 10 "$cap" "$exe" run $j --threads "$threads" 2>&1)
  rc=$?
  set -e
  line=$(grep '^SCALING ' <<<"$res" | tail -1 | cut -c9-)
  if [[ $rc -ne 0 || -z $line ]]; then
    why="exit $rc"; [[ $rc -eq 124 ]] && why="timeout after ${cap} s"
    line=$(jq -cn --arg name "$j" --arg why "$why" --arg tail "$(tail -c 300 <<<"$res")" \
           '{name: $name, failed: $why, output: $tail}')
  fi
  echo "$line" >>"$lines"
  jq -r 'if .failed then "  \(.name): FAILED (\(.failed))" else
    "  \(.name): \(.points) points, \(.threads) threads, \(.wall_s*1000|round/1000) s wall, \(.points_per_s|round) points/s, peak \((.peak_rss_bytes//0)/1048576|round) MB (\(.beyond_input_bytes_per_point//0|round) B/point beyond input)" end' <<<"$line" >&2
done

python3 - "$lines" "$out" "$threads" "$load_start" "$root" <<'PY'
import datetime, json, os, platform, re, subprocess, sys
lines, out, threads, load_start, root = sys.argv[1:6]
load_end = " ".join(open("/proc/loadavg").read().split()[:3])
rows = [json.loads(l) for l in open(lines) if l.strip()]
cpu = platform.machine()
try:
    cpu = re.search(r"^model name\s*:\s*(.+)$", open("/proc/cpuinfo").read(), re.M).group(1).strip()
except Exception:
    pass
def git(*a):
    p = subprocess.run(["git", "-C", root, *a], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True,
                       env=dict(os.environ, GIT_OPTIONAL_LOCKS="0"))
    return p.stdout.strip() if p.returncode == 0 else ""
commit = git("rev-parse", "--short", "HEAD") or "none"
dirty = " (+ uncommitted changes)" if git("status", "--porcelain", "--untracked-files=no") else ""
mem = next((l.split()[1] for l in open("/proc/meminfo") if l.startswith("MemTotal")), "0")
meta = dict(date=os.environ.get("SCALING_STARTED", "?"),
            finished=datetime.datetime.now().astimezone().isoformat(timespec="seconds"), cpu=cpu,
            nproc=os.cpu_count(), mem_gb=round(int(mem) / 2**20, 1), commit=commit + dirty, threads_param=threads,
            loadavg_start=load_start, loadavg_end=load_end)
# Pipeline order (the JSON map is sorted by name); stages the core adds later go at the end.
stages = [s for s in r.get("stage_order", [])] if (r := next((r for r in rows if "stage_order" in r), None)) else \
    ["validate", "grid", "neighbours", "duplicates", "growth", "holes", "finish"]
for r in rows:
    for s in r.get("stages", {}):
        if s not in stages:
            stages.append(s)
def rate(x):
    return "—" if x is None else ("%.2fM" % (x / 1e6) if x >= 1e6 else "%.0fk" % (x / 1e3))
head = ["cloud", "points", "threads", "wall s", "µs/point", "total pts/s"] + ["%s pts/s" % s for s in stages] + \
       ["peak RSS MB", "B/point (peak)", "B/point beyond input", "triangles", "loops"]
md = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
for r in rows:
    if "failed" in r:
        md.append("| %s | FAILED: %s |%s" % (r["name"], r["failed"], " — |" * (len(head) - 2)))
        continue
    pk = r.get("peak_rss_bytes")
    md.append("| " + " | ".join([r["name"], "{:,}".format(r["points"]), str(r["threads"]), "%.3f" % r["wall_s"],
        "%.2f" % (1e6 * r["stages_sum_s"] / r["points"]), rate(r["points_per_s"])] +
        [rate(r["stages"].get(s, {}).get("points_per_s")) for s in stages] +
        ["—" if pk is None else "%.0f" % (pk / 2**20), "—" if pk is None else "%.0f" % r["peak_bytes_per_point"],
         "—" if r.get("beyond_input_bytes_per_point") is None else "%.0f" % r["beyond_input_bytes_per_point"],
         "{:,}".format(r["triangles"]), str(r["boundary_loops"])]) + " |")
text = ("# lot scaling\n\n%s (finished %s); %s, %d cores, %.1f GB; commit %s; `--threads %s` (0 = all cores).\n"
        "Written by `bench/scaling.sh`. Times are `lot::triangulate` (the sum of `Summary::stage_times`; "
        "generation and file reading excluded); µs/point and total pts/s use that sum, wall s is the call's "
        "wall clock. Peak RSS is the process's high-water mark during the call (reset after the input was "
        "loaded); \"beyond input\" subtracts the RSS with the input in memory. Synthetic clouds: uniform "
        "random on the unit sphere / a torus (R 1, r 0.35), seed 1. Load average (1/5/15 min) %s at the "
        "start, %s at the end (a shared machine: other jobs inflate times).\n\n%s\n") % (
        meta["date"], meta["finished"], cpu, meta["nproc"], meta["mem_gb"], meta["commit"], threads, load_start, load_end,
        "\n".join(md))
open(out + ".md", "w").write(text)
json.dump({"meta": meta, "runs": rows}, open(out + ".json", "w"), indent=1)
print(text)
PY
