-- Suspension viscosity against Batchelor's law (paper sections 2.3 and 3.2,
-- Fig. 5; physics.md section 5; issue 6): rigid spheres made of SPH particles,
-- placed at random without overlaps in a Lees-Edwards shear cell. The cell
-- stress includes the spheres' constraint-force stresslets; the effective
-- viscosity is <sigma_xy> / rate over the steady part of the run, with its
-- standard error by block averaging.
--
-- Volume fractions (both reported):
--   phi_nominal   = n (pi/6) d^3 / V, the spheres as shapes;
--   phi_effective = (member particles) dx^3 / V, the volume the lattice
--                   particles that make up the spheres stand for.
-- Their difference is the O(dx) uncertainty of where a lattice body's
-- surface is; which one the flow sees is what the sweep measures
-- (reports/batchelor.md).
local phi     = param("phi", 0.03, "target volume fraction (nominal; 0: the pure solvent)", { min = 0, max = 0.3 })
local n_req   = param("n", 0, "number of spheres (0: from phi)", { min = 0 })
local h       = param("h", 0.05e-3, "smoothing length [m]", { above = 0 })
local dx      = param("dx", h, "lattice spacing [m] (default h)", { above = 0 })
local d       = param("d", 0.32e-3, "sphere diameter [m]", { above = 0 })
local L       = param("box", 2.5e-3, "cell edge [m]", { above = 0 })
local rate    = param("rate", 5.0, "shear rate [1/s]", { above = 0 })
local eta     = param("viscosity", 4.0, "solvent viscosity [Pa s]", { above = 0 })
-- The default strain ends the average before the shear has brought spheres
-- into contact: the random structure Batchelor's law is for. Later the
-- contact repulsion's stress builds up (reports/batchelor.md, 'Result' and
-- 'After strain 1.5'), which a longer run averages in.
local strain  = param("strain", 1.5, "total strain (rate t); the default 1.5 averages the random placement before "
                      .. "pairs close up (reports/batchelor.md)", { min = 0 })
local transient = param("transient", 0.5, "strain skipped before averaging", { min = 0 })
local seed    = param("seed", 1, "placement seed")
local Re      = param("Re", 0.1, "particle Reynolds number rate (d/2)^2 rho / eta (sets the density; 0: no scaling, "
                      .. "rho = 1000 kg/m^3)", { min = 0 })
local min_gap = param("min_gap", d / 8, "smallest surface gap at placement [m] (default d/8, not dx: the same "
                      .. "spheres at every resolution, so a series in dx extrapolates one configuration)", { min = 0 })
local samples = param("samples", 20, "stress samples per unit strain", { min = 1 })
local eta_solvent = param("eta_solvent", 0.0,
  "solvent viscosity measured at this resolution [Pa s] (0: the nominal viscosity); eta_rel is normalised by it", { min = 0 })
local kernel  = param("kernel", "cubic_spline", "kernel", { choices = { "cubic_spline", "wendland_c2" } })
local model   = param("viscosity_model", "stabilised", "viscous operator",
                      { choices = { "stabilised", "stress_tensor", "central" } })
local jitter  = param("jitter", 0.0, "random displacement of the starting lattice, fraction of dx (seeded by seed; 0: none)",
                      { min = 0, max = 0.5 })
local integrator = param("integrator", "explicit", "time integrator (imex: implicit viscosity, dt free of the viscous limit)",
                         { choices = { "explicit", "imex" } })
local explicit = integrator == "explicit"
-- Defaults: what reports/batchelor.md found to work, where the scene allows
-- it (the contact repulsion is explicit only, the renormalised pressure
-- gradient needs the stabilised or stress_tensor operator): with nothing but
-- the SPH forces between them the spheres
-- interpenetrate once the shear brings them together, and the symmetric
-- pressure gradient turns the disordering fluid's pressure into shear stress.
local contact_range = param("contact_range", explicit and d / 16 or 0.0,
  "contact repulsion between the spheres: surface gap [m] below which it pushes a pair apart (default d/16 with "
  .. "the explicit integrator, 0 with imex; 0: off; docs/options.md)", { min = 0 })
local contact_strength = param("contact_strength", 10.0,
  "the contact force at zero gap / (6 pi eta rate (d/2)^2), the viscous force scale of a sphere in the shear", { above = 0 })
local stabilisation = param("stabilisation", 1.0,
  "stabilised model: strength of the damping of the part of v_ij the velocity gradient does not explain", { min = 0, max = 10 })
local dt_safety = param("dt_safety", 0.9, "time step = dt_safety * the smallest stability limit", { above = 0, max = 1 })
local shifting = param("shifting", 0.5, "fluid particle shifting strength A (0: off)", { min = 0 })
local pressure_gradient = param("pressure_gradient",
  (model == "stabilised" or model == "stress_tensor") and "renormalised" or "symmetric",
  "pressure term of eq. (1): symmetric (the paper's) or renormalised (stabilised or stress_tensor only; "
  .. "the default where it applies; docs/options.md)", { choices = { "symmetric", "renormalised" } })
