-- Jeffery orbit of a rigid ellipse in a Lees-Edwards shear cell (paper
-- section 3.1, issue 5): the orientation phi(t) of the major axis, measured
-- from the gradient direction y towards the flow x, against Jeffery's
-- phi(t) = atan(r tan(rate t / (r + 1/r))) (physics.md section 4).
-- Writes orientation.csv (t, phi_sim, phi_ref) and the period, the times to
-- 90 and 180 degrees and the angle errors as results.
local dim      = param("dim", 2, "dimension (2: elliptic cylinder; 3: prolate spheroid, axis in the flow-gradient plane)",
                       { choices = { 2, 3 } })
local h        = param("h", 0.2e-3, "smoothing length [m]", { above = 0 })
local dx       = param("dx", h, "lattice spacing [m] (default h)", { above = 0 })
local a        = param("a", 1.3e-3, "major axis, full length [m]", { above = 0 })
local b        = param("b", 0.9e-3, "minor axis, full length [m]", { above = 0 })
local c        = param("c", 0.0, "3D: the third axis, along the vorticity z, full length [m] (0: b, the prolate spheroid; "
                       .. "Jeffery's in-plane rotation of an ellipsoid with an axis along z does not depend on it)", { min = 0 })
local L        = param("box", 5e-3, "cell edge [m]", { above = 0 })
local Lz       = param("box_z", L, "3D: cell edge along the vorticity direction z [m]")
local rate     = param("rate", 30.0, "shear rate [1/s]", { above = 0 })
local eta      = param("viscosity", 3.0, "dynamic viscosity [Pa s]", { above = 0 })
local Re       = param("Re", 0.1, "particle Reynolds number rate (a/2)^2 rho / eta (sets the density)", { above = 0 })
local periods  = param("periods", 1.0, "simulated time in Jeffery periods")
local kernel   = param("kernel", "cubic_spline", "kernel", { choices = { "cubic_spline", "wendland_c2" } })
local model    = param("viscosity_model", "stabilised", "viscous operator",
                       { choices = { "stabilised", "stress_tensor", "central" } })
local samples  = param("samples", 400, "orientation samples per period")
local stabilisation = param("stabilisation", 1.0,
  "stabilised model: strength of the damping of the part of v_ij the velocity gradient does not explain", { min = 0, max = 10 })
local shifting = param("shifting", 0.5, "fluid particle shifting strength A (0: off); per unit strain it moves a "
  .. "particle by A L / 2h smoothing lengths (times |h grad C|), so hold A L / h when comparing cells or resolutions",
  { min = 0 })
local shifting_near_bodies = param("shifting_near_bodies", "full",
  "the shift of fluid particles next to the body: full, tangential (no component towards or away from it) or none",
  { choices = { "full", "tangential", "none" } })
local shifting_away = param("shifting_away_from_bodies", "full",
  "the shift of the fluid away from the body (no member within a particle's support): full or none",
  { choices = { "full", "none" } })
local pressure_gradient = param("pressure_gradient", "symmetric",
  "pressure term of eq. (1): symmetric (the paper's) or renormalised (stabilised or stress_tensor; docs/options.md)",
  { choices = { "symmetric", "renormalised" } })
local integrator = param("integrator", "explicit", "time integrator (imex: implicit viscosity, dt free of the viscous limit)",
                         { choices = { "explicit", "imex" } })
local dt_safety = param("dt_safety", 0.9, "dt = dt_safety * the smallest stable limit", { min = 1e-6, max = 1 })
local acoustic_factor = param("implicit_acoustic_factor", 10.0, "imex: dt up to this multiple of the acoustic limit", { min = 1e-3 })
local sound_speed = param("sound_speed", 0.0, "artificial sound speed c0 [m/s] (0: automatic, max(10 v_ref, sqrt(1e3 eta rate / rho)))",
                          { min = 0 })
