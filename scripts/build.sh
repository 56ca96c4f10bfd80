#!/usr/bin/env bash
# Configures and builds slurry (Release) in build/ (or $SLURRY_BUILD_DIR).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${SLURRY_BUILD_DIR:-build}
generator=()
if command -v ninja >/dev/null 2>&1 && [ ! -f "$build/Makefile" ]; then generator=(-G Ninja); fi
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release "${generator[@]}" "$@" >/dev/null
cmake --build "$build" -j "$(nproc)"
