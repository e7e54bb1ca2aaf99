#!/usr/bin/env bash
# The "Cut certificates" table of bench/README.md: at 4k points each exact row with and
# without the certificates (three interleaved pairs) and the plain method once; at 50k and
# 300k points at 8 x (and 50k at 4 x) with the certificates at any component size against
# the default (none past 16384 vertices). JSON lines of pcl_loops_bench with a "variant"
# field, to $OUT; summarize with python3 bench/cuts_table.py $OUT.
set -uo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
B="${BUILD_DIR:-build}/bench/pcl_loops_bench"
M="${MUG:-../shared/data/ycb/025_mug.ply}"
OUT="${OUT:-bench/results/cuts.jsonl}"
mkdir -p bench/results
run() {
  local variant=$1
  shift
  "$B" "$@" 2>/dev/null | sed "s/^{/{\"variant\":\"$variant\",/" | tee -a "$OUT"
}
for rep in 1 2 3; do
  for s in torus mug; do for f in 2 4 8; do
    run cuts --shape $s --mesh "$M" --points 4000 --factor $f
    run no_cuts --shape $s --mesh "$M" --points 4000 --factor $f --no-cut-certificates
    if [ $rep = 1 ]; then run plain --shape $s --mesh "$M" --points 4000 --factor $f --plain; fi
  done; done
done
for rep in 1 2; do
  for s in torus mug; do for f in 4 8; do
    run cuts_any_size --shape $s --mesh "$M" --points 50000 --factor $f --cut-max-vertices 100000000
    run default --shape $s --mesh "$M" --points 50000 --factor $f
  done; done
done
for s in torus mug; do
  run cuts_any_size --shape $s --mesh "$M" --points 300000 --factor 8 --cut-max-vertices 100000000
  run default --shape $s --mesh "$M" --points 300000 --factor 8
done
