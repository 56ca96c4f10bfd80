#!/usr/bin/env bash
# A resumed run equals the uninterrupted one: STUDY is run to the end, then
# run again, killed with SIGKILL once a checkpoint exists and resumed; the
# results (less the wall-clock ones) and FILES (space-separated, in the output
# folder) are compared byte for byte. ARGS must include checkpoint_every.
# usage: resume_equals_uninterrupted.sh SLURRY WORK_DIR STUDY "FILES" ARGS...
set -euo pipefail
slurry=$1
work=$2
study=$3
files=$4
shift 4
args=("$@")
rm -rf "$work"
mkdir -p "$work"
export OMP_NUM_THREADS=1
fail() { echo "FAIL: $*" >&2; exit 1; }

echo "== uninterrupted run"
"$slurry" run "$study" "${args[@]}" --out "$work/ref"

echo "== SIGKILL after the first checkpoint, then --resume"
"$slurry" run "$study" "${args[@]}" --out "$work/kill" &
pid=$!
for _ in $(seq 1 3000); do
  [ -f "$work/kill/checkpoint.slcp" ] && break
  kill -0 $pid 2>/dev/null || fail "the run ended before a checkpoint appeared"
  sleep 0.02
done
[ -f "$work/kill/checkpoint.slcp" ] || fail "no checkpoint after 60 s"
kill -KILL $pid
rc=0; wait $pid || rc=$?
[ $rc -eq 137 ] || fail "expected the killed run's status 137, got $rc"
"$slurry" run "$study" "${args[@]}" --out "$work/kill" --resume "$work/kill/checkpoint.slcp"

python3 - "$work/ref" "$work/kill" $files <<'PY'
import json, sys
a, b, files = sys.argv[1], sys.argv[2], sys.argv[3:]
ra, rb = (json.load(open(f"{d}/summary.json"))["results"] for d in (a, b))
clock = {"wall_time_s", "particle_steps_per_s"}
diff = [k for k in sorted(set(ra) | set(rb)) if k not in clock and ra.get(k) != rb.get(k)]
if diff:
    sys.exit("results differ: " + ", ".join(f"{k}: {ra.get(k)!r} vs {rb.get(k)!r}" for k in diff))
for name in files:
    if open(f"{a}/{name}", "rb").read() != open(f"{b}/{name}", "rb").read():
        sys.exit(f"{name} differs")
print(f"resumed run equals the uninterrupted one: {len(ra) - len(clock & set(ra))} results, {', '.join(files)}")
PY
