#!/usr/bin/env bash
# Reruns the studies behind reports/, copies their data into reports/data/ and
# regenerates the reports. Long: see each study for its run time.
#   scripts/regenerate_reports.sh [taylor_green ...]
set -euo pipefail
cd "$(dirname "$0")/.."
# SLURRY_BIN_DIR: run an already built slurry from there (no install, no build).
if [ -n "${SLURRY_BIN_DIR:-}" ]; then
  build=$SLURRY_BIN_DIR
else
  scripts/install-deps.sh --reports
  scripts/build.sh
  build=${SLURRY_BUILD_DIR:-build}
fi
mkdir -p reports/data
# Waits until fewer than $1 of this shell's background jobs are running.
wait_for_slot() {
  while [ "$(jobs -rp | wc -l)" -ge "$1" ]; do sleep 2; done
}
run_study() {  # name script [params...]
  local name=$1 script=$2
  shift 2
  "$build"/slurry run "$script" --out "out/report_$name" "$@"
  cp "out/report_$name/$name.csv" "reports/data/$name.csv"
  cp "out/report_$name/summary.json" "reports/data/${name}_summary.json"
}
if [ $# -eq 0 ]; then set -- taylor_green stability; fi
# One studies/jeffery.lua run into out/<out>, its orientation.csv and
# summary.json copied to <dir> as orientation_<tag>.csv, summary_<tag>.json.
jeffery_run() {  # out dir tag [params...]
  local out=$1 dir=$2 tag=$3
  shift 3
  "$build"/slurry run studies/jeffery.lua "$@" --threads 1 --out "$out" --quiet
  cp "$out/orientation.csv" "$dir/orientation_$tag.csv"
  cp "$out/summary.json" "$dir/summary_$tag.json"
}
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
# The main table's runs from starts jittered by 1% of dx: JEFFERY_JITTER_RUNS
# lists h:seed (h = 0.2 mm: ~20 s each; 0.1 mm: ~5 min; 0.05 mm: ~1.7 h).
jeffery_jitter() {
  local dir=reports/data/jeffery/jitter
  mkdir -p "$dir"
  for spec in ${JEFFERY_JITTER_RUNS:-0.2e-3:1 0.2e-3:2 0.2e-3:3 0.2e-3:4 0.1e-3:1 0.1e-3:2 0.1e-3:3 0.1e-3:4 0.1e-3:5}; do
    local h=${spec%%:*} seed=${spec##*:} out
    out=out/report_jeffery_jitter/h${h}_s$seed
    "$build"/slurry run studies/jeffery.lua h="$h" jitter=0.01 seed="$seed" --threads 1 --out "$out" --quiet
    cp "$out/orientation.csv" "$dir/orientation_h${h}_s$seed.csv"
    cp "$out/summary.json" "$dir/summary_h${h}_s$seed.json"
  done
}
# Explicit against imex on the Jeffery scene at a slurry's real density
# (Re = 0.0042, rho0 = 994 kg/m^3: no density scaling). JEFFERY_INTEGRATOR_RUNS
# lists h:periods:runs (0.55 periods give t90 and the half period; the
# explicit run at h = 0.1 mm over 0.3 periods takes ~30 min on one core).
# explicit08 repeats the explicit run at dt_safety 0.8: the scatter of a
# measure under a change that should not matter.
jeffery_integrators() {
  local dir=reports/data/jeffery/integrators
  mkdir -p "$dir"
  local -A params=([explicit]=integrator=explicit [explicit08]=integrator=explicit,dt_safety=0.8
                   [imex10]=integrator=imex,implicit_acoustic_factor=10
                   [imex30]=integrator=imex,implicit_acoustic_factor=30)
  for spec in ${JEFFERY_INTEGRATOR_RUNS:-0.2e-3:0.55:explicit,explicit08,imex10,imex30 0.1e-3:0.3:explicit,imex10,imex30}; do
    local h periods tags
    IFS=: read -r h periods tags <<< "$spec"
    for tag in ${tags//,/ }; do
      local p=${params[$tag]} out=out/report_jeffery_integrators/${tag}_h$h
      # shellcheck disable=SC2086
      "$build"/slurry run studies/jeffery.lua h="$h" Re=0.0042 periods="$periods" ${p//,/ } \
        --threads 1 --out "$out" --quiet
      cp "$out/orientation.csv" "$dir/orientation_${tag}_h$h.csv"
      cp "$out/summary.json" "$dir/summary_${tag}_h$h.json"
    done
  done
}
# The Jeffery orbit against the artificial sound speed c0 (h = 0.2 mm unless
# given, 0.55 periods): at the paper's density scaling (Re = 0.1, explicit; c0 = 0 is the
# automatic one) and at the real density (Re = 0.0042, imex with the acoustic
# factor scaled with c0 so that dt stays 4.7e-5 s, below the 250x threshold).
# JEFFERY_SOUND_RUNS lists Re:c0:acoustic_factor[:h] (factor 0: explicit; h
# default 0.2e-3; the h = 0.1 mm run takes ~10 min on one core).
jeffery_sound_speed() {
  local dir=reports/data/jeffery/sound_speed
  mkdir -p "$dir"
  for spec in ${JEFFERY_SOUND_RUNS:-0.1:0:0 0.1:4.75:0 0.1:9.5:0 0.1:19:0 0.1:47.5:0 0.0042:1.2:1.25 0.0042:1.95:2 0.0042:2.8:3 0.0042:4.75:5 0.0042:0:10 0.0042:19:20 0.0042:1.95:2:0.1e-3}; do
    local re c0 factor h p tag out
    IFS=: read -r re c0 factor h <<< "$spec"
    h=${h:-0.2e-3}
    p="integrator=explicit"
    [ "$factor" != 0 ] && p="integrator=imex implicit_acoustic_factor=$factor"
    tag="Re${re}_c${c0}"
    [ "$h" != 0.2e-3 ] && tag="${tag}_h$h"
    out=out/report_jeffery_sound_speed/$tag
    # shellcheck disable=SC2086
    "$build"/slurry run studies/jeffery.lua h="$h" Re="$re" sound_speed="$c0" periods=0.55 $p \
      --threads 1 --out "$out" --quiet
    cp "$out/orientation.csv" "$dir/orientation_$tag.csv"
    cp "$out/summary.json" "$dir/summary_$tag.json"
  done
}
# The best configuration found so far: the real density (no density scaling)
# and a low stiffness K = rho0 c0^2 / (eta rate) = 42 (c0 = 1.95 m/s), imex with
# acoustic factor 2 (dt 4.6e-5 s at h = 0.2 mm), one full period per h in
# JEFFERY_LOW_K_H (h = 0.1 mm: ~30 min on one core), then larger cells.
jeffery_low_stiffness() {
  local dir=reports/data/jeffery/low_stiffness
  mkdir -p "$dir"
  for h in ${JEFFERY_LOW_K_H:-0.2e-3 0.1e-3}; do
    local out=out/report_jeffery_low_stiffness/h$h
    "$build"/slurry run studies/jeffery.lua h="$h" Re=0.0042 sound_speed=1.95 integrator=imex \
      implicit_acoustic_factor=2 periods=1 --threads 1 --out "$out" --quiet
    cp "$out/orientation.csv" "$dir/orientation_h$h.csv"
    cp "$out/summary.json" "$dir/summary_h$h.json"
  done
  # Larger cells at h = 0.2 mm (JEFFERY_LOW_K_BOX): the periodic images' share
  # of the period error (c0 is kept, so K stays 42 and Mach grows with the cell).
  # 5, 7.4 and 9.8 mm are 25, 37 and 49 spacings: the centre L/2 falls on the
  # same lattice registry, so the lattice cuts the same ellipse (23 particles);
  # 7.6 mm (38 spacings) re-cuts it (20 particles) and shows what that alone does.
  for L in ${JEFFERY_LOW_K_BOX:-7.4e-3 9.8e-3 7.6e-3}; do
    local out=out/report_jeffery_low_stiffness/h0.2e-3_L$L
    "$build"/slurry run studies/jeffery.lua h=0.2e-3 box="$L" Re=0.0042 sound_speed=1.95 integrator=imex \
      implicit_acoustic_factor=2 periods=1 --threads 1 --out "$out" --quiet
    cp "$out/orientation.csv" "$dir/orientation_h0.2e-3_L$L.csv"
    cp "$out/summary.json" "$dir/summary_h0.2e-3_L$L.json"
  done
}
# The low-stiffness configuration with one thing changed at a time (kernel,
# h/dx, shifting, viscous operator, dt, the imex acoustic factor, a start
# jittered by 1% of dx with four seeds; the automatic c0, K = 1000, likewise), one period
# each (~2 min at h = 0.2 mm, ~17 min at 0.1 mm, ~35 min at 0.1 mm with half
# the step, on one core). JEFFERY_LOW_K_VARIANTS lists
# tag:name=value,name=value; implicit_acoustic_factor is 2 and sound_speed
# 1.95 m/s unless given.
jeffery_low_stiffness_variants() {
  local dir=reports/data/jeffery/low_stiffness_variants
  mkdir -p "$dir"
  local w=kernel=wendland_c2
  # The automatic c0 (K = 1000) at the same dt (imex factor 10): the stiffness alone, from exact and jittered starts.
  local k1000=sound_speed=0,implicit_acoustic_factor=10
  for spec in ${JEFFERY_LOW_K_VARIANTS:-base:h=0.2e-3 wendland:h=0.2e-3,$w hdx1.3:h=0.26e-3,dx=0.2e-3 \
      noshift:h=0.2e-3,shifting=0 stress:h=0.2e-3,viscosity_model=stress_tensor \
      central:h=0.2e-3,viscosity_model=central dt0.89:h=0.2e-3,dt_safety=0.89 dt0.91:h=0.2e-3,dt_safety=0.91 \
      dthalf:h=0.2e-3,dt_safety=0.45 \
      dtquarter:h=0.2e-3,dt_safety=0.225 fac4:h=0.2e-3,implicit_acoustic_factor=4 \
      wendland_dthalf:h=0.2e-3,$w,dt_safety=0.45 wendland_dtquarter:h=0.2e-3,$w,dt_safety=0.225 \
      wendland_fac4:h=0.2e-3,$w,implicit_acoustic_factor=4 wendland_h0.1:h=0.1e-3,$w \
      wendland_h0.1_dthalf:h=0.1e-3,$w,dt_safety=0.45 \
      jitter_s1:h=0.2e-3,jitter=0.01,seed=1 jitter_s2:h=0.2e-3,jitter=0.01,seed=2 \
      jitter_s3:h=0.2e-3,jitter=0.01,seed=3 jitter_s4:h=0.2e-3,jitter=0.01,seed=4 \
      wendland_h0.1_jitter_s1:h=0.1e-3,$w,jitter=0.01,seed=1 wendland_h0.1_jitter_s2:h=0.1e-3,$w,jitter=0.01,seed=2 \
      k1000:h=0.2e-3,$k1000 k1000_jitter_s1:h=0.2e-3,$k1000,jitter=0.01,seed=1 \
      k1000_jitter_s2:h=0.2e-3,$k1000,jitter=0.01,seed=2 k1000_jitter_s3:h=0.2e-3,$k1000,jitter=0.01,seed=3 \
      k1000_jitter_s4:h=0.2e-3,$k1000,jitter=0.01,seed=4 \
      jitter_s5:h=0.2e-3,jitter=0.01,seed=5 jitter_s6:h=0.2e-3,jitter=0.01,seed=6 \
      jitter_s7:h=0.2e-3,jitter=0.01,seed=7 jitter_s8:h=0.2e-3,jitter=0.01,seed=8 \
      k1000_jitter_s5:h=0.2e-3,$k1000,jitter=0.01,seed=5 k1000_jitter_s6:h=0.2e-3,$k1000,jitter=0.01,seed=6 \
      k1000_jitter_s7:h=0.2e-3,$k1000,jitter=0.01,seed=7 k1000_jitter_s8:h=0.2e-3,$k1000,jitter=0.01,seed=8}; do
    local tag=${spec%%:*} params out
    params=${spec#*:}
    [[ ",$params," == *",implicit_acoustic_factor="* ]] || params="implicit_acoustic_factor=2,$params"
    [[ ",$params," == *",sound_speed="* ]] || params="sound_speed=1.95,$params"
    out=out/report_jeffery_low_stiffness_variants/$tag
    # shellcheck disable=SC2086
    "$build"/slurry run studies/jeffery.lua Re=0.0042 integrator=imex periods=1 ${params//,/ } \
      --threads 1 --out "$out" --quiet
    cp "$out/orientation.csv" "$dir/orientation_$tag.csv"
    cp "$out/summary.json" "$dir/summary_$tag.json"
  done
}
# The 3D spheroid with its axis in the flow-gradient plane (issue 5), at the
# 2D runs' defaults (Re 0.1, automatic c0, explicit) over 0.55 periods, next
# to the 2D ellipse of the sound-speed sweep with the same settings
# (JEFFERY_3D_H, default 0.2e-3: ~15 min on one core).
jeffery_3d() {
  local dir=reports/data/jeffery/spheroid
  mkdir -p "$dir"
  for h in ${JEFFERY_3D_H:-0.2e-3}; do
    local out=out/report_jeffery_3d/h$h
    "$build"/slurry run studies/jeffery.lua dim=3 h="$h" periods=0.55 --threads 1 --out "$out" --quiet
    cp "$out/orientation.csv" "$dir/orientation_h$h.csv"
    cp "$out/summary.json" "$dir/summary_h$h.json"
  done
}
# The 3D spheroid at the 2D best configuration (real density, K = 42, imex
# factor 2, one period, exact lattice), next to the 2D ellipse's `base` run of
# jeffery_low_stiffness_variants (JEFFERY_3D_LOW_K_H, default 0.2e-3: ~1 h on
# one core).
jeffery_3d_low_stiffness() {
  local dir=reports/data/jeffery/spheroid_low_stiffness
  mkdir -p "$dir"
  for h in ${JEFFERY_3D_LOW_K_H:-0.2e-3}; do
    local out=out/report_jeffery_3d_low_stiffness/h$h
    "$build"/slurry run studies/jeffery.lua dim=3 h="$h" Re=0.0042 sound_speed=1.95 integrator=imex \
      implicit_acoustic_factor=2 periods=1 --threads 1 --out "$out" --quiet
    cp "$out/orientation.csv" "$dir/orientation_h$h.csv"
    cp "$out/summary.json" "$dir/summary_h$h.json"
  done
}
# Ellipsoids whose third axis c lies along the vorticity z (JEFFERY_3D_C, full
# lengths, default "3e-3 1.8e-3"; box_z 4 mm): Jeffery turns them like the
# ellipse whatever c is, so a long c is a nearly 2D body in the 3D code. The
# settings of jeffery_3d (K = 1000, explicit, 0.55 periods), ~15 min a run on one core.
jeffery_3d_c() {
  local dir=reports/data/jeffery/ellipsoid_c
  mkdir -p "$dir"
  for c in ${JEFFERY_3D_C:-3e-3 1.8e-3}; do
    jeffery_run "out/report_jeffery_3d_c/c$c" "$dir" "c$c" dim=3 h=0.2e-3 c="$c" box_z=4e-3 periods=0.55
  done
}
# The spheroid against the ellipse at two resolutions with the same
# integrator: imex at factor 30 with the peculiar advective limit, 0.55
# periods, JEFFERY_3D_IMEX_H (default 0.1 and 0.2 mm, empty for none; the 3D run at h = 0.1 mm,
# 125k particles, ~50 min on one thread next to another run), JEFFERY_JOBS at a time;
# then both bodies from starts jittered by 1% of dx for each h:seed in
# JEFFERY_3D_IMEX_JITTER (default 0.1e-3:1 0.1e-3:2), since one exact-lattice
# start per body cannot tell a 2D-3D gap from the start-to-start scatter.
jeffery_3d_imex() {
  local dir=reports/data/jeffery/spheroid_imex
  mkdir -p "$dir"
  local specs=()
  for h in ${JEFFERY_3D_IMEX_H-0.1e-3 0.2e-3}; do specs+=("$h:"); done
  for spec in ${JEFFERY_3D_IMEX_JITTER-0.1e-3:1 0.1e-3:2}; do specs+=("$spec"); done
  for spec in "${specs[@]}"; do
    local h=${spec%%:*} seed=${spec#*:}
    for dim in 3 2; do
      local tag="d${dim}_h$h" jitter=()
      [ -n "$seed" ] && tag="${tag}_s$seed" jitter=(jitter=0.01 seed="$seed")
      wait_for_slot "${JEFFERY_JOBS:-2}"
      jeffery_run "out/report_jeffery_3d_imex/$tag" "$dir" "$tag" dim="$dim" h="$h" integrator=imex \
        implicit_acoustic_factor=30 implicit_advective_speed=peculiar periods=0.55 "${jitter[@]}" &
    done
  done
  wait
}
# The ellipse against the particle-shifting strength A (the study's default
# 0.5): the 2D run of jeffery_3d_imex at h = 0.1 mm (~15 s each) from the
# exact lattice for each A in JEFFERY_SHIFTING (default 0 0.5 1 1.5 2 3), and
# from starts jittered by 1% of dx for each A:seed in JEFFERY_SHIFTING_JITTER.
# The 2D orbit at h = 0.1 mm (explicit, the paper's set-up) with
# pressure_gradient = renormalised, from the exact lattice and two starts
# jittered by 1% of dx (~5 min each on one core; README, issue 5's notes).
# The orbit against the stabilised operator's damping strength at h = 0.2 and
# 0.1 mm (JEFFERY_STAB_H, JEFFERY_STAB_STRENGTHS): ~20 s a run at 0.2 mm, a
# few minutes at 0.1 mm.
jeffery_stabilisation() {
  local dir=reports/data/jeffery/stabilisation
  mkdir -p "$dir"
  for h in ${JEFFERY_STAB_H:-0.2e-3 0.1e-3}; do
    for st in ${JEFFERY_STAB_STRENGTHS:-0.5 1 2}; do
      local tag="h${h}_s$st" out
      out=out/report_jeffery_stabilisation/$tag
      wait_for_slot "${JEFFERY_JOBS:-2}"
      (
        "$build"/slurry run studies/jeffery.lua h="$h" stabilisation="$st" --threads 1 --out "$out" --quiet
        cp "$out/orientation.csv" "$dir/orientation_$tag.csv"
        cp "$out/summary.json" "$dir/summary_$tag.json"
      ) &
    done
  done
  # Jittered starts (1% of dx), h:strength:seed (JEFFERY_STAB_JITTERED).
  for spec in ${JEFFERY_STAB_JITTERED:-0.1e-3:2:1 0.1e-3:2:2}; do
    local h st seed tag out
    IFS=: read -r h st seed <<< "$spec"
    tag="h${h}_s${st}_jitter0.01_seed$seed"
    out=out/report_jeffery_stabilisation/$tag
    wait_for_slot "${JEFFERY_JOBS:-2}"
    (
      "$build"/slurry run studies/jeffery.lua h="$h" stabilisation="$st" jitter=0.01 seed="$seed" --threads 1 \
        --out "$out" --quiet
      cp "$out/orientation.csv" "$dir/orientation_$tag.csv"
      cp "$out/summary.json" "$dir/summary_$tag.json"
    ) &
  done
  wait
}
jeffery_renormalised() {
  local dir=reports/data/jeffery/renormalised
  mkdir -p "$dir"
  for cfg in "jitter=0 seed=1" "jitter=0.01 seed=1" "jitter=0.01 seed=2"; do
    local tag out
    tag=$(echo "$cfg" | tr ' =' '_-')
    out=out/report_jeffery_renormalised/$tag
    wait_for_slot "${JEFFERY_JOBS:-2}"
    (
      # shellcheck disable=SC2086
      "$build"/slurry run studies/jeffery.lua h=0.1e-3 pressure_gradient=renormalised $cfg --threads 1 --out "$out" --quiet
      cp "$out/orientation.csv" "$dir/orientation_h0.1e-3_$tag.csv"
      cp "$out/summary.json" "$dir/summary_h0.1e-3_$tag.json"
    ) &
  done
  wait
}
jeffery_shifting() {
  local dir=reports/data/jeffery/shifting
  mkdir -p "$dir"
  local specs=()
  for A in ${JEFFERY_SHIFTING:-0 0.5 1 1.5 2 3}; do specs+=("A${A}:shifting=$A"); done
  for spec in ${JEFFERY_SHIFTING_JITTER:-0.5:1 0.5:2 0.5:3 1.5:1 1.5:2 1.5:3}; do
    specs+=("A${spec%%:*}_s${spec##*:}:shifting=${spec%%:*},jitter=0.01,seed=${spec##*:}")
  done
  for spec in "${specs[@]}"; do
    local tag=${spec%%:*} params=${spec#*:}
    wait_for_slot "${JEFFERY_JOBS:-2}"
    # shellcheck disable=SC2086
    jeffery_run "out/report_jeffery_shifting/$tag" "$dir" "$tag" dim=2 h=0.1e-3 integrator=imex \
      implicit_acoustic_factor=30 implicit_advective_speed=peculiar periods=0.55 ${params//,/ } &
  done
  wait
}
# The box sweep at the paper's h = 0.05 mm with imex at factor 30 (the set-up of
# jeffery_imex_paper, which meets the period and aspect targets at 5 mm): cells
# JEFFERY_IMEX_BOX (default "5e-3 7.5e-3 10e-3"; 100, 150, 200 spacings, so the
# lattice cuts the same ellipse in each) with implicit_advective_speed=peculiar, so
# that the step (the acoustic factor's) is the same in every cell; c0 stays at its
# K = 1000 value, so the Mach number grows with the cell. ~4, 9 and 17 min on one core.
jeffery_imex_box() {
  local dir=reports/data/jeffery/imex_box
  mkdir -p "$dir"
  for L in ${JEFFERY_IMEX_BOX:-5e-3 7.5e-3 10e-3}; do
    jeffery_run "out/report_jeffery_imex_box/L$L" "$dir" "L$L" h=0.05e-3 box="$L" integrator=imex \
      implicit_acoustic_factor=30 implicit_advective_speed=peculiar periods=1
  done
}
# The same cells with the imposed advective limit (0.25 h / the wall speed,
# so dt falls as the cell grows: 7.5 mm ~15 min, 10 mm ~40 min on one
# thread); the 5 mm cell is imex_paper's imex30 run. JEFFERY_JOBS at a time.
jeffery_imex_box_imposed() {
  local dir=reports/data/jeffery/imex_box_imposed
  mkdir -p "$dir"
  for L in ${JEFFERY_IMEX_BOX_IMPOSED:-7.5e-3 10e-3}; do
    wait_for_slot "${JEFFERY_JOBS:-2}"
    jeffery_run "out/report_jeffery_imex_box_imposed/L$L" "$dir" "L$L" h=0.05e-3 box="$L" integrator=imex \
      implicit_acoustic_factor=30 implicit_advective_speed=imposed periods=1 &
  done
  wait
}
# The imposed-limit cells from jittered starts (1% of dx): the single runs
# above cannot tell the images from the orbit's sensitivity to its start.
# JEFFERY_BOX_JITTER lists cell:seed (default 7.5 and 10 mm, seeds 1-3; the
# 5 mm ensemble is imex_paper's factor-30 jittered runs); data in
# reports/data/jeffery/imex_box_jitter/. ~10 min (7.5 mm) and ~20 min (10 mm)
# a run on one core; JEFFERY_JOBS (default 2) at a time, longest first.
jeffery_imex_box_jitter() {
  jeffery_jittered_cells imex_box_jitter imposed "${JEFFERY_BOX_JITTER:-10e-3:1 10e-3:2 10e-3:3 7.5e-3:1 7.5e-3:2 7.5e-3:3}"
}
# Jittered starts (1% of dx) of the h = 0.05 mm imex cells (factor 30) with
# one advective limit: runs into out/report_jeffery_<name>/, data into
# reports/data/jeffery/<name>/; specs are cell:seed, or cell:seed:k=v,k=v
# with parameters of that run alone; JEFFERY_JOBS at a time.
# One jittered one-period imex run (factor 30, the given advective limit), the
# set-up of the jittered cell sweeps below.
jeffery_jittered_period() {  # out dir tag advective_speed seed [params...]
  local out=$1 dir=$2 tag=$3 limit=$4 seed=$5
  shift 5
  jeffery_run "$out" "$dir" "$tag" "$@" integrator=imex implicit_acoustic_factor=30 \
    implicit_advective_speed="$limit" periods=1 jitter=0.01 seed="$seed"
}
jeffery_jittered_cells() {  # name advective_speed "cell:seed[:k=v,...] ..." [params...]
  local name=$1 limit=$2 dir=reports/data/jeffery/$1 specs=$3 spec L seed extra
  shift 3
  mkdir -p "$dir"
  for spec in $specs; do
    extra=
    IFS=: read -r L seed extra <<< "$spec"
    wait_for_slot "${JEFFERY_JOBS:-2}"
    # shellcheck disable=SC2086
    jeffery_jittered_period "out/report_jeffery_$name/L${L}_seed$seed" "$dir" "L${L}_seed$seed" "$limit" "$seed" \
      h=0.05e-3 box="$L" "$@" ${extra//,/ } &
  done
  wait
}
# The box sweep's 5 and 10 mm cells from jittered starts with the peculiar
# advective limit, so that the acoustic factor sets the same dt in both cells
# (the imposed limit shortens it in the larger cell): does the larger cell's
# faster turn follow the step? JEFFERY_PECULIAR_JITTER lists cell:seed
# (default 5 and 10 mm, seeds 1-3); data in
# reports/data/jeffery/imex_box_peculiar_jitter/; ~4 and ~8 min a run.
jeffery_imex_box_peculiar_jitter() {
  jeffery_jittered_cells imex_box_peculiar_jitter peculiar "${JEFFERY_PECULIAR_JITTER:-10e-3:1 10e-3:2 10e-3:3 5e-3:1 5e-3:2 5e-3:3}"
}
# The imposed-limit jittered cells (imex_box_jitter, and imex_paper's 5 mm
# factor-30 starts) again at half the step: dt_safety 0.45 for 0.9, the same
# seeds, so each pair of runs differs only in dt. Does the larger cells'
# faster turn go away as dt -> 0? JEFFERY_HALF_DT lists cell:seed; data in
# reports/data/jeffery/imex_box_half_dt/; ~30 min (10 mm), ~15 min (7.5 mm),
# ~5 min (5 mm) a run on one core.
jeffery_imex_box_half_dt() {
  jeffery_jittered_cells imex_box_half_dt imposed \
    "${JEFFERY_HALF_DT:-10e-3:1 10e-3:2 10e-3:3 7.5e-3:1 7.5e-3:2 7.5e-3:3 5e-3:1 5e-3:2 5e-3:3}" dt_safety=0.45
}
# Particle shifting moves a particle by A h v_ref dt |grad C| a step, v_ref
# the cell's reference speed: in a Lees-Edwards cell the wall speed
# |rate| L / 2, so the same A shifts twice as hard in a cell twice as wide.
# The imposed-limit jittered cells with A scaled by 5 mm / L (A v_ref the
# 5 mm cell's at A = 0.5): is the larger cells' faster turn the shifting's?
# JEFFERY_SHIFT_SCALED lists cell:seed:shifting=A; data in
# reports/data/jeffery/imex_box_shift_scaled/; ~15 min (10 mm) and ~7 min
# (7.5 mm) a run on one core. The 5 mm cell is imex_paper's (A = 0.5).
jeffery_imex_box_shift_scaled() {
  jeffery_jittered_cells imex_box_shift_scaled imposed "${JEFFERY_SHIFT_SCALED:-10e-3:1:shifting=0.25 \
10e-3:2:shifting=0.25 10e-3:3:shifting=0.25 10e-3:4:shifting=0.25 7.5e-3:1:shifting=0.3333333333 \
7.5e-3:2:shifting=0.3333333333}"
}
# The orbit against the shifting strength at h = 0.05 mm in the 5 mm cell:
# imex_paper's jittered factor-30 starts (A = 0.5) again at A =
# JEFFERY_IMEX_SHIFTING (default 0.25 and 1), seeds 1-3, data in
# reports/data/jeffery/imex_shifting_A<A>/; ~5 min a run on one core.
jeffery_imex_shifting() {
  local A
  for A in ${JEFFERY_IMEX_SHIFTING:-0.25 1}; do
    jeffery_jittered_cells "imex_shifting_A$A" imposed "${JEFFERY_IMEX_SHIFTING_SEEDS:-5e-3:1 5e-3:2 5e-3:3}" shifting="$A"
  done
}
# The larger cells at other shifting strengths: the 10 mm cell of the
# jittered imposed-limit sweep at A = JEFFERY_BOX_SHIFTING (default 0.125,
# i.e. S = A L / 2h = 12.5 as the 5 mm cell's at A = 0.25), seeds
# JEFFERY_BOX_SHIFTING_SEEDS (default 1 2); data in
# reports/data/jeffery/imex_box_A<A>/; ~20 min a run on one core.
jeffery_imex_box_shifting() {
  local A
  for A in ${JEFFERY_BOX_SHIFTING:-0.125}; do
    jeffery_jittered_cells "imex_box_A$A" imposed "${JEFFERY_BOX_SHIFTING_SEEDS:-10e-3:1 10e-3:2}" shifting="$A"
  done
}
# Is the orbit's sensitivity to A the shifting across the body's surface?
# The jittered 5 mm cell of jeffery_imex_shifting with
# shifting_near_bodies=tangential (no shift towards or away from the body
# within a member's support) at A = JEFFERY_IMEX_TANGENTIAL (default 0.25,
# 0.5, 1), seeds 1-3; data in reports/data/jeffery/imex_tangential_A<A>/;
# ~4 min a run on one core.
jeffery_imex_tangential() {
  jeffery_cells_by_A imex_tangential "${JEFFERY_IMEX_TANGENTIAL:-0.5 1 0.25}" \
    "${JEFFERY_IMEX_TANGENTIAL_SEEDS:-5e-3:1 5e-3:2 5e-3:3}" shifting_near_bodies=tangential
}
# jeffery_jittered_cells (imposed limit) once per A, into <name>_A<A>/.
jeffery_cells_by_A() {  # name "A ..." "cell:seed ..." [params...]
  local name=$1 As=$2 specs=$3 A
  shift 3
  for A in $As; do
    jeffery_jittered_cells "${name}_A$A" imposed "$specs" shifting="$A" "$@"
  done
}
# Where does the orbit's sensitivity to A come from: the fluid next to the
# body, or the fluid away from it? The jittered 5 mm cell of
# jeffery_imex_shifting with shifting_near_bodies=none (only fluid with no
# member within its support shifts) at A = JEFFERY_IMEX_NEAR_NONE (default
# 0.25, 0.5, 1; seeds 1-3), and with shifting_away_from_bodies=none (only the
# fluid next to the body shifts) at A = JEFFERY_IMEX_AWAY_NONE (default 0.5;
# seeds 1-2); data in reports/data/jeffery/imex_near_none_A<A>/ and
# imex_away_none_A<A>/; ~3 min a run on one core.
jeffery_imex_shifting_regions() {
  jeffery_cells_by_A imex_near_none "${JEFFERY_IMEX_NEAR_NONE:-0.5 1 0.25}" \
    "${JEFFERY_IMEX_NEAR_NONE_SEEDS:-5e-3:1 5e-3:2 5e-3:3}" shifting_near_bodies=none
  jeffery_cells_by_A imex_away_none "${JEFFERY_IMEX_AWAY_NONE:-0.5}" \
    "${JEFFERY_IMEX_AWAY_NONE_SEEDS:-5e-3:1 5e-3:2}" shifting_away_from_bodies=none
}
# The orbit at h = 1.5 dx: the disk's spin at h = 1.5 dx keeps the fluid's
# disorder near 0.0105 whatever the shifting strength (A = 0.5 and 2) and
# meets the spin target, where at h = dx the disorder and the spin follow A.
# Does the orbit, too, lose its dependence on the shifting at h = 1.5 dx, and
# does it then converge in dx and the cell? Jittered one-period runs (imex
# factor 30, imposed limit, as jeffery_disorder). JEFFERY_WIDE lists
# dx:cell:A:seed[:k=v,...] (h = 1.5 dx; the default: dx = 0.1, 0.05 and
# 0.025 mm in the 5 mm cell, A = 0.125 to 2, and the 7.5 and 10 mm cells at
# dx = 0.05 mm, the 7.5 mm one also at c0 x 1.5, the 5 mm cell's Mach
# number; h = 2 dx at dx = 0.05 mm, A = 0.5 and 2, with h=0.1e-3 in the
# extras; at dx = 0.1 mm, A = 2 the explicit step with the symmetric and the
# renormalised pressure gradient, which halves a held disk's torque; Re =
# 0.03 and 0.01 for the study's 0.1 at dx = 0.1 mm, A = 2 and dx = 0.05 mm,
# A = 0.5: fluid inertia, which lengthens the period; the stiffness K =
# rho0 c0^2 / (eta rate) at dx = 0.1 mm, A = 2 with c0 = 0.975, 3.9 and
# 6.17 m/s, K = 250, 4000 and 10000 against the automatic 1000 (seeds 1-2 at
# 250 and 1000); Re = 0.01 at c0 = 1.95 m/s, K = 100, at dx = 0.1 mm and at
# dx = 0.05 mm, A = 0.5 in the 5 mm cell (seeds 1-3) and the 7.5 and 10 mm
# cells (seeds 1-3), these also at
# the 5 mm cell's Mach number (c0 = 2.925 and 3.9 m/s, seed 1):
# the box extrapolation where the sound is damped at the kernel's length,
# c0 h / nu < 1; there dx = 0.1 mm, A = 0.5 (seeds 1-3) and dx = 0.025 mm
# (seeds 1-2, ~1 h each) for the convergence in dx, Re = 0.001 at K = 100 (c0 6.17
# m/s, seed 1: fluid inertia at Re = 0.01), A = 2 (seed 1), and the stress_tensor operator, the Wendland kernel, the
# renormalised pressure gradient (imex; also at dx = 0.1 mm, A = 2, with the
# explicit step beside the symmetric form) and half the step (dt_safety
# 0.45: the imposed limit halves dt in the 10 mm cell), seed 1); the body's
# registry on the lattice at K = 100 (offset_x, offset_y: the centre moved by
# that fraction of dx, so the lattice cuts another member set from the same
# ellipse; at the edges (0.5, 0), (0, 0.5), (0.25, 0.25) (at 2: the first two) and the midpoints
# of a 2 x 2 grid over the quarter cell the ellipse's symmetry leaves) at
# dx = 0.05 mm with the stabilised damping at 1, 1.5 (the strength that
# makes a resolved shear wave's dissipation exact at h = 1.5 dx,
# test_operators) and 2, and at dx = 0.1 mm at 1 and 2; the 7.5 and 10 mm
# cells at 2 (seed 1, and seed 2 at 7.5 mm: seed 1's jitter there moves a
# point across the ellipse's edge, 365 members and a cut -0.68% off the
# geometric aspect where the others' are -1.15%); another ellipse, b =
# 0.65 mm (aspect 2), at 1 and 2 in the 5 mm cell (at 2 also the 4
# midpoints); data in
# reports/data/jeffery/wide_kernel/; ~4 min a run at dx = 0.05 mm in the
# 5 mm cell on one core, ~20 min in the 10 mm cell or at dx = 0.025 mm.
jeffery_wide_kernel() {
  local dir=reports/data/jeffery/wide_kernel spec dx L A seed extra tag h
  mkdir -p "$dir"
  for spec in ${JEFFERY_WIDE:-0.05e-3:5e-3:0.5:1 0.05e-3:5e-3:2:1 0.1e-3:5e-3:0.5:1 0.1e-3:5e-3:0.5:2 0.1e-3:5e-3:0.5:3 0.05e-3:5e-3:0.5:2 0.05e-3:5e-3:0.5:3 0.05e-3:7.5e-3:0.5:1 0.05e-3:10e-3:0.5:1 0.025e-3:5e-3:0.5:1 0.1e-3:5e-3:2:1 0.1e-3:5e-3:0.125:1 0.05e-3:7.5e-3:0.5:1:sound_speed=2.925 0.05e-3:5e-3:0.5:1:h=0.1e-3 0.05e-3:5e-3:2:1:h=0.1e-3 0.1e-3:5e-3:2:1:integrator=explicit 0.1e-3:5e-3:2:1:integrator=explicit,pressure_gradient=renormalised 0.1e-3:5e-3:2:1:Re=0.01 0.1e-3:5e-3:2:1:Re=0.03 0.05e-3:5e-3:0.5:1:Re=0.01 0.1e-3:5e-3:2:2 0.1e-3:5e-3:2:1:sound_speed=0.975 0.1e-3:5e-3:2:2:sound_speed=0.975 0.1e-3:5e-3:2:1:sound_speed=3.9 0.1e-3:5e-3:2:1:sound_speed=6.17 0.1e-3:5e-3:2:1:Re=0.01,sound_speed=1.95 0.05e-3:5e-3:0.5:1:Re=0.01,sound_speed=1.95 0.05e-3:5e-3:0.5:2:Re=0.01,sound_speed=1.95 0.05e-3:5e-3:0.5:3:Re=0.01,sound_speed=1.95 0.05e-3:7.5e-3:0.5:1:Re=0.01,sound_speed=1.95 0.05e-3:10e-3:0.5:1:Re=0.01,sound_speed=1.95 0.05e-3:7.5e-3:0.5:1:Re=0.01,sound_speed=2.925 0.05e-3:10e-3:0.5:1:Re=0.01,sound_speed=3.9 0.05e-3:5e-3:0.5:1:Re=0.01,sound_speed=1.95,viscosity_model=stress_tensor 0.05e-3:5e-3:0.5:1:Re=0.01,sound_speed=1.95,kernel=wendland_c2 0.05e-3:7.5e-3:0.5:2:Re=0.01,sound_speed=1.95 0.05e-3:10e-3:0.5:2:Re=0.01,sound_speed=1.95 0.1e-3:5e-3:2:1:integrator=explicit,Re=0.01,sound_speed=1.95 0.1e-3:5e-3:2:1:integrator=explicit,pressure_gradient=renormalised,Re=0.01,sound_speed=1.95 0.1e-3:5e-3:2:1:Re=0.01,sound_speed=1.95,pressure_gradient=renormalised 0.05e-3:5e-3:0.5:1:Re=0.01,sound_speed=1.95,pressure_gradient=renormalised 0.05e-3:5e-3:0.5:1:Re=0.01,sound_speed=1.95,dt_safety=0.45 0.05e-3:7.5e-3:0.5:3:Re=0.01,sound_speed=1.95 0.1e-3:5e-3:0.5:1:Re=0.01,sound_speed=1.95 0.1e-3:5e-3:0.5:2:Re=0.01,sound_speed=1.95 0.1e-3:5e-3:0.5:3:Re=0.01,sound_speed=1.95 0.05e-3:10e-3:0.5:3:Re=0.01,sound_speed=1.95 0.025e-3:5e-3:0.5:1:Re=0.01,sound_speed=1.95 0.05e-3:5e-3:0.5:1:Re=0.001,sound_speed=6.17 0.05e-3:5e-3:2:1:Re=0.01,sound_speed=1.95 0.025e-3:5e-3:0.5:2:Re=0.01,sound_speed=1.95 0.05e-3:5e-3:0.5:1:Re=0.01,sound_speed=1.95,stabilisation=2 0.05e-3:5e-3:0.5:1:Re=0.01,sound_speed=1.95,offset_x=0.5 0.05e-3:5e-3:0.5:1:Re=0.01,sound_speed=1.95,offset_y=0.5 0.05e-3:5e-3:0.5:1:Re=0.01,sound_speed=1.95,offset_x=0.25,offset_y=0.25 0.05e-3:5e-3:0.5:1:Re=0.01,sound_speed=1.95,stabilisation=2,offset_x=0.5 0.05e-3:5e-3:0.5:1:Re=0.01,sound_speed=1.95,stabilisation=2,offset_y=0.5 0.05e-3:5e-3:0.5:1:Re=0.01,sound_speed=1.95,stabilisation=2,offset_x=0.125,offset_y=0.125 0.05e-3:5e-3:0.5:1:Re=0.01,sound_speed=1.95,stabilisation=2,offset_x=0.125,offset_y=0.375 0.05e-3:5e-3:0.5:1:Re=0.01,sound_speed=1.95,stabilisation=2,offset_x=0.375,offset_y=0.125 0.05e-3:5e-3:0.5:1:Re=0.01,sound_speed=1.95,stabilisation=2,offset_x=0.375,offset_y=0.375 0.05e-3:5e-3:0.5:1:Re=0.01,sound_speed=1.95,offset_x=0.125,offset_y=0.125 0.05e-3:5e-3:0.5:1:Re=0.01,sound_speed=1.95,offset_x=0.125,offset_y=0.375 0.05e-3:5e-3:0.5:1:Re=0.01,sound_speed=1.95,offset_x=0.375,offset_y=0.125 0.05e-3:5e-3:0.5:1:Re=0.01,sound_speed=1.95,offset_x=0.375,offset_y=0.375 0.05e-3:10e-3:0.5:1:Re=0.01,sound_speed=1.95,stabilisation=2 0.05e-3:7.5e-3:0.5:1:Re=0.01,sound_speed=1.95,stabilisation=2 0.05e-3:7.5e-3:0.5:2:Re=0.01,sound_speed=1.95,stabilisation=2 0.05e-3:5e-3:0.5:1:Re=0.01,sound_speed=1.95,b=0.65e-3 0.05e-3:5e-3:0.5:1:Re=0.01,sound_speed=1.95,b=0.65e-3,stabilisation=2 0.05e-3:5e-3:0.5:1:Re=0.01,sound_speed=1.95,b=0.65e-3,stabilisation=2,offset_x=0.125,offset_y=0.125 0.05e-3:5e-3:0.5:1:Re=0.01,sound_speed=1.95,b=0.65e-3,stabilisation=2,offset_x=0.125,offset_y=0.375 0.05e-3:5e-3:0.5:1:Re=0.01,sound_speed=1.95,b=0.65e-3,stabilisation=2,offset_x=0.375,offset_y=0.125 0.05e-3:5e-3:0.5:1:Re=0.01,sound_speed=1.95,b=0.65e-3,stabilisation=2,offset_x=0.375,offset_y=0.375 0.05e-3:5e-3:0.5:1:Re=0.01,sound_speed=1.95,stabilisation=1.5 0.05e-3:5e-3:0.5:1:Re=0.01,sound_speed=1.95,stabilisation=1.5,offset_x=0.125,offset_y=0.125 0.05e-3:5e-3:0.5:1:Re=0.01,sound_speed=1.95,stabilisation=1.5,offset_x=0.125,offset_y=0.375 0.05e-3:5e-3:0.5:1:Re=0.01,sound_speed=1.95,stabilisation=1.5,offset_x=0.375,offset_y=0.125 0.05e-3:5e-3:0.5:1:Re=0.01,sound_speed=1.95,stabilisation=1.5,offset_x=0.375,offset_y=0.375 0.1e-3:5e-3:0.5:1:Re=0.01,sound_speed=1.95,offset_x=0.125,offset_y=0.125 0.1e-3:5e-3:0.5:1:Re=0.01,sound_speed=1.95,offset_x=0.125,offset_y=0.375 0.1e-3:5e-3:0.5:1:Re=0.01,sound_speed=1.95,offset_x=0.375,offset_y=0.125 0.1e-3:5e-3:0.5:1:Re=0.01,sound_speed=1.95,offset_x=0.375,offset_y=0.375 0.1e-3:5e-3:0.5:1:Re=0.01,sound_speed=1.95,stabilisation=2 0.1e-3:5e-3:0.5:1:Re=0.01,sound_speed=1.95,stabilisation=2,offset_x=0.125,offset_y=0.125 0.1e-3:5e-3:0.5:1:Re=0.01,sound_speed=1.95,stabilisation=2,offset_x=0.125,offset_y=0.375 0.1e-3:5e-3:0.5:1:Re=0.01,sound_speed=1.95,stabilisation=2,offset_x=0.375,offset_y=0.125 0.1e-3:5e-3:0.5:1:Re=0.01,sound_speed=1.95,stabilisation=2,offset_x=0.375,offset_y=0.375}; do
    extra=
    IFS=: read -r dx L A seed extra <<< "$spec"
    h=$(awk -v dx="$dx" 'BEGIN { printf "%.6g", 1.5 * dx }')
    tag=dx${dx}_L${L}_A${A}_seed$seed${extra:+_${extra//[=,]/_}}
    [[ ",$extra" == *,h=* ]] && h= || h="h=$h"  # an h in the spec's extras replaces 1.5 dx
    wait_for_slot "${JEFFERY_JOBS:-2}"
    if [[ ",$extra" == *,integrator=explicit* ]]; then  # (the renormalised pressure gradient needs it)
      # shellcheck disable=SC2086
      jeffery_run "out/report_jeffery_wide_kernel/$tag" "$dir" "$tag" dx="$dx" $h box="$L" shifting="$A" \
        ${extra//,/ } periods=1 jitter=0.01 seed="$seed" &
    else
      # shellcheck disable=SC2086
      jeffery_jittered_period "out/report_jeffery_wide_kernel/$tag" "$dir" "$tag" imposed "$seed" dx="$dx" $h box="$L" \
        shifting="$A" ${extra//,/ } &
    fi
  done
  wait
}
# Is the orbit set by how disordered the fluid is? Jittered one-period runs
# (imex factor 30, imposed limit) that report the fluid's disorder, RMS of
# h |grad C| over the run's second half (summary fluid_disorder), at several
# S = A L / 2h: in the 5 mm cell at h = 0.05 mm with A = 0, 0.25, 0.5, 1, and
# at S = 25 in the 10 mm cell (A = 0.25) and at h = 0.025 mm (A = 0.25);
# and at S = 25 with the stress_tensor operator and the stabilised one's
# damping at 0.25, which disorder the fluid more at one A (studies/spin.lua;
# stress_tensor and the default at A = 0.5 from seeds 1-3): does the orbit
# follow the disorder or S? JEFFERY_DISORDER lists
# h:cell:A:seed[:k=v,...]; data in
# reports/data/jeffery/disorder/; ~3 min (5 mm), ~17 min (10 mm) and ~30 min
# (h = 0.025 mm) a run on one core.
jeffery_disorder() {
  local dir=reports/data/jeffery/disorder spec h L A seed extra tag
  mkdir -p "$dir"
  for spec in ${JEFFERY_DISORDER:-0.025e-3:5e-3:0.25:1 0.05e-3:10e-3:0.25:1 0.05e-3:5e-3:0:1 0.05e-3:5e-3:0.25:1 0.05e-3:5e-3:0.5:1 0.05e-3:5e-3:1:1 0.05e-3:5e-3:0.5:1:viscosity_model=stress_tensor 0.05e-3:5e-3:0.5:1:stabilisation=0.25 0.05e-3:5e-3:0.5:2 0.05e-3:5e-3:0.5:3 0.05e-3:5e-3:0.5:2:viscosity_model=stress_tensor 0.05e-3:5e-3:0.5:3:viscosity_model=stress_tensor}; do
    extra=
    IFS=: read -r h L A seed extra <<< "$spec"
    tag=h${h}_L${L}_A${A}_seed$seed${extra:+_${extra//[=,]/_}}
    wait_for_slot "${JEFFERY_JOBS:-2}"
    # shellcheck disable=SC2086
    jeffery_jittered_period "out/report_jeffery_disorder/$tag" "$dir" "$tag" imposed "$seed" h="$h" box="$L" shifting="$A" \
      ${extra//,/ } &
  done
  wait
}
# Does the orbit's sensitivity to A fall with the resolution? The same
# 5 mm cell and jittered starts at h = 0.025 mm (200 spacings across, 40k
# particles; ~25-30 min a run on one core). At one A the shifting per unit
# strain, S = A L / 2h, doubles as h halves, so A = 0.125 and 0.25 here are
# h = 0.05 mm's S at A = 0.25 and 0.5. JEFFERY_IMEX_FINE lists A:seed;
# data in reports/data/jeffery/imex_fine/.
jeffery_imex_fine() {
  local dir=reports/data/jeffery/imex_fine spec A seed
  mkdir -p "$dir"
  for spec in ${JEFFERY_IMEX_FINE:-0.125:1 0.125:2 0.25:1 0.25:2 0.5:1 0.5:2 1:1}; do
    IFS=: read -r A seed <<< "$spec"
    wait_for_slot "${JEFFERY_JOBS:-2}"
    jeffery_jittered_period "out/report_jeffery_imex_fine/A${A}_seed$seed" "$dir" "A${A}_seed$seed" imposed "$seed" \
      h=0.025e-3 box=5e-3 shifting="$A" &
  done
  wait
}
# The same question at h = 0.1 mm (a screen: ~2 min a run): jeffery_shifting's
# half-period runs (jittered) in the 5 and 10 mm cells at A = 0.5 and, in
# the 10 mm cell, at A = 0.25. (Not 7.5 mm: 75 spacings put the cell centre
# between lattice sites, so the lattice cuts another ellipse, 90 members
# against 84.) JEFFERY_SHIFTING_CELLS lists cell:A:seed (default seeds 1-4);
# data in reports/data/jeffery/shifting_cells/.
jeffery_shifting_cells() {
  local dir=reports/data/jeffery/shifting_cells spec L A
  mkdir -p "$dir"
  local default="" seed
  for seed in 1 2 3 4; do
    default+=" 10e-3:0.5:$seed 10e-3:0.25:$seed 5e-3:0.5:$seed"
  done
  for spec in ${JEFFERY_SHIFTING_CELLS:-$default}; do
    IFS=: read -r L A seed <<< "$spec"
    wait_for_slot "${JEFFERY_JOBS:-2}"
    jeffery_run "out/report_jeffery_shifting_cells/L${L}_A${A}_s$seed" "$dir" "L${L}_A${A}_s$seed" dim=2 h=0.1e-3 \
      box="$L" integrator=imex implicit_acoustic_factor=30 implicit_advective_speed=peculiar periods=0.55 \
      shifting="$A" jitter=0.01 seed="$seed" &
  done
  wait
}
# The 5 mm cell of the jittered box sweep at the Mach number of the 10 mm
# cell: c0 halved (JEFFERY_MACH_C0, default 0.975 m/s against the automatic
# 1.95), the wall speed unchanged, so that Mach goes from 0.04 to 0.08 and
# K = rho0 c0^2 / (eta rate) from 1000 to 250 while the images stay the 5 mm
# cell's. Seeds JEFFERY_MACH_SEEDS (default 1 2 3), data in
# reports/data/jeffery/imex_mach/; ~5 min a run on one core.
jeffery_imex_mach() {
  local dir=reports/data/jeffery/imex_mach c0=${JEFFERY_MACH_C0:-0.975} seed
  mkdir -p "$dir"
  for seed in ${JEFFERY_MACH_SEEDS:-1 2 3}; do
    wait_for_slot "${JEFFERY_JOBS:-2}"
    jeffery_jittered_period "out/report_jeffery_imex_mach/c$c0/seed$seed" "$dir" "c${c0}_seed$seed" imposed "$seed" \
      h=0.05e-3 box=5e-3 sound_speed="$c0" &
  done
  wait
}
# The joint fit of rate and aspect (slurry.reference.fit_orbit) over every
# committed Jeffery run: reports/data/jeffery/orbit_fits.csv (seconds).
jeffery_orbit_fits() {
  "$build"/slurry run studies/orbit_fits.lua --out out/report_orbit_fits --quiet
}
# The cost per step of the same runs, timed alone (nothing else on the
# machine): short windows, one thread; make_reports.py multiplies by the long
# runs' step counts (cost.csv: h, tag, steps, wall_time_s).
jeffery_integrator_cost() {
  local dir=reports/data/jeffery/integrators
  mkdir -p "$dir"
  echo "h,tag,periods,steps,wall_time_s,operator_applications_per_step" > "$dir/cost.csv"
  for hp in ${JEFFERY_COST_RUNS:-0.2e-3:0.1 0.1e-3:0.03}; do
    local h=${hp%%:*} periods=${hp##*:}
    for run in explicit:integrator=explicit imex10:integrator=imex,implicit_acoustic_factor=10 \
               imex30:integrator=imex,implicit_acoustic_factor=30; do
      local tag=${run%%:*} params out
      params=${run#*:}
      out=out/report_jeffery_integrator_cost/${tag}_h$h
      # shellcheck disable=SC2086
      "$build"/slurry run studies/jeffery.lua h="$h" Re=0.0042 periods="$periods" ${params//,/ } \
        --threads 1 --out "$out" --quiet
      python3 -c "import json; r = json.load(open('$out/summary.json'))['results']; \
print('$h,$tag,$periods,%d,%.4f,%.3f' % (r['steps'], r['wall_time_s'], r.get('operator_applications_per_step', 0)))" \
        >> "$dir/cost.csv"
    done
  done
}
# imex at the main table's own set-up (Re 0.1 by density scaling, automatic
# c0, h = 0.05 mm, one period), against the explicit run of the table (issue 7's
# target: its accuracy within 0.2 points in 10x less wall time).
# JEFFERY_IMEX_PAPER lists tag:params (comma-separated); 4-8 min each on one core,
# run one after another (~45 min for the default list).
jeffery_imex_paper() {
  local dir=reports/data/jeffery/imex_paper
  mkdir -p "$dir"
  for spec in ${JEFFERY_IMEX_PAPER:-imex10_h0.05e-3:implicit_acoustic_factor=10 imex30_h0.05e-3:implicit_acoustic_factor=30 \
              imex30_jitter_s1_h0.05e-3:implicit_acoustic_factor=30,jitter=0.01,seed=1 \
              imex30_jitter_s1_tol1e-10_h0.05e-3:implicit_acoustic_factor=30,jitter=0.01,seed=1,implicit_tolerance=1e-10 \
              imex30_jitter_s2_tol1e-10_h0.05e-3:implicit_acoustic_factor=30,jitter=0.01,seed=2,implicit_tolerance=1e-10 \
              imex30_jitter_s3_tol1e-10_h0.05e-3:implicit_acoustic_factor=30,jitter=0.01,seed=3,implicit_tolerance=1e-10 \
              imex30_jitter_s4_tol1e-10_h0.05e-3:implicit_acoustic_factor=30,jitter=0.01,seed=4,implicit_tolerance=1e-10 \
              imex30_jitter_s5_tol1e-10_h0.05e-3:implicit_acoustic_factor=30,jitter=0.01,seed=5,implicit_tolerance=1e-10 \
              imex30_jitter_s2_h0.05e-3:implicit_acoustic_factor=30,jitter=0.01,seed=2 \
              imex30_jitter_s3_h0.05e-3:implicit_acoustic_factor=30,jitter=0.01,seed=3 \
              imex30_jitter_s4_h0.05e-3:implicit_acoustic_factor=30,jitter=0.01,seed=4 \
              imex30_jitter_s5_h0.05e-3:implicit_acoustic_factor=30,jitter=0.01,seed=5}; do
    local tag=${spec%%:*} params=${spec#*:}
    # shellcheck disable=SC2086
    jeffery_run "out/report_jeffery_imex_paper/$tag" "$dir" "$tag" h=0.05e-3 integrator=imex periods=1 ${params//,/ }
  done
  # JEFFERY_EXPLICIT_WINDOW=0: keep the committed timing (runs added alongside other jobs)
  if [ "${JEFFERY_EXPLICIT_WINDOW:-1}" = 1 ]; then jeffery_explicit_window; fi
}
# The explicit step's cost at that set-up, measured where the imex runs were:
# a window of 0.02 periods (12346 steps, ~2 min on one thread), so that the
# wall-time ratio does not rest only on the full explicit run's timing.
jeffery_explicit_window() {
  local dir=reports/data/jeffery/imex_paper out=out/report_jeffery_imex_paper/explicit_window
  mkdir -p "$dir"
  "$build"/slurry run studies/jeffery.lua h=0.05e-3 periods=0.02 --threads 1 --out "$out" --quiet
  cp "$out/summary.json" "$dir/explicit_window.json"
}
# Is the h = 0.05 mm imex orbit converged in dt? The 5 mm cell of
# jeffery_imex_box (peculiar advective limit, so the acoustic factor alone
# sets dt) at the factors of JEFFERY_IMEX_DT (factor 30 is imex_box's 5 mm
# run); ~3-7 min each on one thread, JEFFERY_JOBS (default 2) at a time.
jeffery_imex_dt() {
  local dir=reports/data/jeffery/imex_dt
  mkdir -p "$dir"
  for f in ${JEFFERY_IMEX_DT:-15 20 25 35 40}; do
    wait_for_slot "${JEFFERY_JOBS:-2}"
    jeffery_run "out/report_jeffery_imex_dt/f$f" "$dir" "f$f" h=0.05e-3 box=5e-3 integrator=imex \
      implicit_acoustic_factor="$f" implicit_advective_speed=peculiar periods=1 &
  done
  wait
}
# The imex solve's tolerance on the low-stiffness Jeffery orbit (K = 42, real
# density, factor 2, h = 0.2 mm, one period; ~35 min on one core):
# JEFFERY_TOLERANCE_RUNS lists tag:params (comma-separated).
jeffery_tolerance() {
  local dir=reports/data/jeffery/tolerance
  mkdir -p "$dir"
  for spec in ${JEFFERY_TOLERANCE_RUNS:-tol1e-6_diagonal:implicit_tolerance=1e-6,implicit_preconditioner=diagonal \
              tol1e-6_laplacian:implicit_tolerance=1e-6 tol1e-7_laplacian:implicit_tolerance=1e-7 \
              tol1e-8_diagonal:implicit_tolerance=1e-8,implicit_preconditioner=diagonal \
              tol1e-8_laplacian:implicit_tolerance=1e-8 tol1e-10_laplacian:implicit_tolerance=1e-10 \
              tol1e-8_dt0.89:implicit_tolerance=1e-8,dt_safety=0.89 tol1e-8_dt0.91:implicit_tolerance=1e-8,dt_safety=0.91 \
              tol1e-8_dt0.45:implicit_tolerance=1e-8,dt_safety=0.45 \
              tol1e-8_jitter_s1:implicit_tolerance=1e-8,jitter=0.01,seed=1 \
              tol1e-8_jitter_s2:implicit_tolerance=1e-8,jitter=0.01,seed=2 \
              tol1e-8_jitter_s3:implicit_tolerance=1e-8,jitter=0.01,seed=3 \
              tol1e-8_jitter_s4:implicit_tolerance=1e-8,jitter=0.01,seed=4}; do
    local tag=${spec%%:*} params=${spec#*:}
    # shellcheck disable=SC2086
    jeffery_run "out/report_jeffery_tolerance/$tag" "$dir" "$tag" h=0.2e-3 Re=0.0042 sound_speed=1.95 \
      integrator=imex implicit_acoustic_factor=2 periods=1 ${params//,/ }
  done
}
# The imex solve's preconditioners (docs/integrators.md) on short windows of
# the Jeffery scene: IMEX_PRECONDITIONER_RUNS lists label:h:periods:params
# (params comma-separated), each run with the diagonal and the Laplacian
# preconditioner on IMEX_PRECONDITIONER_THREADS threads, then the crowded 3D
# anisotropy cell. Timings: take them on an otherwise idle machine (~12 min).
imex_preconditioner() {
  local dir=reports/data/jeffery/integrators
  mkdir -p "$dir"
  echo "case,h,periods,preconditioner,threads,steps,wall_time_s,operator_applications_per_step,max_angle_error_deg" \
    > "$dir/preconditioner.csv"
  for spec in ${IMEX_PRECONDITIONER_RUNS:-K42_factor2_real_density:0.1e-3:0.02:Re=0.0042,sound_speed=1.95,implicit_acoustic_factor=2 \
              K42_factor2_real_density:0.05e-3:0.005:Re=0.0042,sound_speed=1.95,implicit_acoustic_factor=2 \
              K1000_factor10_real_density:0.1e-3:0.03:Re=0.0042 \
              K1000_factor10_real_density:0.05e-3:0.005:Re=0.0042 \
              K1000_factor10_Re0.1:0.05e-3:0.01:Re=0.1}; do
    local label h periods params
    IFS=: read -r label h periods params <<< "$spec"
    for threads in ${IMEX_PRECONDITIONER_THREADS:-1 2}; do
      for pc in diagonal laplacian; do
        local out=out/report_imex_preconditioner/${label}_h${h}_${pc}_t$threads
        # shellcheck disable=SC2086
        "$build"/slurry run studies/jeffery.lua h="$h" periods="$periods" integrator=imex \
          implicit_preconditioner="$pc" ${params//,/ } --threads "$threads" --out "$out" --quiet
        python3 -c "import json; r = json.load(open('$out/summary.json'))['results']; \
print('$label,$h,$periods,$pc,$threads,%d,%.4f,%.3f,%.6f' % (r['steps'], r['wall_time_s'], \
r['operator_applications_per_step'], r['max_angle_error_deg']))" >> "$dir/preconditioner.csv"
      done
    done
  done
  # A crowded 3D scene at a real density: the reduced anisotropy cell (27
  # spheroids, r = 1.5, 22%, 4913 particles, rho0 = 1000 kg/m^3); "periods"
  # is the strain here and the last column the mean projected angle.
  for threads in ${IMEX_PRECONDITIONER_THREADS:-1 2}; do
    for pc in diagonal laplacian; do
      local out=out/report_imex_preconditioner/anisotropy_${pc}_t$threads
      "$build"/slurry run studies/anisotropy.lua n=27 h=8.75e-6 aspect=1.5 Re=4.375e-5 integrator=imex \
        strain=0.004 transient=0 samples_per_strain=1000 implicit_preconditioner="$pc" \
        --threads "$threads" --out "$out" --quiet
      python3 -c "import json; r = json.load(open('$out/summary.json'))['results']; \
print('anisotropy_27_spheroids_real_density,8.75e-6,0.004,$pc,$threads,%d,%.4f,%.3f,%.6f' % (r['steps'], \
r['wall_time_s'], r['operator_applications_per_step'], r['phi_sim']))" >> "$dir/preconditioner.csv"
    done
  done
}
# One studies/batchelor.lua run into OUT with the study's NAME=VALUE
# parameters (and any --option after them), one thread. With RESUME set, a
# run whose summary.json says ok and whose parameters equal these (numbers
# to 1e-12; checkpoint_every aside) is not run again, and one with a
# checkpoint in OUT resumes from it. BATCHELOR_CHECKPOINT=N: a checkpoint
# every N steps.
batchelor_run() {  # out name=value... [--option ...]
  local out=$1 resume=()
  shift
  if [ -n "${RESUME:-}" ] && [ -f "$out/summary.json" ] && python3 - "$out/summary.json" "$@" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
p = s.get("parameters", {})
def same(k, v):
    if k not in p or k == "checkpoint_every":
        return True
    try:
        return abs(float(p[k]) - float(v)) <= 1e-12 * abs(float(v))
    except (TypeError, ValueError):
        return str(p[k]) == v
pairs = [a.split("=", 1) for a in sys.argv[2:] if "=" in a and not a.startswith("-")]
sys.exit(0 if s.get("status") == "ok" and all(same(k, v) for k, v in pairs) else 1)
PY
  then
    echo "batchelor: $out already done with these parameters, not run again" >&2
    return
  fi
  if [ -n "${RESUME:-}" ] && [ -f "$out/checkpoint.slcp" ]; then resume=(--resume "$out/checkpoint.slcp"); fi
  "$build"/slurry run studies/batchelor.lua "$@" checkpoint_every="${BATCHELOR_CHECKPOINT:-0}" --out "$out" --quiet \
    "${resume[@]}"
}
# The suspension-viscosity report: studies/batchelor.lua over the paper's
# volume fractions, at each resolution in BATCHELOR_ACROSS (sphere diameter /
# dx), in a cell of BATCHELOR_BOX; phi = 0 first, its measured viscosity
# normalises the others (the solvent at the same resolution). Runs go two at a
# time (BATCHELOR_JOBS); the reduced default takes ~1 h on 2 cores.
# BATCHELOR_CHECKPOINT=N writes a checkpoint every N steps
# (out/report_batchelor/across<A>/phi<phi>/checkpoint.slcp); with RESUME=1 a run
# whose folder holds one continues from it (the same parameters; its result is
# bit-identical to an uninterrupted run), and a run whose summary.json says ok
# with the same phi, h, box and strain is not run again: a sweep at 8 across
# (~8 h on one core) can span sessions.
# batchelor_sweep ACROSS BOX SEED DATA_DIR OUT_ROOT: phi = 0, then the
# fractions of BATCHELOR_PHI, BATCHELOR_JOBS at a time, each normalised by
# that phi = 0 run's viscosity.
# BATCHELOR_SWEEP_SHIFTING, if set, is every run's particle-shifting strength
# (the study's default otherwise).
batchelor_sweep() {
  local across=$1 box=$2 seed=$3 dir=$4 root=$5
  local d=0.32e-3 strain=${BATCHELOR_STRAIN:-3}
  local jobs=${BATCHELOR_JOBS:-2} h
  h=$(python3 -c "print($d / $across)")
  mkdir -p "$dir"
  run_one() {  # phi [eta_solvent]
    local out=$root/phi$1
    # What the study's defaults were when these sets ran (placement gap dx, symmetric pressure gradient, no contacts).
    batchelor_run "$out" phi="$1" h="$h" box="$box" strain="$strain" seed="$seed" \
      min_gap="$h" pressure_gradient=symmetric contact_range=0 shifting="${BATCHELOR_SWEEP_SHIFTING:-0.5}" \
      eta_solvent="${2:-0}" --threads 1
    cp "$out/stress.csv" "$dir/stress_phi$1.csv"
    cp "$out/summary.json" "$dir/summary_phi$1.json"
  }
  run_one 0
  local eta_s
  eta_s=$(python3 -c "import json; print(json.load(open('$dir/summary_phi0.json'))['results']['eta_eff'])")
  for phi in ${BATCHELOR_PHI:-0.015 0.03 0.045 0.06 0.075}; do
    wait_for_slot "$jobs"
    run_one "$phi" "$eta_s" &
  done
  wait
}
batchelor() {
  for across in ${BATCHELOR_ACROSS:-6 4}; do
    batchelor_sweep "$across" "${BATCHELOR_BOX:-1.28e-3}" 1 reports/data/batchelor/across$across \
      out/report_batchelor/across$across
  done
}
# Does the total-stress estimator's agreement at a resolution survive a
# stronger particle shifting? (At 4 across over strain 10 the fluid's excess
# over eta_s rate followed the shifting: the long runs below.) The sweep at
# BATCHELOR_SHIFTED_ACROSS (default 8) with shifting BATCHELOR_SHIFTED_A
# (default 1.5), its own phi = 0 run normalising it: ~1.5 h on 2 cores at 8
# across; with BATCHELOR_CHECKPOINT and RESUME=1 it can span sessions.
batchelor_shifted() {
  local across=${BATCHELOR_SHIFTED_ACROSS:-8} A=${BATCHELOR_SHIFTED_A:-1.5}
  BATCHELOR_SWEEP_SHIFTING=$A batchelor_sweep "$across" "${BATCHELOR_BOX:-1.28e-3}" 1 \
    reports/data/batchelor/across${across}_A$A out/report_batchelor/across${across}_A$A
}
# Is the sweep's remaining difference the cell size or the placement? The
# same sweep at BATCHELOR_CELL_ACROSS (default 4: ~35 s a run in the 1.28 mm
# cell, ~2 min in 1.92 mm, ~5 min in 2.56 mm on one core) in other cells and
# with other seeds: BATCHELOR_CELL_RUNS lists box:seed (default 1.92 mm and
# 2.56 mm with seed 1, and seeds 2-4 in the 1.28 mm cell; ~40 min on 2 cores).
batchelor_cells() {
  local across=${BATCHELOR_CELL_ACROSS:-4}
  for spec in ${BATCHELOR_CELL_RUNS:-1.92e-3:1 2.56e-3:1 1.28e-3:2 1.28e-3:3 1.28e-3:4}; do
    local box seed tag
    IFS=: read -r box seed <<< "$spec"
    tag=across${across}_box${box}_seed$seed
    batchelor_sweep "$across" "$box" "$seed" reports/data/batchelor/cells/$tag out/report_batchelor/cells/$tag
  done
}
# Is there a steady state? The 4-across sweep's phi = 0.045 and 0.075 runs
# (seed 1, the 1.28 mm cell, normalised by that sweep's phi = 0 viscosity)
# over BATCHELOR_LONG_STRAIN (default 10) strain units: ~4 min each on one
# core, two at a time; the report splits the stress into its parts strain
# unit by strain unit. BATCHELOR_LONG_SHIFTING (default 0.5, the study's)
# lists particle-shifting strengths: does the fluid's pressure part follow
# how strongly the fluid is kept ordered? (files tagged _A<strength> for
# strengths other than 0.5) BATCHELOR_LONG_ACROSS (default 4) picks the
# sweep (its phi = 0 run normalises): at 8 across the data go to
# reports/data/batchelor/long_across8/ (strain 6: ~35-50 min a run on one core).
# BATCHELOR_LONG_PRESSURE=renormalised runs the study's pressure_gradient =
# renormalised instead (data in long[_across<A>]_renormalised/); it first runs
# its own pure fluid to strain 1.5 (the sheared lattice repeats every unit of
# strain, so strain 0.5-1.5 is its exact mean) and normalises by that.
# BATCHELOR_LONG_CONTACT=<range in m> turns on the spheres' contact repulsion
# (batchelor.lua's contact_range, strength BATCHELOR_LONG_CONTACT_STRENGTH,
# default 10; data in <the set's folder>_contact<range>/, normalised by the
# set's own solvent run where it has one).
batchelor_long() {
  local across=${BATCHELOR_LONG_ACROSS:-4} dir=reports/data/batchelor/long d=0.32e-3 h eta_s
  local pg=${BATCHELOR_LONG_PRESSURE:-symmetric}
  [ "$across" = 4 ] || dir=reports/data/batchelor/long_across$across
  local contact=${BATCHELOR_LONG_CONTACT:-0} solvent_dir
  [ "$pg" = symmetric ] || dir=${dir}_$pg
  solvent_dir=$dir
  [ "$contact" = 0 ] || dir=${dir}_contact$contact
  h=$(python3 -c "print($d / $across)")
  mkdir -p "$dir"
  if [ "$pg" = symmetric ]; then
    eta_s=$(python3 -c "import json; print(json.load(open('reports/data/batchelor/across$across/summary_phi0.json'))['results']['eta_eff'])")
  elif [ "$solvent_dir" != "$dir" ] && [ -f "$solvent_dir/summary_phi0.json" ]; then
    # The contact repulsion acts between spheres only: the solvent is the set's without it.
    cp "$solvent_dir/stress_phi0.csv" "$solvent_dir/summary_phi0.json" "$dir/"
    eta_s=$(python3 -c "import json; print(json.load(open('$dir/summary_phi0.json'))['results']['eta_eff'])")
  else
    out=out/report_batchelor/$(basename "$dir")/phi0
    "$build"/slurry run studies/batchelor.lua phi=0 h="$h" box=1.28e-3 strain=1.5 pressure_gradient="$pg" \
      --threads "${BATCHELOR_FLUID_THREADS:-2}" --out "$out" --quiet
    cp "$out/stress.csv" "$dir/stress_phi0.csv"
    cp "$out/summary.json" "$dir/summary_phi0.json"
    eta_s=$(python3 -c "import json; print(json.load(open('$dir/summary_phi0.json'))['results']['eta_eff'])")
  fi
  for A in ${BATCHELOR_LONG_SHIFTING:-0.5}; do
    for phi in ${BATCHELOR_LONG_PHI:-0.045 0.075}; do
      wait_for_slot "${BATCHELOR_JOBS:-2}"
      (
        tag=phi$phi
        [ "$A" = 0.5 ] || tag=${tag}_A$A
        out=out/report_batchelor/$(basename "$dir")/$tag
        "$build"/slurry run studies/batchelor.lua phi="$phi" h="$h" box=1.28e-3 strain="${BATCHELOR_LONG_STRAIN:-10}" \
          shifting="$A" pressure_gradient="$pg" eta_solvent="$eta_s" contact_range="$contact" min_gap="$h" \
          contact_strength="${BATCHELOR_LONG_CONTACT_STRENGTH:-10}" --threads 1 --out "$out" --quiet
        cp "$out/stress.csv" "$dir/stress_$tag.csv"
        cp "$out/summary.json" "$dir/summary_$tag.json"
      ) &
    done
  done
  wait
}
# The orbit's sensitivity to its start against the smoothing length and the
# damping strength: h = 1.5 dx averages each pair sum over ~2.3x the
# neighbours of h = dx (2D); at dx = 0.05 mm with imex also h = dx at
# strengths 1.5 and 2 (the imex_paper ensemble is strength 1).
# JEFFERY_SMOOTH_RUNS lists dx:h:strength:seed[:factor] (seed 0: the exact
# lattice, else a start jittered by 1% of dx with that seed; factor: imex at
# that implicit_acoustic_factor, else explicit); data in
# reports/data/jeffery/smoothing/. Explicit: ~30 s a run at dx = 0.2 mm, ~6 min
# at 0.1 mm; imex factor 30 at 0.05 mm: ~10 min (one core each); JEFFERY_JOBS
# (default 2) at a time.
jeffery_smoothing() {
  local dir=reports/data/jeffery/smoothing spec dx h st seed factor tag out
  mkdir -p "$dir"
  for spec in ${JEFFERY_SMOOTH_RUNS:-0.2e-3:0.3e-3:1:1 0.2e-3:0.3e-3:1:2 0.2e-3:0.3e-3:1:3 0.2e-3:0.3e-3:1:4 \
      0.2e-3:0.3e-3:1.5:1 0.2e-3:0.3e-3:1.5:2 0.2e-3:0.3e-3:1.5:3 0.2e-3:0.3e-3:1.5:4 \
      0.1e-3:0.15e-3:1.5:1 0.1e-3:0.15e-3:1.5:2 0.1e-3:0.15e-3:1.5:3 0.1e-3:0.15e-3:1.5:4 0.1e-3:0.15e-3:1.5:0 \
      0.05e-3:0.075e-3:1.5:1:30 0.05e-3:0.075e-3:1.5:2:30 0.05e-3:0.075e-3:1.5:3:30 0.05e-3:0.075e-3:1:1:30 \
      0.05e-3:0.05e-3:1.5:1:30 0.05e-3:0.05e-3:1.5:2:30 0.05e-3:0.05e-3:1.5:3:30 0.05e-3:0.05e-3:1.5:4:30 \
      0.05e-3:0.05e-3:1.5:5:30 0.05e-3:0.05e-3:2:1:30 0.05e-3:0.05e-3:2:2:30}; do
    IFS=: read -r dx h st seed factor <<< "$spec"
    local params=(h="$h" dx="$dx" stabilisation="$st")
    tag="dx${dx}_h${h}_s${st}"
    if [ -n "$factor" ]; then params+=(integrator=imex implicit_acoustic_factor="$factor"); tag="${tag}_imex$factor"; fi
    if [ "$seed" = 0 ]; then tag="${tag}_lattice"; else params+=(jitter=0.01 seed="$seed"); tag="${tag}_seed$seed"; fi
    out=out/report_jeffery_smoothing/$tag
    wait_for_slot "${JEFFERY_JOBS:-2}"
    jeffery_run "$out" "$dir" "$tag" "${params[@]}" &
  done
  wait
}
# The same spheres at every resolution: with the study's default gap of dx the
# placement's draws change with dx (861aa00), so the sweeps above extrapolate
# over different configurations. Here the smallest placement gap is
# BATCHELOR_FIXED_GAP metres (default 0.04e-3 = d/8) at every d/dx in
# BATCHELOR_FIXED_ACROSS (default 8 6 4), pressure gradient renormalised,
# contact repulsion from BATCHELOR_FIXED_CONTACT (default 0.02e-3 = d/16, strength 10),
# strain BATCHELOR_FIXED_STRAIN (default 3), the 1.28 mm cell, seed 1. Data in
# reports/data/batchelor/fixed_across<A>/, normalised by the renormalised
# solvent of long[_across<A>]_renormalised/ where there is one (its own
# strain-1.5 run otherwise: no spheres, so nothing to place). The fractions
# of all resolutions go through one queue, longest first, BATCHELOR_JOBS
# (default 2) at a time: ~1 h on 2 cores for 8, 6, 4 across.
# The suspension viscosity against the shifting strength A (the Jeffery
# orbit moves by -3.4 points per unit A): seed 1's spheres at phi 0.075 and
# the solvent, at 4 and 6 across (BATCHELOR_SHIFTING_ACROSS), A in
# BATCHELOR_SHIFTING_A (default 0.25 0.5 1), strain 1.5; data in
# reports/data/batchelor/shifting/; ~15 s (4 across) and ~2.5 min (6 across) a run.
batchelor_shifting() {
  local d=0.32e-3 dir=reports/data/batchelor/shifting across A phi tag
  mkdir -p "$dir"
  for across in ${BATCHELOR_SHIFTING_ACROSS:-6 4}; do
    for A in ${BATCHELOR_SHIFTING_A:-0.25 0.5 1}; do
      for phi in 0.075 0; do
        tag=across${across}_A${A}_phi$phi
        wait_for_slot "${BATCHELOR_JOBS:-2}"
        (
          "$build"/slurry run studies/batchelor.lua phi="$phi" h="$(python3 -c "print($d / $across)")" box=1.28e-3 \
            strain=1.5 seed=1 min_gap=0.04e-3 pressure_gradient=renormalised contact_range=0.02e-3 \
            contact_strength=10 shifting="$A" --threads 1 --out "out/report_batchelor_shifting/$tag" --quiet
          cp "out/report_batchelor_shifting/$tag/stress.csv" "$dir/stress_$tag.csv"
          cp "out/report_batchelor_shifting/$tag/summary.json" "$dir/summary_$tag.json"
        ) &
      done
    done
  done
  wait
}
batchelor_fixed() {
  local d=0.32e-3 gap=${BATCHELOR_FIXED_GAP:-0.04e-3} contact=${BATCHELOR_FIXED_CONTACT:-0.02e-3}
  local strain=${BATCHELOR_FIXED_STRAIN:-3} across dir solvent out
  # BATCHELOR_FIXED_SEED=N: another placement (the spheres' centres), in
  # fixed_across<A>_seed<N>/, to tell the placement's part of the spread.
  local seed=${BATCHELOR_FIXED_SEED:-1} suffix=""
  [ "$seed" = 1 ] || suffix=_seed$seed
  declare -A eta h
  # BATCHELOR_CHECKPOINT=N and RESUME=1: batchelor_run.
  for across in ${BATCHELOR_FIXED_ACROSS:-8 6 4}; do
    dir=reports/data/batchelor/fixed_across$across$suffix
    solvent=reports/data/batchelor/long_across${across}_renormalised
    [ "$across" = 4 ] && solvent=reports/data/batchelor/long_renormalised
    # The solvent has no spheres to place: another seed's set takes the first one's.
    [ -n "$suffix" ] && [ ! -f "$solvent/summary_phi0.json" ] && solvent=reports/data/batchelor/fixed_across$across
    h[$across]=$(python3 -c "print($d / $across)")
    mkdir -p "$dir"
    if [ -f "$solvent/summary_phi0.json" ]; then
      cp "$solvent/stress_phi0.csv" "$solvent/summary_phi0.json" "$dir/"
    else
      out=out/report_batchelor/fixed_across$across/phi0
      batchelor_run "$out" phi=0 h="${h[$across]}" box=1.28e-3 strain=1.5 pressure_gradient=renormalised \
        --threads "${BATCHELOR_FLUID_THREADS:-2}"
      cp "$out/stress.csv" "$dir/stress_phi0.csv"
      cp "$out/summary.json" "$dir/summary_phi0.json"
    fi
    eta[$across]=$(python3 -c "import json; print(json.load(open('$dir/summary_phi0.json'))['results']['eta_eff'])")
  done
  for across in ${BATCHELOR_FIXED_ACROSS:-8 6 4}; do
    for phi in ${BATCHELOR_FIXED_PHI:-0.075 0.06 0.045 0.03 0.015}; do
      wait_for_slot "${BATCHELOR_JOBS:-2}"
      (
        dir=reports/data/batchelor/fixed_across$across$suffix
        out=out/report_batchelor/fixed_across$across$suffix/phi$phi
        batchelor_run "$out" phi="$phi" h="${h[$across]}" box=1.28e-3 \
          strain="$strain" seed="$seed" min_gap="$gap" pressure_gradient=renormalised contact_range="$contact" \
          contact_strength=10 eta_solvent="${eta[$across]}" --threads 1
        cp "$out/stress.csv" "$dir/stress_phi$phi.csv"
        cp "$out/summary.json" "$dir/summary_phi$phi.json"
      ) &
    done
  done
  wait
}
# The solvent disordered: the same cell without spheres (renormalised
# pressure gradient, as batchelor_fixed) started from a lattice jittered by
# BATCHELOR_JITTER (default 0.1 0.25) of dx at each d/dx in
# BATCHELOR_JITTER_ACROSS (default 4 6 8), strain 3: how much the SPH fluid's
# viscosity depends on its particles' arrangement, against the lattice solvent
# that normalises every suspension run. Data in
# reports/data/batchelor/solvent_jitter/; ~20 min on 2 cores.
batchelor_solvent_jitter() {
  local d=0.32e-3 dir=reports/data/batchelor/solvent_jitter across j out
  mkdir -p "$dir"
  for across in ${BATCHELOR_JITTER_ACROSS:-8 6 4}; do
    for j in ${BATCHELOR_JITTER:-0.25 0.1}; do
      wait_for_slot "${BATCHELOR_JOBS:-2}"
      (
        out=out/report_batchelor/solvent_jitter/across${across}_j$j
        "$build"/slurry run studies/batchelor.lua phi=0 h="$(python3 -c "print($d / $across)")" box=1.28e-3 strain=3 \
          pressure_gradient=renormalised jitter="$j" seed=1 --threads 1 --out "$out" --quiet
        cp "$out/stress.csv" "$dir/stress_across${across}_j$j.csv"
        cp "$out/summary.json" "$dir/summary_across${across}_j$j.json"
      ) &
    done
  done
  wait
}
# The dilute limit behind it: one sphere in a cell of 3 diameters at each
# resolution in BATCHELOR_DILUTE (diameter / dx): the Einstein coefficient's
# convergence in dx (~40 min on 1 core with 10 across).
# One sphere in a cell of 3 diameters, strain DILUTE_STRAIN (default 1) from
# 0.2 (d / dx = across):
# dilute_sphere DIR TAG ACROSS [name=value ...], writing DIR/{stress,summary}_TAG.
dilute_sphere() {
  local dir=$1 tag=$2 across=$3 d=0.32e-3 h box out
  shift 3
  h=$(python3 -c "print($d / $across)")
  box=$(python3 -c "print(3 * $d)")
  out=out/report_batchelor/$(basename "$dir")/$tag
  "$build"/slurry run studies/batchelor.lua n=1 h="$h" box="$box" strain="${DILUTE_STRAIN:-1}" transient=0.2 min_gap="$h" \
    contact_range=0 "$@" \
    --threads 1 --out "$out" --quiet
  cp "$out/stress.csv" "$dir/stress_$tag.csv"
  cp "$out/summary.json" "$dir/summary_$tag.json"
}
batchelor_dilute() {
  local dir=reports/data/batchelor/dilute
  mkdir -p "$dir"
  for across in ${BATCHELOR_DILUTE:-4 5 6 8 10}; do
    dilute_sphere "$dir" "across$across" "$across" pressure_gradient=symmetric
  done
}
# The dilute coefficient against the stiffness K = rho0 c0^2 / (eta rate):
# one sphere as in batchelor_dilute, with c0 set by hand (0: automatic, K =
# 1000 at Re 0.1). BATCHELOR_K_RUNS lists across:c0 (8 across: ~5-10 min each
# on one core; the rest seconds to a minute).
batchelor_stiffness() {
  local dir=reports/data/batchelor/dilute_stiffness
  mkdir -p "$dir"
  for spec in ${BATCHELOR_K_RUNS:-4:0.008 4:0.0164 4:0.0253 4:0 4:0.16 4:0.32 6:0 6:0.16 6:0.32 8:0 8:0.16}; do
    local across c0
    IFS=: read -r across c0 <<< "$spec"
    dilute_sphere "$dir" "across${across}_c$c0" "$across" sound_speed="$c0" pressure_gradient=symmetric
  done
}
# The dilute sphere against the stabilised operator's damping strength: one
# sphere in a cell of 3 diameters, renormalised pressure gradient, strain 6
# (does the stress drift over strain, and with what?). BATCHELOR_STAB_RUNS
# lists across:strength[:dt_safety] (6 across: ~2-5 min each on one core;
# the damping shortens the viscous step, and 6:0.5:0.3375 takes the steps
# of strength 2 at strength 0.5, to tell the two apart). BATCHELOR_STAB_STRAIN
# (default 6) shortens the runs (files tagged _strain<S>): at strain 1 the
# resolution series of each strength (8 across: ~10-30 min a run).
batchelor_stabilisation() {
  local dir=reports/data/batchelor/dilute_stabilisation
  mkdir -p "$dir"
  for spec in ${BATCHELOR_STAB_RUNS:-4:1 6:0.5 6:1 6:2 6:0.5:0.3375}; do
    local across st dts
    IFS=: read -r across st dts <<< "$spec"
    local strain=${BATCHELOR_STAB_STRAIN:-6}
    local tag="across${across}_s$st${dts:+_dt$dts}"
    [ "$strain" = 6 ] || tag=${tag}_strain$strain
    DILUTE_STRAIN=$strain dilute_sphere "$dir" "$tag" "$across" \
      pressure_gradient=renormalised stabilisation="$st" dt_safety="${dts:-0.9}"
  done
}
# The torque-free disk's (and sphere's) spin against the fluid's disorder:
# studies/spin.lua, cell 4 d, Re_p = 1, strain 10 (late mean over 5-10),
# jittered starts (1% of dx). SPIN_RUNS lists dim:n:A:seed[:k=v,...]
# (default: the disk 10 and 20 across at A = 0, 0.5, 1, 2, 4, seeds 1-3; at
# 10 across and A = 0.5 the fluid next to the body only and away from it
# only, the stress_tensor and central operators, the stabilised one's
# damping at 0.25 and 2, the renormalised pressure gradient, and h = 1.5 dx
# at A = 0.5 and 2; at Re_p = 0.1 (nearer Stokes flow: a free cylinder's
# spin falls with Re_p, Mikulencak & Morris 2004) A = 0, 0.5, 2 at h = dx and
# A = 0.5, 2 at h = 1.5 dx, and 20 across at h = 1.5 dx (seeds 1-2); the sphere
# 8 across at A = 0.5 and 2 to strain 4; the study's defaults, Re_p = 0.1,
# h = 1.5 dx and imex, for the disk 10 across at A = 0.5 and 2, at Re_p =
# 0.01, in a cell of 8 d (at the automatic c0, Mach 0.08, and at c0 = 1 m/s,
# the 4 d cell's Mach 0.04), in the 4 d cell at c0 = 0.25 m/s (Mach 0.08)
# and at h = 1.25, 2 and 2.5 dx (A = 0.5, seed 1; the damping at 0.25 and 2,
# seeds 1-2; the renormalised pressure gradient, explicit, seed 1; the
# spurious-torque diagnosis at h = 1.5 dx and at the old defaults, seed 1;
# a disk 10^4 times denser than the fluid, which keeps its start spin, so
# its torque is the fluid's on a disk turning at -rate/2 (h = 1.5 dx 10
# across, seeds 1-3, and 20 across, h = 2 dx and h = dx, seed 1; at h = 1.5
# dx, seed 1, the fluid next to it unshifted or shifted along it only, the
# damping at 0.25, A = 2, A = 0 to strain 4, the renormalised pressure
# gradient, explicit, the 8 d cell at two c0 and Re_p = 0.01):
# what the ~1% deficit left at h = 1.5 dx is not), and the sphere 10 across
# at A = 0.5; and the stiffness set, listed where it is built below);
# data in reports/data/jeffery/spin/; ~10 s (10
# across), ~80 s (20 across), ~3 min (sphere 8 across), ~45 min (sphere 10
# across, imex) a run on one core.
spin_disorder() {
  local dir=reports/data/jeffery/spin spec dimn n A seed extra tag runs=
  mkdir -p "$dir"
  for n in 10 20; do
    for A in 0 0.5 1 2 4; do
      for seed in 1 2 3; do runs="$runs 2:$n:$A:$seed"; done
    done
  done
  for seed in 1 2 3; do
    runs="$runs 2:10:0.5:$seed:shifting_near_bodies=none 2:10:0.5:$seed:shifting_away_from_bodies=none"
    runs="$runs 2:10:0.5:$seed:viscosity_model=stress_tensor 2:10:0.5:$seed:viscosity_model=central"
    runs="$runs 2:10:0.5:$seed:stabilisation=0.25 2:10:0.5:$seed:stabilisation=2"
    runs="$runs 2:10:0.5:$seed:pressure_gradient=renormalised"
    runs="$runs 2:10:0.5:$seed:h_over_dx=1.5 2:10:2:$seed:h_over_dx=1.5"
    for A in 0 0.5 2; do runs="$runs 2:10:$A:$seed:Re=0.1"; done
    runs="$runs 2:10:0.5:$seed:Re=0.1,h_over_dx=1.5 2:10:2:$seed:Re=0.1,h_over_dx=1.5"
  done
  runs="$runs 2:20:0.5:1:Re=0.1,h_over_dx=1.5 2:20:0.5:2:Re=0.1,h_over_dx=1.5"
  runs="$runs 3:8:0.5:1:strain=4 3:8:2:1:strain=4"
  for seed in 1 2 3; do
    runs="$runs 2:10:0.5:$seed:Re=0.1,h_over_dx=1.5,integrator=imex 2:10:2:$seed:Re=0.1,h_over_dx=1.5,integrator=imex"
  done
  runs="$runs 2:10:0.5:1:Re=0.01,h_over_dx=1.5,integrator=imex 2:10:0.5:1:box=8,Re=0.1,h_over_dx=1.5,integrator=imex"
  for hr in 1.25 2 2.5; do runs="$runs 2:10:0.5:1:Re=0.1,h_over_dx=$hr,integrator=imex"; done
  runs="$runs 2:10:0.5:1:box=8,sound_speed=1,Re=0.1,h_over_dx=1.5,integrator=imex"
  runs="$runs 2:10:0.5:1:sound_speed=0.25,Re=0.1,h_over_dx=1.5,integrator=imex"
  for st in 0.25 2; do
    for seed in 1 2; do runs="$runs 2:10:0.5:$seed:stabilisation=$st,Re=0.1,h_over_dx=1.5,integrator=imex"; done
  done
  runs="$runs 2:10:0.5:1:pressure_gradient=renormalised,Re=0.1,h_over_dx=1.5"
  runs="$runs 2:10:0.5:1:torque_diagnosis=true,Re=0.1,h_over_dx=1.5,integrator=imex 2:10:0.5:1:torque_diagnosis=true"
  local heavy=body_density_ratio=10000,Re=0.1
  for seed in 1 2 3; do runs="$runs 2:10:0.5:$seed:$heavy,h_over_dx=1.5,integrator=imex"; done
  runs="$runs 2:20:0.5:1:$heavy,h_over_dx=1.5,integrator=imex 2:10:0.5:1:$heavy,h_over_dx=2,integrator=imex"
  runs="$runs 2:10:0.5:1:$heavy,integrator=imex"
  for v in shifting_near_bodies=none shifting_near_bodies=tangential stabilisation=0.25; do
    runs="$runs 2:10:0.5:1:$heavy,h_over_dx=1.5,integrator=imex,$v"
  done
  runs="$runs 2:10:2:1:$heavy,h_over_dx=1.5,integrator=imex 2:10:0:1:$heavy,h_over_dx=1.5,integrator=imex,strain=4"
  runs="$runs 2:10:0.5:1:$heavy,h_over_dx=1.5,pressure_gradient=renormalised"
  # (the renormalised gradient with imex, held and free, at K = 1000 and 1e4; make_reports _spin_stiffness)
  for hv in "$heavy," Re=0.1,; do
    runs="$runs 2:10:0.5:1:${hv}h_over_dx=1.5,integrator=imex,pressure_gradient=renormalised"
    runs="$runs 2:10:0.5:1:${hv}sound_speed=1.5811,h_over_dx=1.5,integrator=imex,pressure_gradient=renormalised"
  done
  runs="$runs 2:10:0.5:1:$heavy,h_over_dx=1.5,integrator=imex,box=8 2:10:0.5:1:$heavy,h_over_dx=1.5,integrator=imex,box=8,sound_speed=1"
  runs="$runs 2:10:0.5:1:body_density_ratio=10000,Re=0.01,h_over_dx=1.5,integrator=imex"
  runs="$runs 3:10:0.5:1:Re=0.1,h_over_dx=1.5,integrator=imex"
  # The stiffness set (make_reports _spin_stiffness): c0 = 1.5811 m/s (Mach
  # 0.013) at Re_p = 0.1 and 0.03, c0 = 0.25 m/s (K = 250) at Re_p = 0.1, the automatic c0 at Re_p = 0.03 and 0.01,
  # c0 = 0.5 m/s at Re_p = 0.01 (K = 100) and 5 m/s at Re_p = 0.1 (K = 1e5),
  # held and free; the step (imex factors and explicit) and a background
  # pressure, held, one start.
  local wide=h_over_dx=1.5,integrator=imex hv
  for seed in 1 2 3; do
    for hv in body_density_ratio=10000, ""; do
      runs="$runs 2:10:0.5:$seed:${hv}Re=0.1,sound_speed=1.5811,$wide 2:10:0.5:$seed:${hv}Re=0.03,sound_speed=1.5811,$wide"
      runs="$runs 2:10:0.5:$seed:${hv}Re=0.03,$wide 2:10:0.5:$seed:${hv}Re=0.01,sound_speed=0.5,$wide"
      [[ $seed != 1 ]] && runs="$runs 2:10:0.5:$seed:${hv}Re=0.01,$wide"
      [[ $seed != 3 ]] && runs="$runs 2:10:0.5:$seed:${hv}Re=0.1,sound_speed=5,$wide"
    done
  done
  # c0 = 0.25 m/s at Re_p = 0.1 (K = 250, c0 h / nu 1.5): held, seeds 1-3, and free, seeds 2-3 (seed 1
  # is the older sections' sound_speed=0.25 probe)
  for seed in 1 2 3; do
    runs="$runs 2:10:0.5:$seed:body_density_ratio=10000,Re=0.1,sound_speed=0.25,$wide"
    [[ $seed != 1 ]] && runs="$runs 2:10:0.5:$seed:Re=0.1,sound_speed=0.25,$wide"
  done
  runs="$runs 2:10:0.5:1:$heavy,sound_speed=1.5811,h_over_dx=1.5,integrator=explicit"
  runs="$runs 2:10:0.5:1:$heavy,sound_speed=0.5,h_over_dx=1.5,integrator=explicit"
  for f in 1 3.162; do runs="$runs 2:10:0.5:1:$heavy,sound_speed=1.5811,$wide,implicit_acoustic_factor=$f"; done
  for f in 1 3.162 20; do runs="$runs 2:10:0.5:1:$heavy,sound_speed=0.5,$wide,implicit_acoustic_factor=$f"; done
  for pb in 0.5 2.5; do
    runs="$runs 2:10:0.5:1:$heavy,$wide,background_pressure=$pb 2:10:0.5:1:Re=0.1,$wide,background_pressure=$pb"
  done
  for spec in ${SPIN_RUNS:-$runs}; do
    extra=
    IFS=: read -r dimn n A seed extra <<< "$spec"
    tag=${dimn}d_n${n}_A${A}_seed$seed${extra:+_${extra//[=,]/_}}
    # The runs' tags name what differs from Re_p = 1, h = dx, explicit,
    # strain 10 (the study's defaults when they were made).
    for kv in strain=10 Re=1 h_over_dx=1 integrator=explicit; do
      [[ ",$extra" == *,${kv%%=*}=* ]] || extra=${extra:+$extra,}$kv
    done
    wait_for_slot "${JEFFERY_JOBS:-2}"
    (
      out=out/report_spin/$tag
      # shellcheck disable=SC2086
      "$build"/slurry run studies/spin.lua dim="$dimn" n="$n" shifting="$A" seed="$seed" jitter=0.01 \
        ${extra//,/ } --threads 1 --out "$out" --quiet
      cp "$out/spin.csv" "$dir/spin_$tag.csv"
      cp "$out/summary.json" "$dir/summary_$tag.json"
    ) &
  done
  wait
}
# The paper's Fig. 3: studies/flow_field.lua samples the velocity and shear
# rate around the Jeffery ellipse at phi = 45 and 180 deg (h = 0.2 mm, ~15 s);
# the grid (FLOW_FIELD_N, default 64) and 7 digits keep the CSV small.
flow_field() {
  local dir=reports/data/flow_field out=out/report_flow_field
  mkdir -p "$dir"
  rm -f "$dir"/field_phi*.csv
  "$build"/slurry run studies/flow_field.lua n="${FLOW_FIELD_N:-64}" digits=7 --threads 1 --out "$out" --quiet
  cp "$out"/field_phi*.csv "$out/summary.json" "$dir/"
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
# The Jeffery box-size sweep (issue 5): the same ellipse in cells of
# JEFFERY_BOXES (m) at each h in JEFFERY_BOX_H, separating the periodic images
# from the resolution error (h = 0.1 mm, 10 mm: ~20 min on one core).
jeffery_box() {
  mkdir -p reports/data/jeffery/box
  for h in ${JEFFERY_BOX_H:-0.2e-3 0.1e-3}; do
    for box in ${JEFFERY_BOXES:-5e-3 7.6e-3 10e-3}; do
      local out=out/report_jeffery_box/h${h}_L$box
      "$build"/slurry run studies/jeffery.lua h="$h" box="$box" --threads 1 --out "$out" --quiet
      cp "$out/orientation.csv" "reports/data/jeffery/box/orientation_h${h}_L$box.csv"
      cp "$out/summary.json" "reports/data/jeffery/box/summary_h${h}_L$box.json"
    done
  done
}
# The full configuration's cost (180 spheroids, 287k particles, r = 1.5): 24
# steps on one thread and on two (~20 s each; needs an otherwise idle machine
# to mean anything).
anisotropy_probe() {
  anisotropy_probe_runs probe_full probe_full probe_full_threads2 strain=0.004 samples_per_strain=500
}
# One full-configuration probe on one and on two threads:
# tag file_for_one_thread file_for_two [params...]
anisotropy_probe_runs() {
  local tag=$1 one=$2 two=$3 dir=reports/data/anisotropy
  shift 3
  mkdir -p "$dir"
  for t in 1 2; do
    local out=out/report_anisotropy_$tag/threads$t file=$one
    if [ "$t" = 2 ]; then file=$two; fi
    "$build"/slurry run studies/anisotropy.lua aspect=1.5 transient=0 seed=1 "$@" \
      --threads "$t" --out "$out" --quiet
    cp "$out/summary.json" "$dir/$file.json"
  done
}
# The long Jeffery run of the extreme cases (studies/extreme.lua): the explicit
# step over 3 periods (~6 min), and imex (factor 30) over 100 periods (~9 min).
extreme_long() {
  local out=out/report_extreme_long
  "$build"/slurry run studies/extreme.lua periods=3 --threads 1 --out "$out" --quiet
  cp "$out/extreme_long.csv" reports/data/extreme_long.csv
  cp "$out/summary.json" reports/data/extreme_summary.json
}
extreme_long_imex() {
  local out=out/report_extreme_long_imex
  "$build"/slurry run studies/extreme.lua periods=100 integrator=imex --threads 1 --out "$out" --quiet
  cp "$out/extreme_long.csv" reports/data/extreme_long_imex.csv
  cp "$out/summary.json" reports/data/extreme_imex_summary.json
}
# The same without particle shifting, whose velocity correction (v += G dr)
# does not conserve momentum (~9 min).
extreme_long_imex_noshift() {
  local out=out/report_extreme_long_imex_noshift
  "$build"/slurry run studies/extreme.lua periods=100 integrator=imex shifting=0 --threads 1 --out "$out" --quiet
  cp "$out/extreme_long.csv" reports/data/extreme_long_imex_noshift.csv
  cp "$out/summary.json" reports/data/extreme_imex_noshift_summary.json
}
# A long thin body (issue 7, part 2): the Jeffery ellipse at aspect ratio 10,
# 3 particles across its minor axis (a = 3 mm, b = 0.3 mm, h = 0.1 mm, cell
# 3.8 a as the paper's), imex factor 30, half a period (~15 min on one core).
extreme_thin() {
  local out=out/report_extreme_thin
  "$build"/slurry run studies/jeffery.lua a=3e-3 b=0.3e-3 h=0.1e-3 box=11.4e-3 integrator=imex \
    implicit_acoustic_factor=30 periods=0.5 --threads 1 --out "$out" --quiet
  cp "$out/orientation.csv" reports/data/extreme_thin.csv
  cp "$out/summary.json" reports/data/extreme_thin_summary.json
}
# The same full configuration with integrator=imex (factor 10, the study's
# Re): strain 0.1 (~20 steps) on one and on two threads, for the cost estimate.
anisotropy_probe_imex() {
  # samples_per_strain=20: a sample every 8.3e-4 s, above dt (until session 9
  # it was 500, a sample every 3.3e-5 s, which cut every step to that)
  anisotropy_probe_runs probe_imex probe_full_imex_threads1 probe_full_imex_threads2 strain=0.1 samples_per_strain=20 \
    integrator=imex
}
# The same at imex factor 30, on two threads only (~5 min): dt is then set by
# the advective limit 0.25 h / v_ref, not the acoustic one.
anisotropy_probe_imex30() {
  local out=out/report_anisotropy_probe_imex30/threads2
  mkdir -p reports/data/anisotropy
  "$build"/slurry run studies/anisotropy.lua aspect=1.5 transient=0 samples_per_strain=20 seed=1 strain=0.1 \
    integrator=imex implicit_acoustic_factor=30 --threads 2 --out "$out" --quiet
  cp "$out/summary.json" reports/data/anisotropy/probe_full_imex30_threads2.json
}
# The full configuration's cost at other solve tolerances (the 27-body cell
# shows what they do to the result: reports/table3.md): r = 1.5, seed 2, imex
# factor 30, peculiar limit, strain 0.45 (~32 steps) from the start on two
# threads, one tolerance after another (PROBE_TOLERANCES, default "1e-8
# 1e-6"; ~5 min each; needs an otherwise idle machine to mean anything).
anisotropy_probe_tolerance() {
  mkdir -p reports/data/anisotropy
  for tol in ${PROBE_TOLERANCES:-1e-8 1e-6}; do
    local out=out/report_anisotropy_probe_tolerance/t$tol
    "$build"/slurry run studies/anisotropy.lua aspect=1.5 seed=2 transient=0 samples_per_strain=10 strain=0.45 \
      integrator=imex implicit_acoustic_factor=30 implicit_advective_speed=peculiar implicit_tolerance="$tol" \
      --threads 2 --out "$out" --quiet
    cp "$out/summary.json" "reports/data/anisotropy/probe_full_tolerance_t$tol.json"
  done
}
# Which limit sets the step of the full configuration at factor 60? The start
# of fullimex_r1.0_s1_g16f60 (r = 1.0, seed 1, tolerance 1e-6) again over
# strain 0.6 on two threads, a progress line every step (each names the limit
# of the next step); ~5 min on an idle machine.
anisotropy_probe_limits() {
  local out=out/report_anisotropy_probe_limits
  mkdir -p reports/data/anisotropy out
  SLURRY_PROGRESS_SECONDS=0 "$build"/slurry run studies/anisotropy.lua aspect=1.0 seed=1 n=180 h=4e-6 strain=0.6 \
    transient=0 integrator=imex implicit_acoustic_factor=60 implicit_advective_speed=peculiar implicit_tolerance=1e-6 \
    --threads 2 --out "$out" 2> "$out.log"
  cp "$out.log" reports/data/anisotropy/log_probe_limits_fullimex_r1.0_s1_g16f60.txt
  cp "$out/summary.json" reports/data/anisotropy/probe_limits_fullimex_r1.0_s1_g16f60.json
}
for r in "$@"; do
  report=$r
  case $r in
    table3_theory) table3_theory; report=table3 ;;
    anisotropy) anisotropy; report=table3 ;;
    anisotropy_probe) anisotropy_probe; report=table3 ;;
    anisotropy_probe_imex) anisotropy_probe_imex; report=table3 ;;
    anisotropy_probe_imex30) anisotropy_probe_imex30; report=table3 ;;
    anisotropy_probe_tolerance) anisotropy_probe_tolerance; report=table3 ;;
    anisotropy_probe_limits) anisotropy_probe_limits; report=table3 ;;
    taylor_green) run_study taylor_green studies/taylor_green.lua resolutions=16,32,64,128 --threads 1 ;;
    jeffery) jeffery ;;
    jeffery_jitter) jeffery_jitter; report=jeffery ;;
    jeffery_box) jeffery_box; report=jeffery ;;
    jeffery_integrators) jeffery_integrators; report=jeffery ;;
    jeffery_integrator_cost) jeffery_integrator_cost; report=jeffery ;;
    imex_preconditioner) imex_preconditioner; report=jeffery ;;
    jeffery_tolerance) jeffery_tolerance; report=jeffery ;;
    jeffery_imex_paper) jeffery_imex_paper; report=jeffery ;;
    jeffery_explicit_window) jeffery_explicit_window; report=jeffery ;;
    jeffery_sound_speed) jeffery_sound_speed; report=jeffery ;;
    jeffery_low_stiffness) jeffery_low_stiffness; report=jeffery ;;
    jeffery_low_stiffness_variants) jeffery_low_stiffness_variants; report=jeffery ;;
    jeffery_3d) jeffery_3d; report=jeffery ;;
    jeffery_3d_low_stiffness) jeffery_3d_low_stiffness; report=jeffery ;;
    jeffery_3d_c) jeffery_3d_c; jeffery_orbit_fits; report=jeffery ;;
    jeffery_3d_imex) jeffery_3d_imex; report=jeffery ;;
    jeffery_shifting) jeffery_shifting; report=jeffery ;;
    jeffery_renormalised) jeffery_renormalised; report=jeffery ;;
    jeffery_stabilisation) jeffery_stabilisation; report=jeffery ;;
    jeffery_smoothing) jeffery_smoothing; report=jeffery ;;
    jeffery_orbit_fits) jeffery_orbit_fits; report=jeffery ;;
    jeffery_imex_box) jeffery_imex_box; jeffery_orbit_fits; report=jeffery ;;
    jeffery_imex_dt) jeffery_imex_dt; report=jeffery ;;
    jeffery_imex_box_imposed) jeffery_imex_box_imposed; report=jeffery ;;
    jeffery_imex_box_jitter) jeffery_imex_box_jitter; report=jeffery ;;
    jeffery_imex_mach) jeffery_imex_mach; report=jeffery ;;
    jeffery_imex_box_peculiar_jitter) jeffery_imex_box_peculiar_jitter; report=jeffery ;;
    jeffery_imex_box_half_dt) jeffery_imex_box_half_dt; report=jeffery ;;
    jeffery_imex_box_shift_scaled) jeffery_imex_box_shift_scaled; report=jeffery ;;
    jeffery_shifting_cells) jeffery_shifting_cells; report=jeffery ;;
    jeffery_imex_shifting) jeffery_imex_shifting; report=jeffery ;;
    jeffery_imex_fine) jeffery_imex_fine; report=jeffery ;;
    jeffery_imex_tangential) jeffery_imex_tangential; report=jeffery ;;
    jeffery_imex_shifting_regions) jeffery_imex_shifting_regions; report=jeffery ;;
    jeffery_disorder) jeffery_disorder; report=jeffery ;;
    jeffery_wide_kernel) jeffery_wide_kernel; report=jeffery ;;
    spin_disorder) spin_disorder; report=jeffery ;;
    jeffery_imex_box_shifting) jeffery_imex_box_shifting; report=jeffery ;;
    batchelor_shifting) batchelor_shifting; report=batchelor ;;
    batchelor) batchelor ;;
    batchelor_cells) batchelor_cells; report=batchelor ;;
    batchelor_shifted) batchelor_shifted; report=batchelor ;;
    batchelor_long) batchelor_long; report=batchelor ;;
    batchelor_fixed) batchelor_fixed; report=batchelor ;;
    batchelor_solvent_jitter) batchelor_solvent_jitter; report=batchelor ;;
    batchelor_dilute) batchelor_dilute; report=batchelor ;;
    batchelor_stiffness) batchelor_stiffness; report=batchelor ;;
    batchelor_stabilisation) batchelor_stabilisation; report=batchelor ;;
    flow_field) flow_field ;;
    stability) run_study stability studies/stability.lua --threads 1 --quiet ;;
    stability_imex) run_study stability_imex studies/stability_imex.lua --threads 1 --quiet; report=stability ;;
    extreme_long) extreme_long; report=extreme ;;
    extreme_long_imex) extreme_long_imex; report=extreme ;;
    extreme_long_imex_noshift) extreme_long_imex_noshift; report=extreme ;;
    extreme_thin) extreme_thin; report=extreme ;;
    tiny_reynolds) run_study tiny_reynolds studies/tiny_reynolds.lua --threads 1 --quiet; report=extreme ;;
    *) echo "regenerate_reports: unknown report $r" >&2; exit 2 ;;
  esac
  scripts/make_reports.py "$report"
done
