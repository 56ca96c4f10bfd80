#!/usr/bin/env bash
# Reruns the studies behind reports/, copies their data into reports/data/ and
# regenerates the reports. Long: see each study for its run time.
#   scripts/regenerate_reports.sh [taylor_green ...]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh --reports
scripts/build.sh
build=${SLURRY_BUILD_DIR:-build}
mkdir -p reports/data
run_study() {  # name script [params...]
  local name=$1 script=$2
  shift 2
  "$build"/slurry run "$script" --out "out/report_$name" "$@"
  cp "out/report_$name/$name.csv" "reports/data/$name.csv"
  cp "out/report_$name/summary.json" "reports/data/${name}_summary.json"
}
if [ $# -eq 0 ]; then set -- taylor_green stability; fi
# The Jeffery report: one run of studies/jeffery.lua per resolution (h = dx),
# JEFFERY_H lists them (the paper's 0.2 0.1 0.05 mm; 0.05 takes hours).
jeffery() {
  mkdir -p reports/data/jeffery
  for h in ${JEFFERY_H:-0.2e-3 0.1e-3}; do
    "$build"/slurry run studies/jeffery.lua h="$h" --threads 1 --out "out/report_jeffery/h$h" --quiet
    cp "out/report_jeffery/h$h/orientation.csv" "reports/data/jeffery/orientation_h$h.csv"
    cp "out/report_jeffery/h$h/summary.json" "reports/data/jeffery/summary_h$h.json"
  done
}
# Table 3: the theory column (studies/table3_theory.lua, ~30 s) and the
# simulated one (scripts/anisotropy_table.sh: reduced configuration, ~20-30
# min for the three aspect ratios; ANISOTROPY_FULL=1 for the paper's, days).
table3_theory() {
  "$build"/slurry run studies/table3_theory.lua --threads 1 --out out/report_table3_theory --quiet
  cp out/report_table3_theory/summary.json reports/data/table3_theory_summary.json
}
anisotropy() {
  if [ -n "${ANISOTROPY_FULL:-}" ]; then scripts/anisotropy_table.sh --full; else scripts/anisotropy_table.sh; fi
}
for r in "$@"; do
  report=$r
  case $r in
    table3_theory) table3_theory; report=table3 ;;
    anisotropy) anisotropy; report=table3 ;;
    taylor_green) run_study taylor_green studies/taylor_green.lua resolutions=16,32,64,128 --threads 1 ;;
    jeffery) jeffery ;;
    stability) run_study stability studies/stability.lua --threads 1 --quiet ;;
    *) echo "regenerate_reports: unknown report $r" >&2; exit 2 ;;
  esac
  scripts/make_reports.py "$report"
done