local stiffness = param("stiffness", 0.0, "the fluid's stiffness K = rho0 c0^2 / (eta rate) to set c0 from (0: not "
  .. "used); K = 100 at Re = 0.01 is the soft setting of reports/jeffery.md, 'The orbit at h = 1.5 dx'", { min = 0 })
local preconditioner = param("implicit_preconditioner", "auto", "imex: preconditioner of the solve (auto: laplacian)",
  { choices = { "auto", "diagonal", "laplacian" } })
local checkpoint_every = param("checkpoint_every", 0, "steps between checkpoints (checkpoint.slcp in the output folder; "
  .. "0: none); resume with --resume OUT/checkpoint.slcp and the same parameters", { min = 0 })
local preconditioner_blocks = param("implicit_preconditioner_blocks", 2, "imex, laplacian: the cell's slabs whose "
  .. "triangular solves run side by side (the result depends on this, not on the threads)", { min = 1 })
local advective_speed = param("implicit_advective_speed", "imposed",
  "imex: the speed of the advective limit 0.25 h / v (imposed: v_ref = rate L / 2; peculiar: the motion relative to the shear)",
  { choices = { "imposed", "peculiar" } })
local implicit_tolerance = param("implicit_tolerance", 1e-8, "imex: viscous solve tolerance, fraction of v_ref", { min = 1e-14, max = 0.1 })
local jitter   = param("jitter", 0.0, "random displacement of the initial lattice, fraction of dx (0: none; with seed, an ensemble of starts)",
                       { min = 0, max = 0.3 })
local seed     = param("seed", 1, "seed of the jitter", { min = 0 })
local offset_x = param("offset_x", 0.0, "the body's centre off the cell's centre along x, fraction of dx: another "
  .. "registry on the lattice, so another member set cut from the same shape", { min = -0.5, max = 0.5 })
local offset_y = param("offset_y", 0.0, "the same along y (the major axis's start direction)", { min = -0.5, max = 0.5 })

local r = a / b
local rho = Re * eta / (rate * (a / 2)^2)
if stiffness > 0 and sound_speed > 0 then
  error(string.format("give sound_speed (%g m/s) or stiffness (K = %g), not both: stiffness sets c0 = sqrt(K eta rate / rho)",
                      sound_speed, stiffness))
end
if stiffness > 0 then sound_speed = math.sqrt(stiffness * eta * rate / rho) end
local T_ref = 2 * math.pi * (r + 1 / r) / rate

local reference = slurry.reference
local function jeffery_deg(t)
  if reference and reference.jeffery_angle then return reference.jeffery_angle(t, r, rate) end
  -- Closed form, unwrapped: the branch of atan follows the phase.
  local s = rate * t / (r + 1 / r)
  local k = math.floor(s / math.pi + 0.5)
  return math.deg(math.atan(r * math.tan(s - k * math.pi)) + k * math.pi)
end

