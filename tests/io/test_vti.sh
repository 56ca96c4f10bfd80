#!/usr/bin/env bash
# Gridded fields (issue 9): tests/io/vti_study.lua writes .vti and .csv grids,
# read back and checked by tests/io/check_vti.py.
# usage: test_vti.sh SLURRY SOURCE_DIR WORK_DIR
set -euo pipefail
rm -rf "$3"
OMP_NUM_THREADS=1 "$1" run "$2/tests/io/vti_study.lua" --quiet --out "$3"
python3 "$2/tests/io/check_vti.py" "$3"
