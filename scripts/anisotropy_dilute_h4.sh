#!/usr/bin/env bash
# The dilute control at the paper's resolution (issue 8): 4 bodies in the cell of
# the 27-body dt study (n/phi kept, so the cell and the first 4 bodies are those of
# the 27-body runs with the same seed), h = 4 um, imex at factor 30 with the
# peculiar advective limit, strain window [2, STRAIN] (default 6), one thread.
# Its sim - Jeffery is the lattice bodies' own error at this resolution; the
# 27-body runs of scripts/anisotropy_table.sh --imex-dt (factor 30) are the
# concentrated runs it is compared with, body by body (reports/table3.md).
#   DILUTE_RUNS (default "1.5:1 1.5:2", aspect:seed)
# Kept apart from anisotropy_table.sh only because that script was running a
# long run when this was written (bash reads a script as it executes it).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${SLURRY_BUILD_DIR:-build}
dest=reports/data/anisotropy
mkdir -p "$dest" out/anisotropy
for run_spec in ${DILUTE_RUNS:-1.5:1 1.5:2}; do
  r=${run_spec%%:*} seed=${run_spec##*:}
  tag="diluteh4_r${r}_s${seed}"
  out="out/anisotropy/$tag"
  OMP_NUM_THREADS=1 "$build"/slurry run studies/anisotropy.lua aspect="$r" seed="$seed" n=4 phi=0.032592592592592592 \
    h=4e-6 strain="${STRAIN:-6}" integrator=imex implicit_acoustic_factor=30 implicit_advective_speed=peculiar \
    --threads 1 --out "$out" 2> "out/anisotropy/$tag.log"
  cp "$out/orientation.csv" "$dest/orientation_$tag.csv"
  cp "$out/body_averages.csv" "$dest/body_averages_$tag.csv"
  cp "$out/summary.json" "$dest/summary_$tag.json"
  echo "anisotropy_dilute_h4: $tag done"
done