local sound_speed = param("sound_speed", 0.0, "artificial sound speed c0 [m/s] (0: automatic, max(10 v_ref, sqrt(1e3 eta rate / rho)))",
                          { min = 0 })
local preconditioner = param("implicit_preconditioner", "auto", "imex: preconditioner of the solve (auto: laplacian)",
  { choices = { "auto", "diagonal", "laplacian" } })
local implicit_tolerance = param("implicit_tolerance", 1e-8, "imex: viscous solve tolerance, fraction of v_ref", { min = 1e-14, max = 0.1 })
local checkpoint_every = param("checkpoint_every", 0,
  "steps between checkpoints (checkpoint.slcp in the output folder, for --resume; 0: none)", { min = 0 })

local ref = slurry.reference
local rho = Re > 0 and Re * eta / (rate * (d / 2)^2) or 1000.0
local V = L^3
local sim = slurry.scene{
  dim = 3, box = { L, L, L }, dx = dx, h = h, kernel = kernel, viscosity_model = model,
  fluid = { viscosity = eta, density = rho, sound_speed = sound_speed > 0 and sound_speed or nil }, shear_rate = rate, shifting = shifting, integrator = integrator,
  pressure_gradient = pressure_gradient, jitter = jitter, seed = seed,
  stabilisation = model == "stabilised" and stabilisation or nil, dt_safety = dt_safety,
  contact_range = contact_range > 0 and contact_range or nil,
  contact_force = contact_range > 0 and contact_strength * 6 * math.pi * eta * rate * (d / 2)^2 or nil,
  implicit_tolerance = integrator == "imex" and implicit_tolerance or nil,
  implicit_preconditioner = integrator == "imex" and preconditioner or nil,
}

