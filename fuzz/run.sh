#!/usr/bin/env bash
# Runs every fuzz target (or the ones named) for SECONDS each, one after the other, on one core.
#
#   fuzz/run.sh SECONDS [TARGET...]
#
# Targets: ply, ply_binary, text, obj (the readers) and triangulate (the library on arbitrary
# clouds and parameters). The committed seeds in fuzz/corpus/TARGET are read; what the fuzzer
# finds goes to fuzz/work/corpus/TARGET (not committed), crashes to fuzz/artifacts/TARGET, the
# full libFuzzer log to fuzz/work/logs/TARGET.log. The last lines print, per target, the
# executions, the edge coverage (`cov`), the features (`ft`) and the corpus size.
#
# cargo-fuzz needs unstable compiler flags (-Zsanitizer=address, the sancov passes). This script
# sets RUSTC_BOOTSTRAP=1, so the machine's stable toolchain builds the targets; no nightly is
# needed. It installs cargo-fuzz from crates.io when it is missing.
# A target that crashes stops early; the script goes on with the others and exits 1 at the end.
set -uo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
cd "$here"

if [[ $# -lt 1 || ! $1 =~ ^[0-9]+$ ]]; then
  echo "usage: fuzz/run.sh SECONDS [TARGET...]" >&2
  exit 2
fi
seconds=$1
shift
targets=("$@")
if ((${#targets[@]} == 0)); then targets=(ply ply_binary text obj triangulate); fi

if ! cargo fuzz --version >/dev/null 2>&1; then
  echo "fuzz: installing cargo-fuzz"
  cargo install --locked cargo-fuzz || exit 1
fi
export RUSTC_BOOTSTRAP=1
# Hang detection: no input of these sizes (<= 3000 points) may take more than this many seconds.
timeout_s=${FUZZ_TIMEOUT:-20}

RUSTC_BOOTSTRAP=1 cargo fuzz build || exit 1

mkdir -p work/logs
status=0
summary=()
for t in "${targets[@]}"; do
  mkdir -p "work/corpus/$t" "artifacts/$t"
  max_len=()
  if [[ $t == triangulate ]]; then max_len=(-max_len=36012); fi
  echo "== fuzz $t for ${seconds}s"
  cargo fuzz run "$t" "work/corpus/$t" "corpus/$t" -- \
    -max_total_time="$seconds" -timeout="$timeout_s" -rss_limit_mb=4096 -print_final_stats=1 \
    "${max_len[@]}" >"work/logs/$t.log" 2>&1
  rc=$?
  last=$(grep -E '^#[0-9]+' "work/logs/$t.log" | tail -1)
  execs=$(grep -oE 'stat::number_of_executed_units: *[0-9]+' "work/logs/$t.log" | grep -oE '[0-9]+$')
  if ((rc != 0)); then
    status=1
    summary+=("$t: FAILED (exit $rc), see fuzz/work/logs/$t.log and fuzz/artifacts/$t/; last: $last")
    tail -40 "work/logs/$t.log"
  else
    summary+=("$t: ${execs:-?} executions in ${seconds}s; $(sed -E 's/^#[0-9]+[[:space:]]+[A-Z]+[[:space:]]+//' <<<"$last")")
  fi
done
echo "== fuzz summary"
printf '%s\n' "${summary[@]}"
exit $status
