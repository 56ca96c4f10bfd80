# Lua API tests: scripts run by `slurry run` in batch mode, judged by exit code
# and, for the error cases, by a `file:line:` message on stderr.
set(D ${CMAKE_CURRENT_SOURCE_DIR})
slurry_lua_test(lua_syntax_error ${D}/syntax_error.lua EXPECT_ERROR "syntax_error.lua:3: unexpected symbol")
slurry_lua_test(lua_runtime_error ${D}/runtime_error.lua EXPECT_ERROR "runtime_error.lua:3: attempt to index a nil value")
slurry_lua_test(lua_unknown_key ${D}/unknown_key.lua
  EXPECT_ERROR "unknown_key.lua:2: unknown key 'viscosty' in scene.fluid \\(did you mean 'viscosity'\\?\\)")
slurry_lua_test(lua_bad_value ${D}/bad_value.lua EXPECT_ERROR "bad_value.lua:2: scene.dim must be 2 or 3, got 4")
slurry_lua_test(lua_callback_error ${D}/callback_error.lua EXPECT_ERROR "callback_error.lua:4: deliberate failure")
slurry_lua_test(lua_undeclared_parameter ${D}/params.lua ARGS hh=3
  EXPECT_ERROR "parameter 'hh' given on the command line is not declared.*did you mean 'h'.*declared parameters: h n label flag")
slurry_lua_test(lua_bad_parameter_value ${D}/params.lua ARGS n=abc
  EXPECT_ERROR "params.lua:3: command-line parameter n=abc: not a number")
slurry_lua_test(lua_param_overrides ${D}/params.lua ARGS h=2.5e-4 n=7 label=abc flag=true
  CHECK_SUMMARY ${D}/check_params_summary.lua)
slurry_lua_test(lua_param_above ${D}/params_bounds.lua ARGS rate=0
  EXPECT_ERROR "params_bounds.lua:2: parameter rate \\(from the command line\\) = 0 must be above 0 \\(shear rate \\[1/s\\]\\)")
slurry_lua_test(lua_param_max ${D}/params_bounds.lua ARGS phi=0.5
  EXPECT_ERROR "params_bounds.lua:3: parameter phi \\(from the command line\\) = 0.5 is above its maximum 0\\.3($|[^0-9])")
slurry_lua_test(lua_param_in_bounds ${D}/params_bounds.lua ARGS rate=1e-9 phi=0)
# A study's zero rate is refused at its declaration, not as an infinite density further on.
slurry_lua_test(lua_study_zero_rate ${PROJECT_SOURCE_DIR}/studies/anisotropy.lua ARGS rate=0
  EXPECT_ERROR "anisotropy.lua:[0-9]+: parameter rate \\(from the command line\\) = 0 must be above 0")
# slurry.reference (issue 4): theory the simulations are judged by.
slurry_lua_test(reference_closed_form ${CMAKE_CURRENT_SOURCE_DIR}/reference_closed_form.lua)
slurry_lua_test(reference_orbit ${CMAKE_CURRENT_SOURCE_DIR}/reference_orbit.lua)
slurry_lua_test(reference_ensemble ${CMAKE_CURRENT_SOURCE_DIR}/reference_ensemble.lua)
slurry_lua_test(reference_fit ${CMAKE_CURRENT_SOURCE_DIR}/reference_fit.lua)
slurry_lua_test(reference_bad_lengths ${CMAKE_CURRENT_SOURCE_DIR}/reference_bad_lengths.lua
  EXPECT_ERROR "reference_bad_lengths\\.lua:2: fit_shear_rate: t and phi_deg have different lengths \\(3 and 2\\)")
slurry_lua_test(reference_bad_time ${CMAKE_CURRENT_SOURCE_DIR}/reference_bad_time.lua
  EXPECT_ERROR "reference_bad_time\\.lua:2: fit_shear_rate: t must increase strictly, but t\\[3\\] = 0\\.1 follows 0\\.2")
slurry_lua_test(reference_bad_aspect ${CMAKE_CURRENT_SOURCE_DIR}/reference_bad_aspect.lua
  EXPECT_ERROR "reference_bad_aspect\\.lua:2: fit_shear_rate: aspect must be > 0, got -1\\.44")
slurry_lua_test(reference_bad_empty ${CMAKE_CURRENT_SOURCE_DIR}/reference_bad_empty.lua
  EXPECT_ERROR "reference_bad_empty\\.lua:2: fit_period: t is empty")
slurry_lua_test(reference_bad_nonfinite ${CMAKE_CURRENT_SOURCE_DIR}/reference_bad_nonfinite.lua
  EXPECT_ERROR "reference_bad_nonfinite\\.lua:2: fit_aspect: phi_deg\\[2\\] is not finite")
