#!/usr/bin/env bash
# SIGTERM during a study that catches every run's error (pcall, as
# studies/stability.lua does) ends the study: exit status 143, summary
# "interrupted", and no run starts after the one interrupted (each later
# sim:run raises at once). Before, the pcall swallowed the interruption and
# the study went on to its next case.
# usage: test_interrupt_pcall.sh SLURRY SOURCE_DIR WORK_DIR
set -euo pipefail
slurry=$1
src=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
export OMP_NUM_THREADS=1
fail() { echo "FAIL: $*" >&2; exit 1; }
"$slurry" run "$src/tests/io/pcall_study.lua" --out "$work/out" 2> "$work/err" &
pid=$!
for _ in $(seq 1 600); do
  grep -q "running case 2" "$work/err" 2>/dev/null && break
  kill -0 "$pid" 2>/dev/null || fail "the study ended before it could be interrupted"
  sleep 0.02
done
kill -TERM $pid
rc=0; wait $pid || rc=$?
cat "$work/err"
[ $rc -eq 143 ] || fail "expected exit status 143 after SIGTERM, got $rc"
grep -q '"status": "interrupted"' "$work/out/summary.json" || fail "summary.json status is not interrupted"
grep -q "interrupted by SIGTERM (the script caught the interrupted run's error" "$work/err" \
  || fail "no message that the script caught the interruption"
last=$(grep -o 'running case [0-9]*' "$work/err" | tail -1 | cut -d' ' -f3)
[ "$last" -le 3 ] || fail "a run of case $last started after SIGTERM in case 2 or 3"
echo PASS
