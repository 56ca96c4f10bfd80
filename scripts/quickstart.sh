#!/usr/bin/env bash
# README command 1: install what is missing, build (Release), run the default study.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
build=${SLURRY_BUILD_DIR:-build}
"$build"/slurry run studies/shear_cell.lua --out out/shear_cell "$@"
echo "quickstart: results in out/shear_cell/ (summary.json, profile.csv)"
