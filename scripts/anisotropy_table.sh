#!/usr/bin/env bash
# Runs studies/anisotropy.lua for the three aspect ratios of the paper's
# Table 3 and copies each run's CSVs and summary into reports/data/anisotropy/
# (scripts/make_reports.py table3 turns them into reports/table3.md).
#   scripts/anisotropy_table.sh            reduced configuration (the committed data):
#                                          27 bodies, h = 8.75 um (d/4; dx 8.25 um, what fits the cell), strain 16,
#                                          ~5-8 min per aspect ratio on one thread
#   scripts/anisotropy_table.sh --full     the paper's: 180 bodies, h = 4 um (~290k
#                                          particles; days on 2 cores: see reports/table3.md)
#   scripts/anisotropy_table.sh --full-imex
#                                          the same with integrator=imex at FACTOR (default 30)
#                                          times the acoustic limit, the advective limit from
#                                          ADVECTIVE (default peculiar: the motion relative to
#                                          the shear; imposed: 0.25 h / v_ref, which held the
#                                          runs before December 2026 at 0.44x the step; see
#                                          --imex-dt) on THREADS (default 2) threads, STRAIN
#                                          (default 16) strain units, a checkpoint every 100
#                                          steps (out/anisotropy/<tag>/checkpoint.slcp; resume
#                                          with RESUME=1, below); ASPECTS default "1.0",
#                                          SEEDS "1"; TOL sets implicit_tolerance (default: the
#                                          study's 1e-8; 1e-6 moves the 27-body cell's result by
#                                          0.003 deg; the first 32 steps took 0.88x as long:
#                                          --tolerance, anisotropy_probe_tolerance).
#                                          ~1123 steps at strain 16; on an idle machine ~7.4 s per
#                                          step on 2 threads at 1e-8 (6.3-8.4 s; strain 6-9 of the
#                                          r = 1.5 strain-16 run; earlier runs that shared the
#                                          machine went at 8.6-9.6 s), so ~2.3 h per aspect ratio
#                                          (reports/table3.md; ADVECTIVE=imposed: 5.4 s, 2400
#                                          steps, ~3.6 h; FACTOR=60 TOL=1e-6: the force limit, not
#                                          the factor, then sets dt, ~0.00028 s: 963 steps, 2.03 h
#                                          at an idle machine's pace, r = 1.0; with the two-lane
#                                          passes on a machine 1.36x faster per operator application,
#                                          968 steps in 1.36 h, r = 1.25, seed 2: reports/table3.md)
#   scripts/anisotropy_table.sh --convergence
#                                          the reduced runs again on finer lattices (CELLS,
#                                          default "20 24" spacings across the cell instead
#                                          of 17), h/dx kept at the reduced runs' 1.061:
#                                          is sim - Jeffery resolution error or physics?
#                                          CONV_RUNS (default "1.5:2 1.25:2 1.0:1", aspect:seed)
#   scripts/anisotropy_table.sh --low-stiffness
#                                          the reduced (and dilute) runs at c0 = 0.0215 m/s,
#                                          K = rho0 c0^2 / (eta rate) = 42 instead of ~800
#                                          (Mach 0.2): the stiffness that made the 2D Jeffery
#                                          orbit most accurate (reports/jeffery.md).
#                                          LOWK_RUNS (default "reduced:1.5:2 reduced:1.25:2
#                                          dilute:1.5:2", configuration:aspect:seed)
#   scripts/anisotropy_table.sh --imex-dt
#                                          is the imex step converged in dt? 27 bodies at the
#                                          paper's h = 4 um (46.7k particles), strain 6, imex
#                                          with implicit_advective_speed=peculiar so that the
#                                          acoustic factor alone sets dt: DT_FACTORS (default
#                                          "13.33 30 60": dt 1.14e-4 s, the full imex runs'
#                                          step, 2.25x and 4.5x it), DT_RUNS (default "1.5:1",
#                                          aspect:seed); ~15, 12 and 8 min on one thread
#   scripts/anisotropy_table.sh --dilute-h4
#                                          the dilute control at the paper's resolution: 4 bodies in
#                                          the cell of --imex-dt's 27-body runs (n/phi kept, so the
#                                          cell and the first 4 bodies are those of the 27-body run
#                                          with the same seed), h = 4 um, imex at factor 30 with the
#                                          peculiar advective limit, strain window [2, STRAIN]
#                                          (default 6), one thread, ~14 min a run. Its sim - Jeffery
#                                          is the lattice bodies' own error at this resolution,
#                                          compared body by body with the 27-body run at factor 30
#                                          (reports/table3.md). DILUTE_RUNS (default "1.5:1 1.5:2",
#                                          aspect:seed)
#   scripts/anisotropy_table.sh --tolerance
#                                          is the solve's tolerance converged? --imex-dt's 27-body
#                                          run at factor 30 with implicit_tolerance from TOLERANCES
#                                          (default "1e-8 1e-7": the default, repeated with this
#                                          binary, and 10x looser, ~11% fewer applications);
#                                          TOL_RUNS (default "1.5:1", aspect:seed); ~14 min a run
#                                          on one thread
#   scripts/anisotropy_table.sh --force-limit
#                                          does the imex force limit's cap on the corrector's move
#                                          (implicit_force_displacement k, default 1/16) change the
#                                          result? --imex-dt's 27-body run (strain 6) at the
#                                          factor:k pairs of FL_RUNS (default "60:0.0625 60:0.25":
#                                          the full runs' factor, where the force limit set 74 of
#                                          245 steps here), side by side, one thread each, ~13-15
#                                          min; FL_ASPECTS (default "1.5:1", aspect:seed). FORCE_K
#                                          sets k for --full-imex
# SUFFIX (default empty) is appended to every run's tag (folder, log and data
# files), so that, say, a strain-16 run (SUFFIX=_g16) keeps a shorter run of
# the same aspect ratio and seed; RESUME=1 continues each run whose folder
# holds a checkpoint (--resume, the same parameters) instead of starting it
# again, appending to its log.
# SEEDS (default "1 2", the committed data) repeats every aspect ratio with
# other placements; ASPECTS (default "1.0 1.25 1.5") picks aspect ratios.
# DILUTE_ASPECTS (default "1.25 1.5"; "" for none) adds, per seed, a dilute
# control: the first 4 bodies of the same placement in the same cell and
# lattice (n/phi kept), where interactions are weak, so that what is left of
# sim - Jeffery is the lattice bodies' own error. The committed set (6 + 4
# runs) takes about an hour on a shared machine.
set -euo pipefail
: "${SUFFIX:=}" "${RESUME:=}"
cd "$(dirname "$0")/.."
build=${SLURRY_BUILD_DIR:-build}
config=reduced
params=(n=27 h=8.75e-6 strain=16)
if [ "${1:-}" = "--full" ]; then
  config=full
  params=(n=180 h=4e-6 strain=16)
