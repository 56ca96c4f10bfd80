#!/usr/bin/env bash
# Progress on stderr (issue 9): plain periodic lines when stderr is not a
# terminal (SLURRY_PROGRESS_SECONDS=0: every step), a line rewritten with \r
# on a terminal (faked with script(1) where it exists), nothing with --quiet.
# usage: test_progress.sh SLURRY SOURCE_DIR WORK_DIR
set -euo pipefail
slurry=$1
src=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
export OMP_NUM_THREADS=1
script=$src/tests/io/resume_study.lua
fail() { echo "FAIL: $*" >&2; exit 1; }
SLURRY_PROGRESS_SECONDS=0 "$slurry" run "$script" checkpoint_steps=0 --out "$work/log" 2> "$work/log.err"
grep -Eq '^slurry: run +[0-9.]+%  t = [0-9.e-]+ of 0.1 s  step [0-9]+  [0-9.e+]+ steps/s  ETA [0-9]+:[0-9]{2}:[0-9]{2}  \(last [0-9]+: [0-9.e+-]+ s/step\)  dt [0-9.e+-]+ s \((acoustic|viscous|force) limit\)$' "$work/log.err" \
  || { head "$work/log.err"; fail "no plain progress line (with the step and the limit that sets it)"; }
grep -q 'run 100.0%  t = 0.15 of 0.15 s' "$work/log.err" || fail "no final progress line of the second run"
# imex: the solver's operator applications per step since the last line too.
SLURRY_PROGRESS_SECONDS=0 "$slurry" run "$script" checkpoint_steps=0 strain=0.05 integrator=imex --out "$work/imex" 2> "$work/imex.err"
# The step's limit is imex's: the relaxed acoustic one, the advective one or the force limit.
grep -Eq '^slurry: run .*ETA [0-9:]+  \(last [0-9]+: [0-9.e+-]+ s/step, [0-9.]+ applications/step\)  dt [0-9.e+-]+ s \((acoustic x factor|advective|force) limit\)$' "$work/imex.err" \
  || { head "$work/imex.err"; fail "no applications per step or imex limit in an imex run's progress line"; }
if grep -q $'\r' "$work/log.err"; then fail "carriage return in a log that is not a terminal"; fi
# The default interval (20 s) prints nothing in this one-second run.
"$slurry" run "$script" checkpoint_steps=0 --out "$work/default" 2> "$work/default.err"
if grep -q 'slurry: run ' "$work/default.err"; then fail "progress line before the 20 s interval"; fi
SLURRY_PROGRESS_SECONDS=0 "$slurry" run "$script" checkpoint_steps=0 --quiet --out "$work/quiet" 2> "$work/quiet.err"
[ ! -s "$work/quiet.err" ] || { cat "$work/quiet.err"; fail "--quiet printed something"; }
if command -v script >/dev/null 2>&1; then
  SLURRY_PROGRESS_SECONDS=0 script -qec "$slurry run $script checkpoint_steps=0 --out $work/tty" /dev/null > "$work/tty.out"
  grep -q $'\r''run .*steps/s  ETA' "$work/tty.out" || { head -c 600 "$work/tty.out"; fail "no \\r progress line on a terminal"; }
fi
echo PASS
