#!/usr/bin/env bash
# README command 2: install what is missing, build, run the CI test suite
# (CTest label "ci"). Long verification runs have the label "long":
#   (cd build && ctest -L long)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
build=${SLURRY_BUILD_DIR:-build}
cd "$build"
# Tests run side by side, one OpenMP thread each: oversubscribed OpenMP
# barriers slow a test by 5-40x (measured). Tests that check thread-count
# independence set their own thread counts.
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}
ctest -L ci -j "$(nproc)" --output-on-failure --timeout 900
