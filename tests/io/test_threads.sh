#!/usr/bin/env bash
# Determinism across thread counts (README "Determinism"): the checkpoint
# study (a sheared cell with a body, shifting, two runs) with 1 and 2
# OpenMP threads gives byte-identical results, CSV and snapshots.
# usage: test_threads.sh SLURRY SOURCE_DIR WORK_DIR
set -euo pipefail
slurry=$1
src=$2
work=$3
rm -rf "$work"
script=$src/tests/io/resume_study.lua
# Passive waiting: on a loaded machine spinning OpenMP threads slow a 2-thread run 20-fold.
export OMP_WAIT_POLICY=passive
OMP_NUM_THREADS=1 "$slurry" run "$script" --quiet --out "$work/t1"
OMP_NUM_THREADS=2 "$slurry" run "$script" --quiet --out "$work/t2"
grep -q '"threads": 2' "$work/t2/summary.json" || { echo "FAIL: the second run did not use 2 threads"; exit 1; }
python3 "$src/tests/io/compare_runs.py" "$work/t1" "$work/t2" samples.csv final.vtu final_bodies.vtu 'snap/*'
