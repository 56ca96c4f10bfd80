#!/usr/bin/env bash
# Issue 8: a resumed anisotropy run equals the uninterrupted one. The reduced
# configuration (8 spheroids, r = 1.25, strain 0.3) is killed with SIGKILL
# once a checkpoint exists, resumed, and its results (less the wall-clock
# ones) and orientation.csv, bodies.csv, body_averages.csv compared with an
# uninterrupted run's, byte for byte.
# usage: test_resume_anisotropy.sh SLURRY SOURCE_DIR WORK_DIR
set -euo pipefail
exec bash "$(dirname "$0")/resume_equals_uninterrupted.sh" "$1" "$3" "$2/studies/anisotropy.lua" \
  "orientation.csv bodies.csv body_averages.csv" \
  aspect=1.25 n=8 h=8.75e-6 strain=0.3 transient=0.1 seed=3 checkpoint_every=150 --threads 1 --quiet