slurry_lua_test(reference_bad_orbit_fit ${CMAKE_CURRENT_SOURCE_DIR}/reference_bad_orbit_fit.lua
  EXPECT_ERROR "reference_bad_orbit_fit\\.lua:2: fit_orbit: needs at least 4 points, got 3")
slurry_lua_test(reference_bad_key ${CMAKE_CURRENT_SOURCE_DIR}/reference_bad_key.lua
  EXPECT_ERROR "reference_bad_key\\.lua:2: unknown key 'windw' in jeffery_ensemble \\(did you mean 'window'\\?\\)")
slurry_lua_test(reference_bad_window ${CMAKE_CURRENT_SOURCE_DIR}/reference_bad_window.lua
  EXPECT_ERROR "reference_bad_window\\.lua:2: jeffery_ensemble: window \\{1, 8\\} must satisfy 0 <= start < end <= strain = 5")
slurry_lua_test(reference_bad_angle ${CMAKE_CURRENT_SOURCE_DIR}/reference_bad_angle.lua
  EXPECT_ERROR "reference_bad_angle\\.lua:2: jeffery_angle: aspect must be > 0, got 0")
slurry_lua_test(reference_bad_orbit ${CMAKE_CURRENT_SOURCE_DIR}/reference_bad_orbit.lua
  EXPECT_ERROR "reference_bad_orbit\\.lua:2: jeffery_orbit: p0 must not be the zero vector")
slurry_lua_test(reference_bad_type ${CMAKE_CURRENT_SOURCE_DIR}/reference_bad_type.lua
  EXPECT_ERROR "reference_bad_type\\.lua:2: jeffery_angle: t\\[2\\] must be a number, got string")
# The Table 3 study at a small size (the committed report comes from its defaults).
slurry_lua_test(reference_table3_small ${CMAKE_SOURCE_DIR}/studies/table3_theory.lua
  ARGS n=100 strain=40 report=${CMAKE_CURRENT_BINARY_DIR}/lua_out/reference_table3_small/table3.md
       data=${CMAKE_CURRENT_BINARY_DIR}/lua_out/reference_table3_small/table3_theory.csv
  CHECK_SUMMARY ${CMAKE_CURRENT_SOURCE_DIR}/reference_table3_check.lua)
# Long: Table 3 at 2000 x 500 and at doubled n and strain.
slurry_lua_test(reference_table3_long ${CMAKE_CURRENT_SOURCE_DIR}/reference_table3_long.lua LABELS long)
# Rigid bodies (issue 5)
slurry_lua_test(lua_body_api ${D}/body_api.lua)
slurry_lua_test(lua_body_morris ${D}/body_morris.lua
  EXPECT_ERROR "body_morris.lua:4: add_body: viscosity_model \"morris\" cannot be used with rigid bodies")
slurry_lua_test(lua_body_overlap ${D}/body_overlap.lua EXPECT_ERROR "body_overlap.lua:4: add_body: bodies overlap at set-up")
slurry_lua_test(lua_body_unknown_key ${D}/body_unknown_key.lua
  EXPECT_ERROR "body_unknown_key.lua:3: unknown key 'densty' in add_body options \\(did you mean 'density'\\?\\)")
slurry_lua_test(lua_body_shape_key ${D}/body_shape_key.lua
  EXPECT_ERROR "body_shape_key.lua:2: unknown key 'centre' in slurry.shape.ellipse \\(did you mean 'center'\\?\\)")
slurry_lua_test(lua_body_after_run ${D}/body_after_run.lua
  EXPECT_ERROR "body_after_run.lua:4: add_body: bodies must be added before the first run")
slurry_lua_test(lua_body_wrong_dim ${D}/body_wrong_dim.lua
  EXPECT_ERROR "body_wrong_dim.lua:3: add_body: slurry.shape.sphere is a 3D shape; this scene is 2D \\(use slurry.shape.disk\\)")
slurry_lua_test(lua_body_implicit_error ${D}/body_implicit_error.lua
  EXPECT_ERROR "body_implicit_error.lua:4: deliberate failure in inside")
slurry_lua_test(lua_placement_api ${CMAKE_CURRENT_SOURCE_DIR}/placement_api.lua)
slurry_lua_test(lua_placement_impossible ${CMAKE_CURRENT_SOURCE_DIR}/placement_impossible.lua
  EXPECT_ERROR "placement_impossible.lua:3: placement: could not place body")
slurry_lua_test(lua_fuzz_options ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_options.lua)
# The coarse Jeffery orbit (h = 0.2 mm, ~20 s on one thread), judged against the report's numbers.
slurry_lua_test(jeffery_coarse ${CMAKE_SOURCE_DIR}/studies/jeffery.lua
  CHECK_SUMMARY ${CMAKE_CURRENT_SOURCE_DIR}/check_jeffery_coarse.lua)
