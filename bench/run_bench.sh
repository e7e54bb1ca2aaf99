#!/usr/bin/env bash
# Runs the benchmark tables of bench/README.md, one configuration per process (so the
# peak memory is its own), and appends JSON lines to $OUT (bench/results/loops.jsonl).
#   BUILD_DIR (default build), MUG (default ../shared/data/ycb/025_mug.ply),
#   SIZES (default "4000 50000 300000"), TIMEOUT per run in seconds (default 900),
#   PIPELINE (default 1; empty: skip the whole-pipeline row per size),
#   REPEAT (default 1): every configuration this many times (summarize.py takes the
#   fastest run of each).
set -uo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
BIN="${BUILD_DIR:-build}/bench/pcl_loops_bench"
MUG="${MUG:-../shared/data/ycb/025_mug.ply}"
SIZES="${SIZES:-4000 50000 300000}"
TIMEOUT="${TIMEOUT:-900}"
OUT="${OUT:-bench/results/loops.jsonl}"
REPEAT="${REPEAT:-1}"
mkdir -p bench/results
run() {
  local line
  if line=$(timeout "$TIMEOUT" "$BIN" "$@" 2>/dev/null); then
    echo "$line" | tee -a "$OUT"
  else
    echo "{\"args\":\"$*\",\"status\":\"timeout or failure after ${TIMEOUT}s\"}" | tee -a "$OUT"
  fi
}
for rep in $(seq 1 "$REPEAT"); do
for n in $SIZES; do
  if [ -n "${PIPELINE-1}" ]; then
    run --shape mug --mesh "$MUG" --points "$n" --factor 8 --hand franka_panda --min-loop-diameter 0.03
  fi
  for shape in torus mug; do
    run --shape "$shape" --mesh "$MUG" --points "$n" --cgal-only
    for f in 2 4 8; do
      run --shape "$shape" --mesh "$MUG" --points "$n" --factor "$f" --approximate
      run --shape "$shape" --mesh "$MUG" --points "$n" --factor "$f"
      if [ "$n" -le 4000 ]; then
        run --shape "$shape" --mesh "$MUG" --points "$n" --factor "$f" --plain
      fi
    done
  done
done
done
