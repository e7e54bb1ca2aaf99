#!/usr/bin/env bash
# ThreadSanitizer check of the parts that run on worker threads (the exact loop search's
# blocks and trees, the slice volumes): builds the library and four test programs with
# -fsanitize=thread into build-tsan and runs the tests that use several workers, and
# the worker pool's own test.
#   TSAN_BUILD_DIR  build directory (default: build-tsan); JOBS (default: nproc)
# Not part of .ci/run (about 5 minutes on 2 cores). Reports in libOpenNI2 (its own mutex
# use when PCL's io library loads it) are suppressed (scripts/tsan.supp); any other
# report fails the run.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
BUILD_DIR="${TSAN_BUILD_DIR:-build-tsan}"
JOBS="${JOBS:-$(nproc)}"
export TSAN_OPTIONS="suppressions=$ROOT/scripts/tsan.supp halt_on_error=1 exitcode=66 ${TSAN_OPTIONS:-}"

cmake -S "$ROOT" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS="-fsanitize=thread -O1" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=thread" \
  -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=thread" -DPCL_LOOPS_BUILD_BENCH=OFF "$@"
cmake --build "$BUILD_DIR" -j"$JOBS" --target test_shapes test_grasp_frames test_brute_force test_workers test_delaunay_blocks

"$BUILD_DIR/test/test_shapes" --gtest_filter='Shapes.ExactSearchMatchesPlainAndIsIndependentOfWorkers:Shapes.PerClassBoundsSkipRootsAndKeepTheBasisExact:Shapes.SparseLevelProbeKeepsTheBasisExact:Shapes.RelabelledCocyclesKeepTheBasisExactWithFewerRoots:Shapes.TorusMeridianAndInnerLongitude:Shapes.YcbMugHandleLoop'
"$BUILD_DIR/test/test_grasp_frames"
# (ThreadSanitizer cannot start threads in a child forked from a threaded process.)
"$BUILD_DIR/test/test_workers" --gtest_filter='-Workers.ForkedChildRunsWorkers'
"$BUILD_DIR/test/test_brute_force" --gtest_filter='BruteForce.RandomComplexesAgainstReference'
"$BUILD_DIR/test/test_delaunay_blocks" # slabs triangulated two at a time
echo "tsan: no ThreadSanitizer report"
