#!/usr/bin/env bash
# Snapshots (issue 9): tests/io/vtu_study.lua writes .vtu/.pvd files, read
# back and checked by tests/io/check_vtu.py.
# usage: test_vtu.sh SLURRY SOURCE_DIR WORK_DIR
set -euo pipefail
rm -rf "$3"
OMP_NUM_THREADS=1 "$1" run "$2/tests/io/vtu_study.lua" --quiet --out "$3"
python3 "$2/tests/io/check_vtu.py" "$3"