elif [ "${1:-}" = "--full-imex" ]; then
  config=fullimex
  params=(n=180 h=4e-6 strain="${STRAIN:-16}" integrator=imex implicit_acoustic_factor="${FACTOR:-30}"
          implicit_advective_speed="${ADVECTIVE:-peculiar}" checkpoint_every=100)
  if [ -n "${TOL:-}" ]; then params+=(implicit_tolerance="$TOL"); fi
  if [ -n "${FORCE_K:-}" ]; then params+=(implicit_force_displacement="$FORCE_K"); fi
  threads=${THREADS:-2}
  : "${ASPECTS:=1.0}" "${SEEDS:=1}"
elif [ "${1:-}" = "--convergence" ]; then
  config=convergence
elif [ "${1:-}" = "--low-stiffness" ]; then
  config=lowk
elif [ "${1:-}" = "--imex-dt" ]; then
  config=imexdt
elif [ "${1:-}" = "--dilute-h4" ]; then
  config=diluteh4
elif [ "${1:-}" = "--tolerance" ]; then
  config=tol
elif [ "${1:-}" = "--force-limit" ]; then
  config=forcelim
elif [ $# -gt 0 ]; then
  echo "anisotropy_table: unknown argument $1 (only --full, --full-imex, --convergence, --low-stiffness, --imex-dt, --dilute-h4, --tolerance or --force-limit)" >&2
  exit 2
fi
dest=reports/data/anisotropy
mkdir -p "$dest" out/anisotropy
run() {  # tag aspect seed [params...]
  local tag=$1$SUFFIX r=$2 seed=$3
  shift 3
  local out="out/anisotropy/$tag"
  if [ -n "$RESUME" ] && [ -f "$out/checkpoint.slcp" ]; then
    echo "anisotropy_table: $tag resumed from $out/checkpoint.slcp" >> "out/anisotropy/$tag.log"
    OMP_NUM_THREADS=${threads:-1} "$build"/slurry run studies/anisotropy.lua aspect="$r" seed="$seed" "$@" \
      --threads "${threads:-1}" --out "$out" --resume "$out/checkpoint.slcp" 2>> "out/anisotropy/$tag.log"
  else
    OMP_NUM_THREADS=${threads:-1} "$build"/slurry run studies/anisotropy.lua aspect="$r" seed="$seed" "$@" \
      --threads "${threads:-1}" --out "$out" 2> "out/anisotropy/$tag.log"
  fi
  cp "$out/orientation.csv" "$dest/orientation_$tag.csv"
  cp "$out/body_averages.csv" "$dest/body_averages_$tag.csv"
  cp "$out/summary.json" "$dest/summary_$tag.json"
  echo "anisotropy_table: $tag done"
}
if [ "$config" = lowk ]; then
  for run_spec in ${LOWK_RUNS:-reduced:1.5:2 reduced:1.25:2 dilute:1.5:2}; do
    IFS=: read -r kind r seed <<< "$run_spec"
    n=27 phi=0.22
    [ "$kind" = dilute ] && n=4 phi=0.032592592592592592
    run "lowk${kind}_r${r}_s${seed}" "$r" "$seed" n=$n phi=$phi h=8.75e-6 strain=16 sound_speed=0.0215
  done
  exit 0
fi
if [ "$config" = imexdt ]; then
  for run_spec in ${DT_RUNS:-1.5:1}; do
    r=${run_spec%%:*} seed=${run_spec##*:}
    for f in ${DT_FACTORS:-13.33 30 60}; do
      run "imexdt_f${f}_r${r}_s${seed}" "$r" "$seed" n=27 h=4e-6 strain=6 integrator=imex \
        implicit_acoustic_factor="$f" implicit_advective_speed=peculiar
    done
  done
  exit 0
fi
if [ "$config" = forcelim ]; then
  # factor:k pairs side by side, one thread each (--imex-dt's cell and window),
  # a progress line every step (each names the limit of the next step; the
  # logs go to $dest/log_<tag>.txt, which the report counts).
  pids=() tags=()
  for run_spec in ${FL_RUNS:-60:0.0625 60:0.25}; do
    f=${run_spec%%:*} k=${run_spec##*:}
    for rs in ${FL_ASPECTS:-1.5:1}; do
      r=${rs%%:*} seed=${rs##*:}
      tags+=("forcelim_f${f}_k${k}_r${r}_s${seed}$SUFFIX")
      SLURRY_PROGRESS_SECONDS=0 run "forcelim_f${f}_k${k}_r${r}_s${seed}" "$r" "$seed" n=27 h=4e-6 strain=6 \
        integrator=imex implicit_acoustic_factor="$f" implicit_advective_speed=peculiar \
        implicit_force_displacement="$k" &
      pids+=($!)
    done
  done
  status=0
  for p in "${pids[@]}"; do wait "$p" || status=1; done
  for t in "${tags[@]}"; do cp "out/anisotropy/$t.log" "$dest/log_$t.txt"; done
  exit $status
fi
if [ "$config" = tol ]; then
  for run_spec in ${TOL_RUNS:-1.5:1}; do
    r=${run_spec%%:*} seed=${run_spec##*:}
    for tol in ${TOLERANCES:-1e-8 1e-7}; do
      run "tol_t${tol}_r${r}_s${seed}" "$r" "$seed" n=27 h=4e-6 strain=6 integrator=imex \
        implicit_acoustic_factor=30 implicit_advective_speed=peculiar implicit_tolerance="$tol"
    done
  done
  exit 0
fi
if [ "$config" = diluteh4 ]; then
  for run_spec in ${DILUTE_RUNS:-1.5:1 1.5:2}; do
    r=${run_spec%%:*} seed=${run_spec##*:}
    run "diluteh4_r${r}_s${seed}" "$r" "$seed" n=4 phi=0.032592592592592592 h=4e-6 strain="${STRAIN:-6}" \
      integrator=imex implicit_acoustic_factor=30 implicit_advective_speed=peculiar
  done
  exit 0
fi
if [ "$config" = convergence ]; then
  # The reduced cell: L = (27 (pi/6) d^3 / 0.22)^(1/3) with d = 35 um; the reduced
  # lattice has 17 spacings across it and h = 8.75 um, so h/dx = 8.75 um / (L/17).
  for cells in ${CELLS:-20 24}; do
    read -r dx h < <(awk -v c="$cells" 'BEGIN { pi = atan2(0, -1); d = 35e-6;
      L = (27 * pi / 6 * d^3 / 0.22)^(1 / 3); dx = L / c;
      printf "%.15g %.15g\n", dx, dx * 8.75e-6 / (L / 17) }')
    for run_spec in ${CONV_RUNS:-1.5:2 1.25:2 1.0:1}; do
      r=${run_spec%%:*} seed=${run_spec##*:}
      run "conv_c${cells}_r${r}_s${seed}" "$r" "$seed" n=27 strain=16 h="$h" dx="$dx"
    done
  done
  exit 0
fi
for seed in ${SEEDS:-1 2}; do
  for r in ${ASPECTS:-1.0 1.25 1.5}; do
    run "${config}_r${r}_s${seed}" "$r" "$seed" "${params[@]}"
  done
done
# The dilute control: 4 bodies at phi 0.22 * 4 / 27 (same cell) in the reduced lattice.
if [ "$config" = reduced ]; then
  for seed in ${SEEDS:-1 2}; do
    for r in ${DILUTE_ASPECTS-1.25 1.5}; do
      run "dilute_r${r}_s${seed}" "$r" "$seed" n=4 phi=0.032592592592592592 h=8.75e-6 strain=16
    done
  done
fi
