#!/usr/bin/env bash
# Installs the Debian packages slurry builds with, only those missing.
# Idempotent: does nothing (not even apt-get update) when everything is there.
#   scripts/install-deps.sh            what building and testing need
#   scripts/install-deps.sh --reports  also python3-matplotlib, which draws the
#                                      PNG figures of reports/ (scripts/make_reports.py)
set -euo pipefail
packages=(cmake g++ make pkg-config git liblua5.4-dev libeigen3-dev libsundials-dev libgsl-dev
          libboost-test-dev)
if [ "${1:-}" = "--reports" ]; then packages+=(python3 python3-matplotlib); fi
missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "install-deps: installing ${missing[*]}" >&2
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends "${missing[@]}" >/dev/null