# The body's registry on the lattice: the centre moved by (0.5, 0.25) dx cuts another member set, whose
# count and second-moment aspect the check recomputes from the lattice (~1 s; the orbit follows that
# aspect nearly point for point, reports/jeffery.md).
slurry_lua_test(jeffery_registry ${CMAKE_SOURCE_DIR}/studies/jeffery.lua
  ARGS h=0.1e-3 offset_x=0.5 offset_y=0.25 periods=0.002
  CHECK_SUMMARY ${CMAKE_CURRENT_SOURCE_DIR}/check_jeffery_registry.lua)
slurry_lua_test(jeffery_stiffness_and_sound_speed ${CMAKE_SOURCE_DIR}/studies/jeffery.lua ARGS stiffness=100 sound_speed=2
  EXPECT_ERROR "jeffery.lua:[0-9]+: give sound_speed \\(2 m/s\\) or stiffness \\(K = 100\\), not both")
# The imex integrator (issue 7 part 3) on the Jeffery scene at a real density (~30 s),
# against the explicit step's committed t90 error.
slurry_lua_test(jeffery_coarse_imex ${CMAKE_SOURCE_DIR}/studies/jeffery.lua
  ARGS h=0.2e-3 Re=0.0042 integrator=imex implicit_acoustic_factor=30 periods=0.55
  CHECK_SUMMARY ${CMAKE_CURRENT_SOURCE_DIR}/check_jeffery_imex.lua)
# The same scene at a low stiffness K = rho0 c0^2 / (eta rate) = 42 (~50 s), where the orbit
# was most accurate in the sound-speed sweep of reports/jeffery.md.
slurry_lua_test(jeffery_low_stiffness ${CMAKE_SOURCE_DIR}/studies/jeffery.lua
  ARGS h=0.2e-3 Re=0.0042 sound_speed=1.95 integrator=imex implicit_acoustic_factor=2 periods=0.55
  CHECK_SUMMARY ${CMAKE_CURRENT_SOURCE_DIR}/check_jeffery_low_k.lua)
# The torque-free disk's spin study (issue 5) at its defaults (Re_p = 0.1, h = 1.5 dx,
# imex) to strain 10 (~12 s): the early and late spin and the fluid's disorder against
# reports/jeffery.md.
slurry_lua_test(spin_disk ${CMAKE_SOURCE_DIR}/studies/spin.lua
  ARGS strain=10
  CHECK_SUMMARY ${CMAKE_CURRENT_SOURCE_DIR}/check_spin.lua)
# A tiny Reynolds number without density scaling, which the explicit step refuses (~8 s).
slurry_lua_test(tiny_reynolds_imex ${CMAKE_SOURCE_DIR}/studies/tiny_reynolds.lua
  ARGS periods=0.05
  CHECK_SUMMARY ${CMAKE_CURRENT_SOURCE_DIR}/check_tiny_reynolds.lua)
# Suspension viscosity in a small cell (issue 6, ~5 s), judged against the report's numbers.
slurry_lua_test(batchelor_small ${CMAKE_SOURCE_DIR}/studies/batchelor.lua
  ARGS n=3 box=0.96e-3 h=0.08e-3 strain=0.6 transient=0.2
  CHECK_SUMMARY ${CMAKE_CURRENT_SOURCE_DIR}/check_batchelor_small.lua)
# The fluid's pressure part of the shear stress in a suspension with the renormalised
# pressure gradient: 9 spheres at phi 0.075, 4 across, strain 2-3 (~30 s).
slurry_lua_test(batchelor_renormalised_pressure ${CMAKE_SOURCE_DIR}/studies/batchelor.lua
  ARGS phi=0.075 h=8e-5 box=1.28e-3 strain=3 transient=2 pressure_gradient=renormalised
  CHECK_SUMMARY ${CMAKE_CURRENT_SOURCE_DIR}/check_batchelor_pressure.lua)
# The same with the imex step, whose solve renormalises the pressure change too
# (the study's default there now; ~15 s). Measured +0.0003 of eta_s rate, against
# +0.0325 with pressure_gradient=symmetric and +0.0002 explicit.
slurry_lua_test(batchelor_renormalised_pressure_imex ${CMAKE_SOURCE_DIR}/studies/batchelor.lua
  ARGS phi=0.075 h=8e-5 box=1.28e-3 strain=3 transient=2 integrator=imex
  CHECK_SUMMARY ${CMAKE_CURRENT_SOURCE_DIR}/check_batchelor_pressure.lua)
# The contact repulsion holds two colliding spheres apart in shear (~25 s).
slurry_lua_test(contact_collision ${D}/contact_collision.lua)
slurry_lua_test(lua_contact_shape ${D}/contact_shape_error.lua
  EXPECT_ERROR "contact_shape_error.lua:4: add_body: body 1 \\(ellipse\\): the contact repulsion \\(contact_range > 0\\) acts between disks and spheres only")
