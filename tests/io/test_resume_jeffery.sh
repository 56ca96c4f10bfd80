#!/usr/bin/env bash
# Issue 5: a resumed Jeffery run equals the uninterrupted one, so that the
# long ones (3D at h = 0.1 mm, 2D at 0.05 mm) can span sessions. The 2D
# ellipse at h = 0.2 mm with imex (the preconditioner's two blocks, the
# solve's guess from the last step's accelerations) over 0.12 periods is
# killed with SIGKILL once a checkpoint exists, resumed, and its results
# (less the wall-clock ones) and orientation.csv compared with an
# uninterrupted run's, byte for byte.
# usage: test_resume_jeffery.sh SLURRY SOURCE_DIR WORK_DIR
set -euo pipefail
exec bash "$(dirname "$0")/resume_equals_uninterrupted.sh" "$1" "$3" "$2/studies/jeffery.lua" "orientation.csv" \
  h=0.2e-3 periods=0.12 integrator=imex implicit_acoustic_factor=10 checkpoint_every=40 --threads 1 --quiet
