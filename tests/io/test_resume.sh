#!/usr/bin/env bash
# Checkpoint and resume (issue 9), judged against an uninterrupted run of
# tests/io/resume_study.lua (results and every output file byte for byte):
#  1. SIGKILL after a checkpoint exists, then --resume;
#  2. SIGINT during the second run{}: exit status 130, the message, a final
#     checkpoint, summary "interrupted"; --resume replays the first run;
#  3. refusals: other parameters, a damaged file, another script.
# usage: test_resume.sh SLURRY SOURCE_DIR WORK_DIR
set -euo pipefail
slurry=$1
src=$2
work=$3
script=$src/tests/io/resume_study.lua
compare="python3 $src/tests/io/compare_runs.py"
files=(samples.csv final.vtu final_bodies.vtu 'snap/*')
rm -rf "$work"
mkdir -p "$work"
export OMP_NUM_THREADS=1
# A busy wait per sample gives the test time to interrupt the run (it changes no result).
args=(slow=0.03)
fail() { echo "FAIL: $*" >&2; exit 1; }
# (Runs to be signalled are started without this function: its subshell, not slurry, would get the signal.)
run() { "$slurry" run "$script" "${args[@]}" --quiet "$@"; }

# Waits until the checkpoint exists and `file` has at least `lines` lines, while the run is alive.
wait_for() {
  local pid=$1 checkpoint=$2 file=$3 lines=$4
  for _ in $(seq 1 600); do
    if [ -f "$checkpoint" ] && [ -f "$file" ] && [ "$(wc -l < "$file")" -ge "$lines" ]; then
      kill -0 "$pid" 2>/dev/null || fail "the run ended before it could be interrupted"
      return 0
    fi
    kill -0 "$pid" 2>/dev/null || fail "the run ended before a checkpoint appeared"
    sleep 0.02
  done
  fail "no checkpoint after 12 s"
}

echo "== uninterrupted run"
run --out "$work/ref"

echo "== 1. SIGKILL in the first run, resume"
"$slurry" run "$script" "${args[@]}" --quiet --out "$work/kill" &
pid=$!
wait_for $pid "$work/kill/checkpoint.slcp" "$work/kill/samples.csv" 8
kill -KILL $pid
rc=0; wait $pid || rc=$?
[ $rc -eq 137 ] || fail "expected the killed run's status 137, got $rc"
rows_at_kill=$(wc -l < "$work/kill/samples.csv")
run --resume "$work/kill/checkpoint.slcp"
$compare "$work/ref" "$work/kill" "${files[@]}"
echo "   (killed with $rows_at_kill CSV lines)"

echo "== 1b. a relative --out, resumed without --out (the command an interruption prints)"
# The checkpoint lists its CSV files by the paths the run wrote them at
# (relative here); the resumed run's output folder is the checkpoint's,
# absolute. Matched by path text, the files were reopened truncated and then
# cut back to their checkpointed length: the rows before the checkpoint
# turned into zero bytes.
pushd "$work" > /dev/null
"$slurry" run "$script" "${args[@]}" --quiet --out rel &
pid=$!
wait_for $pid rel/checkpoint.slcp rel/samples.csv 8
kill -KILL $pid
rc=0; wait $pid || rc=$?
[ $rc -eq 137 ] || fail "expected the killed run's status 137, got $rc"
run --resume rel/checkpoint.slcp
popd > /dev/null
$compare "$work/ref" "$work/rel" "${files[@]}"

echo "== 2. SIGINT in the second run, resume"
"$slurry" run "$script" "${args[@]}" --quiet --out "$work/int" 2> "$work/int.stderr" &
pid=$!
wait_for $pid "$work/int/checkpoint.slcp" "$work/int/samples.csv" 26
kill -INT $pid
rc=0; wait $pid || rc=$?
cat "$work/int.stderr"
[ $rc -eq 130 ] || fail "expected exit status 130 after SIGINT, got $rc"
grep -q "resume_study.lua:[0-9]*: interrupted by SIGINT at step [0-9]* of this run.*; checkpoint written to .*checkpoint.slcp; resume with: slurry run .*resume_study.lua slow=0.03 --resume" "$work/int.stderr" \
  || fail "the SIGINT message lacks the step, the checkpoint or the resume command"
grep -q '"status": "interrupted"' "$work/int/summary.json" || fail "summary.json status is not interrupted"
run --resume "$work/int/checkpoint.slcp"
$compare "$work/ref" "$work/int" "${files[@]}"

echo "== 3. refusals"
expect_refusal() {
  local pattern=$1; shift
  local rc=0
  "$@" > "$work/refusal.out" 2>&1 || rc=$?
  [ $rc -eq 2 ] || { cat "$work/refusal.out"; fail "expected exit status 2, got $rc: $*"; }
  grep -q "$pattern" "$work/refusal.out" || { cat "$work/refusal.out"; fail "message lacks '$pattern'"; }
}
cp "$work/int/checkpoint.slcp" "$work/copy.slcp"
expect_refusal "the checkpoint was written with the parameters slow=0.03, this command gives slow=0.03 n=16; resume with the same parameters" \
  "$slurry" run "$script" slow=0.03 n=16 --resume "$work/copy.slcp"
head -c 5000 "$work/copy.slcp" > "$work/short.slcp"
expect_refusal "checkpoint .*short.slcp: .* payload bytes, the header announces .* (truncated or corrupt)" \
  "$slurry" run "$script" slow=0.03 --resume "$work/short.slcp"
expect_refusal "not a slurry checkpoint" "$slurry" run "$script" slow=0.03 --resume "$script"
cp "$script" "$work/other.lua"
expect_refusal "the checkpoint belongs to .*resume_study.lua, not .*other.lua" \
  "$slurry" run "$work/other.lua" slow=0.03 --resume "$work/copy.slcp"

echo "PASS"