# Snapshots and checkpoints (issue 9): option errors
slurry_lua_test(lua_snapshots_bad_field ${D}/snapshots_bad_field.lua
  EXPECT_ERROR "snapshots_bad_field.lua:2: run.snapshots.fields: unknown field 'densty' \\(did you mean 'density'\\?\\); known: position velocity density pressure body_id shear_rate")
slurry_lua_test(lua_snapshots_body_id ${D}/snapshots_body_id.lua
  EXPECT_ERROR "snapshots_body_id.lua:2: run.snapshots.fields: field 'body_id': the scene has no bodies")
slurry_lua_test(lua_write_vtu_shear_rate ${D}/write_vtu_shear_rate.lua
  EXPECT_ERROR "write_vtu_shear_rate.lua:3: write_vtu fields: field 'shear_rate': needs viscosity_model \"stabilised\"")
slurry_lua_test(lua_checkpoint_no_every ${D}/checkpoint_no_every.lua
  EXPECT_ERROR "checkpoint_no_every.lua:2: run.checkpoint needs every_steps = N and/or every_seconds = S")
slurry_lua_test(lua_checkpoint_unknown_key ${D}/checkpoint_unknown_key.lua
  EXPECT_ERROR "checkpoint_unknown_key.lua:2: unknown key 'every_step' in run.checkpoint \\(did you mean 'every_steps'\\?\\)")
# Fields on a grid (issue 9): a sheared lattice's linear field across the
# Lees-Edwards boundary, option errors.
slurry_lua_test(lua_sample_grid_shear ${D}/sample_grid_shear.lua)
slurry_lua_test(lua_sample_grid_errors ${D}/sample_grid_errors.lua)
slurry_lua_test(lua_sample_grid_unknown_key ${D}/sample_grid_unknown_key.lua
  EXPECT_ERROR "sample_grid_unknown_key.lua:2: unknown key 'feilds' in sample_grid \\(did you mean 'fields'\\?\\)")
# studies/flow_field.lua end to end at a small size (one angle, a 20 x 20 grid, ~2 s).
slurry_lua_test(flow_field_small ${CMAKE_SOURCE_DIR}/studies/flow_field.lua ARGS angles=10 n=20)
# Extreme cases (issue 7, part 2): a run the explicit viscous limit makes impossible is refused before it starts.
slurry_lua_test(lua_tiny_reynolds ${D}/tiny_reynolds.lua
  EXPECT_ERROR "tiny_reynolds.lua:10: run would need about 5.7.e\\+09 steps .* of wall time at the .* s a step took here\\).*the step is set by the explicit viscous limit 0.125 h\\^2 rho0/eta .* particle Reynolds number rate a\\^2 rho0/eta 2.7.e-07\\. Remedy: density scaling; fluid.density = 3.6.e\\+08 kg/m\\^3 .* gives Re ~0.1 and about .* steps.*integrator = \"imex\" .implicit viscosity and pressure, no viscous limit.: about .* steps")
# The anisotropy study (issue 8), reduced: 27 spheres at 22%, h = d/4 (dx 8.25 um), strain 0.6
# (~15 s on one thread): mean angle 45 within 3 sigma, spin -rate/2, placement
# reproducible from the seed. A "resumed run equals the uninterrupted one" test
# belongs with checkpoint/resume (being built separately), not here.
# An averaging window without two samples is refused before the run (it gave NaN averages).
slurry_lua_test(anisotropy_empty_window ${CMAKE_SOURCE_DIR}/studies/anisotropy.lua
  ARGS n=27 h=8.75e-6 strain=0.06 transient=0.03
  EXPECT_ERROR "anisotropy.lua:[0-9]+: the averaging window \\[transient, strain\\] = \\[0.03, 0.06\\] holds 0 orientation sample.* needs at least 2")
slurry_lua_test(anisotropy_reduced ${CMAKE_SOURCE_DIR}/studies/anisotropy.lua
  ARGS aspect=1.0 n=27 h=8.75e-6 strain=0.6 transient=0.3 seed=1 --threads 1
  CHECK_SUMMARY ${CMAKE_CURRENT_SOURCE_DIR}/check_anisotropy_reduced.lua)
# A scene larger than the machine's memory is refused before it is allocated, with its size.
slurry_lua_test(lua_scene_too_large ${D}/scene_too_large.lua
  EXPECT_ERROR "scene_too_large.lua:3: scene: the lattice would hold [0-9]+ particles with ~[0-9]+ neighbours each, which need at least [0-9.]+ GiB, more than this machine's [0-9.]+ GiB: raise dx or shrink the box")