local bodies = {}
local members = 0
if phi > 0 or n_req > 0 then
  local opts = { dim = 3, box = { L, L, L }, shape = "sphere", d = d, min_gap = min_gap, seed = seed }
  if n_req > 0 then opts.n = n_req else opts.phi = phi end
  local placement = slurry.random_placement(opts)
  for _, p in ipairs(placement.bodies) do
    local b = sim:add_body(slurry.shape.sphere{ d = d, center = { p.center.x, p.center.y, p.center.z } })
    bodies[#bodies + 1] = b
    members = members + b:particle_count()
  end
end
local n = #bodies
local phi_nominal = n * math.pi / 6 * d^3 / V
local phi_effective = members * dx^3 / V
local info = sim:info()
slurry.log(string.format(
  "batchelor: %d spheres (%d particles each on average, %.1f across), phi nominal %.4f effective %.4f, %d particles, rho %.4g, dt %.3g s, %.0f steps per strain",
  n, n > 0 and members // n or 0, d / dx, phi_nominal, phi_effective, sim:particle_count(), rho, info.dt, 1 / (rate * info.dt)))

-- Smallest surface gap between spheres / d (nothing but the SPH forces keeps
-- them apart, paper section 2.2): periodic images in x and z, and across y
-- the Lees-Edwards images shifted by the offset rate Ly t.
local function min_gap_over_d(t)
  if n < 2 then return 0/0 end
  local offset = (rate * L * t) % L
  local pos = {}
  for k, b in ipairs(bodies) do pos[k] = b:position() end
  local best = math.huge
  for i = 1, n - 1 do
    for j = i + 1, n do
      local dx_, dy_, dz_ = pos[i][1] - pos[j][1], pos[i][2] - pos[j][2], pos[i][3] - pos[j][3]
      local ny = math.floor(dy_ / L + 0.5)
      dy_ = dy_ - ny * L
      dx_ = dx_ - ny * offset
      dx_ = dx_ - math.floor(dx_ / L + 0.5) * L
      dz_ = dz_ - math.floor(dz_ / L + 0.5) * L
      best = math.min(best, math.sqrt(dx_ * dx_ + dy_ * dy_ + dz_ * dz_))
    end
  end
  return (best - d) / d
end

local csv = slurry.csv("stress.csv", { "t", "strain", "sigma_xy", "eta_eff", "kinetic_xy", "pressure_xy",
                                       "viscous_xy", "bodies_xy", "N1", "N2", "min_gap",
                                       "fluid_body_xy", "body_body_xy", "intra_body_xy", "contacts_xy" })
local smallest_gap = math.huge
local xy, n1, n2, sxy, fxy, pxy, cxy = {}, {}, {}, {}, {}, {}, {}
local stats = sim:run{ t_end = strain / rate, sample_every = 1 / (samples * rate),
                       checkpoint = checkpoint_every > 0 and { every_steps = checkpoint_every } or nil,
                       on_sample = function(s)
  local p = s:stress_parts()
  local tot = p.total
  local gam = s:time() * rate
  local N1, N2 = tot.xx - tot.yy, tot.yy - tot.zz
  local gap = min_gap_over_d(s:time())
  if gap == gap then smallest_gap = math.min(smallest_gap, gap) end
  csv:row(s:time(), gam, tot.xy, tot.xy / rate, p.kinetic.xy, p.pressure.xy, p.viscous.xy, p.bodies.xy, N1, N2, gap,
          p.fluid_body.xy, p.body_body.xy, p.intra_body.xy, p.contacts.xy)
  if gam >= transient - 1e-9 then
    xy[#xy + 1], n1[#n1 + 1], n2[#n2 + 1] = tot.xy, N1, N2
    sxy[#sxy + 1], fxy[#fxy + 1], pxy[#pxy + 1] = p.bodies.xy + p.contacts.xy, tot.xy - p.bodies.xy - p.contacts.xy,
                                                   p.pressure.xy
    cxy[#cxy + 1] = p.contacts.xy
  end
end }
csv:close()
if #xy < 8 then
  error(string.format("only %d stress samples after the transient (strain %g of %g): raise strain or samples",
                      #xy, transient, strain))
end

local s_xy, s_n1, s_n2 = ref.block_average(xy), ref.block_average(n1), ref.block_average(n2)
-- Batchelor (1970): sigma = -p I + 2 eta_s <E> + n <S>. The mean strain rate
-- is imposed, so in Stokes flow the fluid part is exactly eta_s rate and the
-- spheres' stresslets carry the whole increment: eta_rel_stresslet =
-- 1 + <sum S_xy / V> / (eta_s rate). With the symmetric pressure gradient
-- the SPH fluid part drifts above eta_s rate as the fluid around the spheres
-- disorders, mostly through its pressure part (fluid_excess,
-- fluid_pressure_part; reports/batchelor.md), which this estimator leaves
-- out; pressure_gradient = renormalised keeps that pressure part at ~0.
-- With the contact repulsion its pair virial is part of the particles'
-- stress (Batchelor 1977: the interparticle forces' stresslet), so it is in
-- this estimator too, and contacts_part says how much.
local s_s, s_f, s_p = ref.block_average(sxy), ref.block_average(fxy), ref.block_average(pxy)
local eta_eff = s_xy.mean / rate
local eta_s = eta_solvent > 0 and eta_solvent or eta
local results = {
  bodies = n, phi_nominal = phi_nominal, phi_effective = phi_effective,
  phi_definition = "nominal: n pi d^3 / (6 V); effective: member particles * dx^3 / V",
  across = d / dx,
  eta_eff = eta_eff, eta_eff_err = s_xy.error / rate,
  eta_solvent = eta_s, eta_solvent_from = eta_solvent > 0 and "measured" or "nominal",
  eta_rel = eta_eff / eta_s, eta_rel_err = s_xy.error / rate / eta_s,
  eta_rel_nominal_solvent = eta_eff / eta,
  eta_rel_stresslet = 1 + s_s.mean / (rate * eta_s), eta_rel_stresslet_err = s_s.error / (rate * eta_s),
  fluid_excess = s_f.mean / (rate * eta_s) - 1, fluid_excess_err = s_f.error / (rate * eta_s),
  fluid_pressure_part = s_p.mean / (rate * eta_s), fluid_pressure_part_err = s_p.error / (rate * eta_s),
  pressure_gradient = pressure_gradient,
  contacts_part = ref.block_average(cxy).mean / (rate * eta_s), contact_range = contact_range,
  block_converged = s_xy.converged, block_size = s_xy.block_size, blocks = s_xy.blocks,
  stress_samples = #xy,
  eta_einstein = ref.einstein(phi_nominal), eta_batchelor = ref.batchelor(phi_nominal),
  eta_batchelor_effective = ref.batchelor(math.min(phi_effective, 0.99)),
  N1 = s_n1.mean, N1_err = s_n1.error, N2 = s_n2.mean, N2_err = s_n2.error,
  min_gap_over_d = smallest_gap < math.huge and smallest_gap or nil,
  particles = sim:particle_count(), steps = stats.steps, wall_time_s = stats.wall_time_s,
  Re = Re, Mach = stats.Mach, rho_min = stats.rho_min, rho_max = stats.rho_max, density = rho,
  -- the stiffness K = rho0 c0^2 / (eta rate): what sets the Jeffery orbit's error (reports/jeffery.md)
  sound_speed = info.sound_speed, stiffness_K = rho * info.sound_speed^2 / (eta * rate),
}
results.batchelor_error = results.eta_rel / results.eta_batchelor - 1
results.batchelor_error_stresslet = results.eta_rel_stresslet / results.eta_batchelor - 1
for k, v in pairs(results) do slurry.result(k, v) end
slurry.log(string.format("batchelor: eta_rel %.4f +- %.4f (Batchelor %.4f at phi %.4f, %.4f at phi_eff %.4f), N1 %.3g +- %.2g Pa, %d steps, %.0f s",
                         results.eta_rel, results.eta_rel_err, results.eta_batchelor, phi_nominal,
                         results.eta_batchelor_effective, phi_effective, results.N1, results.N1_err, stats.steps, stats.wall_time_s))