local sim = slurry.scene{
  dim = dim, box = dim == 3 and { L, L, Lz } or { L, L }, dx = dx, h = h, kernel = kernel, viscosity_model = model,
  fluid = { viscosity = eta, density = rho, sound_speed = sound_speed > 0 and sound_speed or nil },
  shear_rate = rate, shifting = shifting, shifting_near_bodies = shifting_near_bodies,
  shifting_away_from_bodies = shifting_away, integrator = integrator, dt_safety = dt_safety,
  pressure_gradient = pressure_gradient, stabilisation = model == "stabilised" and stabilisation or nil,
  jitter = jitter, seed = seed,
  implicit_tolerance = integrator == "imex" and implicit_tolerance or nil,
  implicit_acoustic_factor = integrator == "imex" and acoustic_factor or nil,
  implicit_preconditioner = integrator == "imex" and preconditioner or nil,
  implicit_preconditioner_blocks = integrator == "imex" and preconditioner_blocks or nil,
  implicit_advective_speed = integrator == "imex" and advective_speed or nil,
}
-- Major axis along y: phi(0) = 0. The body starts with the rigid motion
-- closest to the imposed shear (for an ellipse that is Jeffery's initial rate).
-- 3D: a prolate spheroid (a, b, b) whose axis starts along y stays in the
-- flow-gradient plane and follows the same phi(t) as the ellipse (Jeffery
-- 1922, orbit constant infinite; physics.md section 4). With c > 0 the third
-- axis, along z, is c: an ellipsoid with a principal axis along the vorticity
-- turns about it at dphi/dt = rate (a^2 cos^2 phi + b^2 sin^2 phi) / (a^2 + b^2)
-- whatever c is (Jeffery 1922), the ellipse's rate: a long c tells whether the
-- 3D code turns a nearly 2D body as the 2D code does.
local c3 = c > 0 and c or b
local cx, cy = L / 2 + offset_x * dx, L / 2 + offset_y * dx
local body = dim == 3
  and sim:add_body(slurry.shape.ellipsoid{ axes = { a, b, c3 }, center = { cx, cy, Lz / 2 }, axis = { 0, 1, 0 },
                                           second_axis = { 1, 0, 0 } })
  or sim:add_body(slurry.shape.ellipse{ axes = { a, b }, center = { cx, cy }, axis = { 0, 1 } })
-- The lattice's cut of the shape: the aspect of the member set from its second moments (each member a
-- dx-square or -cube, so dx^2 / 12 added to each), before the first step, when the major axis is along y.
-- The orbit follows it nearly point for point (reports/jeffery.md, 'The body's registry on the lattice'),
-- so it tells how much of a run's error is this cut of the body rather than the flow.
local J = body:member_moments()
local member_aspect = math.sqrt((J.yy + dx * dx / 12) / (J.xx + dx * dx / 12))
-- A cut without the ellipse's mirror symmetries (the centre off the lattice's symmetry points) has its
-- principal axis tilted from the shape's: phi of that axis at the start [deg], the orbit's true first angle.
-- orientation.csv and the angle errors stay those of the shape's axis (phi_sim starts at 0); the period,
-- a whole turn, does not see the tilt.
local member_tilt_deg = math.deg(0.5 * math.atan(2 * J.xy, J.yy - J.xx))
local info = sim:info()
-- K = rho0 c0^2 / (eta rate): bulk modulus over the viscous stress scale. The orbit's error
-- grows with it (reports/jeffery.md, "The orbit against the artificial sound speed").
local stiffness_K = rho * info.sound_speed^2 / (eta * rate)
slurry.log(string.format("jeffery: the member set's aspect %.4f (%+.2f%% of a / b), principal axis at %+.3f deg, "
                         .. "at the centre moved by (%g, %g) dx",
                         member_aspect, 100 * (member_aspect / r - 1), member_tilt_deg, offset_x, offset_y))
slurry.log(string.format("jeffery: %d particles (%d in the body), r = %.3f, rho = %.4g kg/m^3, c0 = %.3g m/s (K = rho c0^2 / (eta rate) = %.3g), dt = %.3g s, T_ref = %.4g s",
                         sim:particle_count(), body:particle_count(), r, rho, info.sound_speed,
                         stiffness_K, info.dt, T_ref))

