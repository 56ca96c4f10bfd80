-- Anisotropy development (paper section 3.3, Fig. 6, Table 3; issue 8): ~180
-- rigid spheroids at a 22% volume fraction in a 3D Lees-Edwards shear cell.
-- The mean projected angle atan(|p_x|/|p_y|) of the bodies' symmetry axes
-- (physics.md section 4) is averaged over a steady strain window and compared
-- with Jeffery's equation integrated from the SAME initial axes over the same
-- window (slurry.reference.jeffery_ensemble with p0): interactions between
-- the bodies, which Jeffery ignores, are what the difference measures.
--
-- Defaults: the paper's configuration (Table 2; ~290k particles at h = 4 um,
-- far beyond a few minutes on 2 cores: see reports/table3.md for the cost).
-- Reduced configuration (6-9 minutes on one shared thread; the committed report;
-- dx becomes 8.25 um to fit the 140 um cell):
--   slurry run studies/anisotropy.lua n=27 h=8.75e-6 aspect=1.5   (scripts/anisotropy_table.sh)
--
-- Writes orientation.csv (per sample: t, strain, the mean projected angle,
-- its running average over the steady window, <p p> components, and the
-- Jeffery ensemble's mean angle at the same strain), bodies.csv (initial
-- centres and axes), body_averages.csv (each body's window average and its
-- own Jeffery orbit's) and the results listed at the end into summary.json.
-- checkpoint_every = N (steps) writes checkpoint.slcp in the output folder;
-- `slurry run studies/anisotropy.lua ... --resume OUT/checkpoint.slcp` goes
-- on from it with a result identical to the uninterrupted run
-- (tests/io/test_resume_anisotropy.sh).

-- Parameters -------------------------------------------------------------------
local aspect     = param("aspect", 1.0, "aspect ratio r = a/b of the spheroids, a along the symmetry axis (> 1: prolate, "
                         .. "< 1: oblate, 1.0: spheres; Table 3: 1.0, 1.25, 1.5)", { above = 0 })
local phi        = param("phi", 0.22, "target volume fraction (nominal shapes over the cell)", { min = 1e-3, max = 0.35 })
local n          = param("n", 180, "number of bodies (the cell edge follows from n, phi and the body volume; at least 2: "
                         .. "the errors are spreads over the bodies)", { min = 2 })
local d          = param("d", 35e-6, "volume-equivalent diameter [m]: a b^2 = d^3 with a = r b (the paper's particle size)",
                         { above = 0 })
local h          = param("h", 4e-6, "smoothing length [m]", { above = 0 })
local dx         = param("dx", h, "largest lattice spacing [m] (default h; lowered to fit a whole number across the cell)",
                         { above = 0 })
local rate       = param("rate", 60.0, "shear rate [1/s]", { above = 0 })
local eta        = param("viscosity", 0.42, "solvent viscosity [Pa s]", { above = 0 })
local strain     = param("strain", 16.0, "total strain rate * t (16: about two Jeffery half periods after the transient)", { min = 0 })
local transient  = param("transient", 2.0, "strain left out of the averages (start-up of the flow around the bodies)",
                         { min = 0 })
local seed       = param("seed", 1, "placement seed (centres and axes)", { min = 0 })
local Re         = param("Re", 0.1, "particle Reynolds number rho rate (d/2)^2 / eta (sets the scaled density)", { above = 0 })
local per_strain = param("samples_per_strain", 10, "orientation samples per unit strain", { min = 1 })
local shifting   = param("shifting", 0.5, "fluid particle shifting strength A (0: off)", { min = 0 })
local integrator = param("integrator", "explicit", "time integrator (imex: implicit viscosity, dt free of the viscous limit)",
                         { choices = { "explicit", "imex" } })
local preconditioner = param("implicit_preconditioner", "auto", "imex: preconditioner of the solve (auto: laplacian)",
  { choices = { "auto", "diagonal", "laplacian" } })
local preconditioner_blocks = param("implicit_preconditioner_blocks", 2, "imex, laplacian: the cell's slabs whose "
  .. "triangular solves run side by side (the result depends on this, not on the threads)", { min = 1 })
local advective_speed = param("implicit_advective_speed", "imposed", "imex: speed of the advective step limit "
  .. "0.25 h / v_adv (imposed: rate L / 2; peculiar: the largest speed relative to the shear flow + rate 2h)",
  { choices = { "imposed", "peculiar" } })
local implicit_tolerance = param("implicit_tolerance", 1e-8, "imex: viscous solve tolerance, fraction of v_ref", { min = 1e-14, max = 0.1 })
local implicit_factor = param("implicit_acoustic_factor", 10.0, "imex: dt up to this multiple of the acoustic limit", { min = 1e-3 })
local force_displacement = param("implicit_force_displacement", 1 / 16, "imex: the force limit caps the corrector's "
  .. "move dt^2 a at this fraction of h (1/16: the explicit step's 0.25 sqrt(h / a_max))", { min = 1e-6, max = 1 })
local sound_speed = param("sound_speed", 0.0, "artificial sound speed c0 [m/s] (0: automatic, max(10 v_ref, sqrt(1e3 eta rate / rho)))",
                          { min = 0 })
local checkpoint_every = param("checkpoint_every", 0, "steps between checkpoints (checkpoint.slcp in the output folder; 0: none)",
                               { min = 0 })
local renumber_every = param("renumber_every", 20, "steps between renumberings of the particles in cell order "
                             .. "(memory locality; changes only round-off; 0: never)", { min = 0 })

if transient >= strain then error(string.format("transient = %g must be below strain = %g", transient, strain)) end
-- Samples fall at strain k / samples_per_strain; the averages need two in the window.
local first_sample, last_sample = math.ceil(transient * per_strain - 1e-9), math.floor(strain * per_strain + 1e-9)
if last_sample - first_sample < 1 then
  error(string.format("the averaging window [transient, strain] = [%g, %g] holds %d orientation sample(s) at "
                      .. "samples_per_strain = %g; it needs at least 2: raise strain or samples_per_strain",
                      transient, strain, math.max(0, last_sample - first_sample + 1), per_strain))
end
local R = slurry.reference

-- Geometry ---------------------------------------------------------------------
-- Volume-equivalent spheroid: a b^2 = d^3, a = r b (full lengths).
local b_len = d / aspect^(1 / 3)
local a_len = aspect * b_len
local v_body = math.pi / 6 * a_len * b_len * b_len
local minor = math.min(a_len, b_len)  -- the shortest full axis (b prolate, a oblate)
local minor_name = aspect < 1 and "a" or "b"
-- Cell edge from n, phi and the body volume. The scene needs a whole number
-- of lattice spacings across it: rather than round the edge (which moves the
-- fraction by 3 dx / L, 6% for a reduced cell of 11 dx), the spacing is
-- lowered to the nearest that fits (dx_used <= dx; h/dx rises by < dx / L).
local L = (n * v_body / phi)^(1 / 3)
local cells = math.ceil(L / dx - 1e-9)
local dx_used = L / cells
local phi_nominal = n * v_body / L^3
-- Density scaled as in the paper (and studies/jeffery.lua) to lengthen the
-- viscous time step; the results must not depend on it while Re stays small.
local rho = Re * eta / (rate * (d / 2)^2)

local placement = slurry.random_placement{ dim = 3, box = { L, L, L }, shape = "spheroid", axes = { a_len, b_len },
                                           n = n, orientation = "random", seed = seed }
local sim = slurry.scene{
  dim = 3, box = { L, L, L }, dx = dx_used, h = h, viscosity_model = "stabilised",
  fluid = { viscosity = eta, density = rho, sound_speed = sound_speed > 0 and sound_speed or nil },
  shear_rate = rate, shifting = shifting, integrator = integrator,
  implicit_tolerance = integrator == "imex" and implicit_tolerance or nil,
  implicit_acoustic_factor = integrator == "imex" and implicit_factor or nil,
  implicit_preconditioner = integrator == "imex" and preconditioner or nil,
  implicit_preconditioner_blocks = integrator == "imex" and preconditioner_blocks or nil,
  implicit_advective_speed = integrator == "imex" and advective_speed or nil,
  implicit_force_displacement = integrator == "imex" and force_displacement or nil,
  renumber_every = renumber_every,
}
local bodies, members = {}, 0
local bcsv = slurry.csv("bodies.csv", { "body", "x", "y", "z", "px", "py", "pz", "members" })
for i, pb in ipairs(placement.bodies) do
  -- Aspect 1 takes the same path: an ellipsoid with equal axes whose axis
  -- (random, from the placement) is tracked with the rigid rotation.
  local body = sim:add_body(slurry.shape.ellipsoid{ axes = { a_len, b_len, b_len },
                                                    center = { pb.center.x, pb.center.y, pb.center.z },
                                                    axis = { pb.axis.x, pb.axis.y, pb.axis.z } })
  bodies[i] = body
  members = members + body:particle_count()
  bcsv:row(i, pb.center.x, pb.center.y, pb.center.z, pb.axis.x, pb.axis.y, pb.axis.z, body:particle_count())
end
bcsv:close()
-- Effective fraction: what the lattice bodies occupy (members x dx^3), which
-- differs from the nominal shapes by O(dx / d) (physics.md section 5).
local phi_effective = members * dx_used^3 / L^3
local info = sim:info()
slurry.log(string.format("anisotropy: r = %.3g, %d bodies (a = %.3g um, b = %.3g um, %.1f lattice spacings across %s), cell %.4g um = %d dx, " ..
                         "%d particles (%d in bodies), phi nominal %.4f effective %.4f, rho %.4g kg/m^3, dt %.3g s",
                         aspect, #bodies, a_len * 1e6, b_len * 1e6, minor / dx_used, minor_name, L * 1e6, cells,
                         sim:particle_count(), members, phi_nominal, phi_effective, rho, info.dt))

-- Theory: Jeffery from the bodies' own initial axes --------------------------------
local p0 = {}
for i, body in ipairs(bodies) do
  local p = body:axis()
  p0[i] = { p.x, p.y, p.z }
end
local samples = math.max(1, math.ceil(per_strain * strain))
local theory = R.jeffery_ensemble{ aspect = aspect, p0 = p0, strain = strain, samples = samples,
                                   window = { transient, strain }, series = true }
local function theory_at(s)  -- ensemble mean angle at strain s (linear between outputs)
  local ser = theory.series
  local lo, hi = 1, #ser
  if s <= ser[1].strain then return ser[1].angle_deg end
  if s >= ser[hi].strain then return ser[hi].angle_deg end
  while hi - lo > 1 do
    local mid = (lo + hi) // 2
    if ser[mid].strain <= s then lo = mid else hi = mid end
  end
  local w = (s - ser[lo].strain) / (ser[hi].strain - ser[lo].strain)
  return (1 - w) * ser[lo].angle_deg + w * ser[hi].angle_deg
end

-- Simulation --------------------------------------------------------------------
local function projected_deg(p)
  local ax, ay = math.abs(p.x), math.abs(p.y)
  if ax == 0 and ay == 0 then return 0 end  -- axis along z (physics.md: 0 by convention)
  return math.deg(math.atan(ax, ay))
end

-- Closest pair of centres (Lees-Edwards images: crossing y shifts x by the
-- offset rate Ly t), in units of the shortest axis (b, or a if oblate): below 1 two bodies overlap
-- for certain (there is no contact force; only the SPH pressure between the
-- member particles keeps them apart).
local function closest_pair_over_b(t)
  local offset = rate * L * t
  local pos = {}
  for i, body in ipairs(bodies) do pos[i] = body:position() end
  local best = math.huge
  for i = 1, #pos do
    for j = i + 1, #pos do
      local rx, ry, rz = pos[j].x - pos[i].x, pos[j].y - pos[i].y, pos[j].z - pos[i].z
      local ky = math.floor(ry / L + 0.5)
      ry = ry - ky * L
      rx = rx - ky * offset
      rx = rx - L * math.floor(rx / L + 0.5)
      rz = rz - L * math.floor(rz / L + 0.5)
      best = math.min(best, math.sqrt(rx * rx + ry * ry + rz * rz))
    end
  end
  return best / minor
end

local csv = slurry.csv("orientation.csv", { "t", "strain", "mean_angle_deg", "running_average_deg", "pxx", "pyy", "pzz",
                                            "pxy", "theory_angle_deg", "spin_ratio", "closest_pair_over_b" })
local nb = #bodies
local body_sum = {}             -- per body: trapezoidal sum of its projected angle over the window
for i = 1, nb do body_sum[i] = 0 end
local win = { t = {}, m = {} }  -- the window's samples of the ensemble mean
local run_sum, run_w, prev = 0, 0, nil
local spin_sum, spin_n, closest_min = 0, 0, math.huge
local tensor_sum = { xx = 0, yy = 0, zz = 0, xy = 0 }
local eps = 1e-9
local stats = sim:run{ t_end = strain / rate, sample_every = 1 / (per_strain * rate),
                       checkpoint = checkpoint_every > 0 and { every_steps = checkpoint_every } or nil,
                       on_sample = function(s)
  local t = s:time()
  local g = rate * t
  local angles, m = {}, 0
  local pp = { xx = 0, yy = 0, zz = 0, xy = 0 }
  local spin = 0
  for i, body in ipairs(bodies) do
    local p = body:axis()
    angles[i] = projected_deg(p)
    m = m + angles[i] / nb
    pp.xx, pp.yy, pp.zz, pp.xy = pp.xx + p.x * p.x / nb, pp.yy + p.y * p.y / nb, pp.zz + p.z * p.z / nb,
                                 pp.xy + p.x * p.y / nb
    spin = spin + body:angular_velocity().z / nb
  end
  local spin_ratio = spin / (-rate / 2)  -- a torque-free sphere in shear spins at -rate/2
  local closest = closest_pair_over_b(t)
  local running = 0 / 0
  if g >= transient - eps then
    -- Trapezoidal rule from the window start, like jeffery_ensemble's averages.
    if prev then
      local w = 0.5 * (g - prev.g)
      run_sum = run_sum + w * (m + prev.m)
      run_w = run_w + 2 * w
      for i = 1, nb do body_sum[i] = body_sum[i] + w * (angles[i] + prev.angles[i]) end
      for k, v in pairs(pp) do tensor_sum[k] = tensor_sum[k] + w * (v + prev.pp[k]) end
    end
    running = run_w > 0 and run_sum / run_w or m
    prev = { g = g, m = m, angles = angles, pp = pp }
    win.t[#win.t + 1], win.m[#win.m + 1] = g, m
    spin_sum, spin_n = spin_sum + spin_ratio, spin_n + 1
    closest_min = math.min(closest_min, closest)
  end
  csv:row(t, g, m, running, pp.xx, pp.yy, pp.zz, pp.xy, theory_at(g), spin_ratio, closest)
end }
csv:close()

-- Averages and their uncertainty --------------------------------------------------
local phi_sim = run_sum / run_w
-- (1) Ensemble spread: the standard error of the mean of the bodies' own time
-- averages. It is what another placement (seed) would change, the dominant
-- term for tens of bodies, and what sets the theory's stderr likewise.
local body_avg, s2 = {}, 0
for i = 1, nb do
  body_avg[i] = body_sum[i] / run_w
  s2 = s2 + (body_avg[i] - phi_sim)^2
end
local err_ensemble = nb > 1 and math.sqrt(s2 / (nb - 1) / nb) or 0 / 0
-- (2) Block averaging of the ensemble-mean series (Flyvbjerg & Petersen
-- 1989): standard error of the mean of k consecutive blocks, for blocks
-- doubling in length; the largest over the levels with >= 4 blocks (fewer
-- leave the error estimate itself uncertain by > 40%). It sees collective
-- fluctuations the ensemble spread, which assumes independent bodies, misses.
local err_block, block_levels = 0, {}
do
  local x = {}
  for k = 1, #win.m do x[k] = win.m[k] end
  while #x >= 4 do
    local mean, v = 0, 0
    for k = 1, #x do mean = mean + x[k] / #x end
    for k = 1, #x do v = v + (x[k] - mean)^2 end
    local se = math.sqrt(v / (#x - 1) / #x)
    block_levels[#block_levels + 1] = { blocks = #x, se = se }
    err_block = math.max(err_block, se)
    local y = {}
    for k = 1, #x // 2 do y[k] = 0.5 * (x[2 * k - 1] + x[2 * k]) end
    x = y
  end
end
-- Combined in quadrature: the two overlap (a body's own time noise enters
-- both), so this errs on the large side, by at most sqrt(2).
local phi_sim_err = math.sqrt(err_ensemble^2 + err_block^2)

-- (3) Paired with Jeffery: each body's time average minus that of its own
-- Jeffery orbit from the same initial axis over the same window. The sampling
-- of initial axes is common to both and cancels; what is left is the bodies'
-- departure from Jeffery (interactions, resolution), and its standard error
-- over the bodies says whether sim - theory is more than noise.
local diff, d2 = {}, 0
local acsv = slurry.csv("body_averages.csv", { "body", "sim_deg", "jeffery_deg" })
for i = 1, nb do
  local orbit = R.jeffery_orbit{ aspect = aspect, p0 = p0[i], t_end = strain, samples = samples }
  local sum, w_sum = 0, 0
  for k = 2, #orbit do
    if orbit[k - 1].t >= transient - eps then
      local w = 0.5 * (orbit[k].t - orbit[k - 1].t)
      sum, w_sum = sum + w * (orbit[k].projected + orbit[k - 1].projected), w_sum + 2 * w
    end
  end
  diff[i] = body_avg[i] - sum / w_sum
  acsv:row(i, body_avg[i], sum / w_sum)
end
acsv:close()
local diff_mean = 0
for i = 1, nb do diff_mean = diff_mean + diff[i] / nb end
for i = 1, nb do d2 = d2 + (diff[i] - diff_mean)^2 end
local diff_err = nb > 1 and math.sqrt(d2 / (nb - 1) / nb) or 0 / 0

local T = {}
for k, v in pairs(tensor_sum) do T[k] = v / run_w end
local results = {
  aspect = aspect, phi_sim = phi_sim, phi_sim_err = phi_sim_err, phi_sim_err_ensemble = err_ensemble,
  phi_sim_err_block = err_block, block_levels = #block_levels,
  phi_theory = theory.mean_angle_deg, phi_theory_err = theory.stderr_deg, phi_long_time = theory.long_time_deg,
  sim_minus_theory = phi_sim - theory.mean_angle_deg, sim_minus_theory_err = diff_err,
  sim_minus_theory_paired = diff_mean,
  window = { transient, strain },
  tensor_sim = { xx = T.xx, yy = T.yy, zz = T.zz, xy = T.xy },
  tensor_theory = { xx = theory.tensor.xx, yy = theory.tensor.yy, zz = theory.tensor.zz, xy = theory.tensor.xy },
  tensor_initial = { xx = theory.tensor_initial.xx, yy = theory.tensor_initial.yy, zz = theory.tensor_initial.zz,
                     xy = theory.tensor_initial.xy },
  initial_angle_deg = theory.initial_angle_deg,
  spin_ratio = spin_sum / math.max(spin_n, 1), closest_pair_over_b = closest_min,
  bodies = nb, body_particles = members, particles = sim:particle_count(), cell = L,
  axes = { a_len, b_len }, lattice_across_b = b_len / dx_used,
  lattice_across_minor = minor / dx_used, dx = dx_used, cells_across = cells,
  steps = stats.steps, wall_time_s = stats.wall_time_s, particle_steps_per_s = stats.particle_steps_per_s,
  -- dt: the set-up's; dt_min, dt_max, dt_mean: the run's (a sample time or
  -- the force limit can cut a step below dt).
  dt = info.dt, dt_min = stats.dt_min, dt_max = stats.dt_max, dt_mean = stats.steps > 0 and sim:time() / stats.steps or 0,
  Re = Re, Re_cell = stats.Re, Mach = stats.Mach, density = rho,
  -- K = rho0 c0^2 / (eta rate): bulk modulus over the viscous stress scale (reports/jeffery.md).
  sound_speed = info.sound_speed, stiffness_K = rho * info.sound_speed^2 / (eta * rate),
  rho_min = stats.rho_min, rho_max = stats.rho_max,
  phi_target = phi, phi_nominal = phi_nominal, phi_effective = phi_effective, placement_phi = placement.phi,
  integrator = integrator, operator_applications_per_step = stats.operator_applications_per_step,
}
slurry.result(results)
slurry.log(string.format("anisotropy: r = %.3g: phi_sim %.3f +- %.3f deg (ensemble %.3f, block %.3f), theory %.3f +- %.3f, " ..
                         "sim - theory %+.3f +- %.3f (paired); spin %.3f of -rate/2, closest pair %.3f %s; %d steps in %.1f s (%.3g particle-steps/s)",
                         aspect, phi_sim, phi_sim_err, err_ensemble, err_block, theory.mean_angle_deg, theory.stderr_deg,
                         phi_sim - theory.mean_angle_deg, diff_err, results.spin_ratio, closest_min, minor_name, stats.steps, stats.wall_time_s,
                         stats.particle_steps_per_s))
