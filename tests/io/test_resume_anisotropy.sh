#!/usr/bin/env bash
# Issue 8: a resumed anisotropy run equals the uninterrupted one. The reduced
# configuration (8 spheroids, r = 1.25, strain 0.3) is killed with SIGKILL
# once a checkpoint exists, resumed, and its results (less the wall-clock
# ones) and orientation.csv compared with an uninterrupted run's, byte for byte.
# usage: test_resume_anisotropy.sh SLURRY SOURCE_DIR WORK_DIR
set -euo pipefail
slurry=$1
src=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
export OMP_NUM_THREADS=1
fail() { echo "FAIL: $*" >&2; exit 1; }
args=(aspect=1.25 n=8 h=8.75e-6 strain=0.3 transient=0.1 seed=3 checkpoint_every=150 --threads 1 --quiet)
study=$src/studies/anisotropy.lua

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
clock = {"wall_time_s", "particle_steps_per_s"}
diff = [k for k in sorted(set(ra) | set(rb)) if k not in clock and ra.get(k) != rb.get(k)]
if diff:
    sys.exit("results differ: " + ", ".join(f"{k}: {ra.get(k)!r} vs {rb.get(k)!r}" for k in diff))
for name in ("orientation.csv", "bodies.csv", "body_averages.csv"):
    if open(f"{a}/{name}", "rb").read() != open(f"{b}/{name}", "rb").read():
        sys.exit(f"{name} differs")
print(f"resumed run equals the uninterrupted one: {len(ra) - len(clock & set(ra))} results, 3 files; "
      f"phi_sim = {ra['phi_sim']}")
PY
