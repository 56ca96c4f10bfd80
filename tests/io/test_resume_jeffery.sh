#!/usr/bin/env bash
# Issue 5: a resumed Jeffery run equals the uninterrupted one, so that the
# long ones (3D at h = 0.1 mm, 2D at 0.05 mm) can span sessions. The 2D
# ellipse at h = 0.2 mm with imex (the preconditioner's two blocks, the
# solve's guess from the last step's accelerations) over 0.12 periods is
# killed with SIGKILL once a checkpoint exists, resumed, and its results
# (less the wall-clock ones) and orientation.csv compared with an
# uninterrupted run's, byte for byte.
# usage: test_resume_jeffery.sh SLURRY SOURCE_DIR WORK_DIR
set -euo pipefail
slurry=$1
src=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
export OMP_NUM_THREADS=1
fail() { echo "FAIL: $*" >&2; exit 1; }
args=(h=0.2e-3 periods=0.12 integrator=imex implicit_acoustic_factor=10 checkpoint_every=40 --threads 1 --quiet)
study=$src/studies/jeffery.lua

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

python3 - "$work/ref" "$work/kill" <<'PY'
import json, sys
a, b = sys.argv[1], sys.argv[2]
ra, rb = (json.load(open(f"{d}/summary.json"))["results"] for d in (a, b))
clock = {"wall_time_s"}
diff = [k for k in sorted(set(ra) | set(rb)) if k not in clock and ra.get(k) != rb.get(k)]
if diff:
    sys.exit("results differ: " + ", ".join(f"{k}: {ra.get(k)!r} vs {rb.get(k)!r}" for k in diff))
for name in ("orientation.csv",):
    if open(f"{a}/{name}", "rb").read() != open(f"{b}/{name}", "rb").read():
        sys.exit(f"{name} differs")
print(f"resumed run equals the uninterrupted one: {len(ra) - len(clock & set(ra))} results, orientation.csv; "
      f"steps {ra['steps']}, max angle error {ra['max_angle_error_deg']} deg")
PY