local csv = slurry.csv("orientation.csv", { "t", "phi_sim", "phi_ref" })
local ts, phis = {}, {}
local max_err, sum2, n = 0, 0, 0
local t_end = periods * T_ref * 1.02  -- a little past the period, to see 360 degrees
-- The fluid's disorder, RMS of h |grad C| (what the shifting acts on), over
-- the run's second half: reports/jeffery.md, 'Where the shifting acts'.
local disorder_sum, disorder_n = 0, 0
local stats = sim:run{ t_end = t_end, sample_every = T_ref / samples,
                       checkpoint = checkpoint_every > 0 and { every_steps = checkpoint_every } or nil,
                       on_sample = function(s)
  local t, phi = s:time(), body:orientation_angle()
  local ref = jeffery_deg(t)
  csv:row(t, phi, ref)
  ts[#ts + 1], phis[#phis + 1] = t, phi
  local e = math.abs(phi - ref)
  max_err = math.max(max_err, e)
  sum2, n = sum2 + e * e, n + 1
  if t >= t_end / 2 then
    disorder_sum, disorder_n = disorder_sum + s:info().fluid_disorder, disorder_n + 1
  end
end }
csv:close()

-- First time phi reaches `deg` (linear interpolation between samples).
local function time_to(deg)
  for k = 2, #ts do
    if phis[k - 1] < deg and phis[k] >= deg then
      return ts[k - 1] + (deg - phis[k - 1]) / (phis[k] - phis[k - 1]) * (ts[k] - ts[k - 1])
    end
  end
  return nil
end
local t90, t180, t360 = time_to(90), time_to(180), time_to(360)
local period_sim = t360 or (t180 and 2 * t180)
local function rel(x, ref) return x and (x / ref - 1) or nil end

local results = {
  period_sim = period_sim, period_ref = T_ref, period_error = rel(period_sim, T_ref),
  period_from = t360 and "t360" or (t180 and "2 t180" or "none"),
  t90 = t90, t90_ref = T_ref / 4, t90_error = rel(t90, T_ref / 4),
  t180 = t180, t180_ref = T_ref / 2, t180_error = rel(t180, T_ref / 2),
  max_angle_error_deg = max_err, rms_angle_error_deg = math.sqrt(sum2 / math.max(n, 1)),
  particles = sim:particle_count(), body_particles = body:particle_count(),
  member_aspect = member_aspect, member_aspect_error = member_aspect / r - 1, member_tilt_deg = member_tilt_deg,
  steps = stats.steps, wall_time_s = stats.wall_time_s, Re = Re, Re_cell = stats.Re, Mach = stats.Mach,
  density = rho, aspect = r, c = dim == 3 and c3 or nil, shifting = shifting,
  -- The shifting per unit strain in smoothing lengths, S = A v_ref / (rate h)
  -- with v_ref = rate L / 2: what sets the orbit's shifting error at one cell
  -- (reports/jeffery.md, 'The orbit against the shifting per unit strain').
  shifting_per_strain = shifting * L / (2 * h), rho_min = stats.rho_min, rho_max = stats.rho_max,
  integrator = integrator, dt = stats.dt_max, operator_applications_per_step = stats.operator_applications_per_step,
  sound_speed = info.sound_speed, stiffness_K = stiffness_K,
  fluid_disorder = disorder_n > 0 and disorder_sum / disorder_n or nil,
}
if reference and reference.fit_shear_rate and #ts > 3 then
  local ok, fit = pcall(reference.fit_shear_rate, ts, phis, r)
  if ok then results.fitted_rate = fit.rate end
  local ok2, fa = pcall(reference.fit_aspect, ts, phis, rate)
  if ok2 then results.fitted_aspect = fa.aspect end
  -- Both at once: a uniform slow-down (orbit_fit_rate below the nominal rate)
  -- told apart from a body that turns like a rounder or longer one (orbit_fit_aspect).
  if reference.fit_orbit then
    local ok3, fo = pcall(reference.fit_orbit, ts, phis)
    if ok3 then
      results.orbit_fit_rate, results.orbit_fit_aspect = fo.rate, fo.aspect
      results.orbit_fit_correlation, results.orbit_fit_rms_deg = fo.correlation, fo.rms_residual_deg
    end
  end
end
slurry.result(results)
slurry.log(string.format("jeffery: period %s (ref %.4g s), t90 %s, t180 %s, max |dphi| %.2f deg, %d steps in %.1f s",
                         period_sim and string.format("%.4g s, %+.2f%%", period_sim, 100 * results.period_error)
                           or "- (the run did not reach 180 deg)", T_ref,
                         t90 and string.format("%+.2f%%", 100 * results.t90_error) or "-",
                         t180 and string.format("%+.2f%%", 100 * results.t180_error) or "-",
                         max_err, stats.steps, stats.wall_time_s))
