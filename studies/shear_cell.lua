-- Steady simple shear in a Lees-Edwards cell: the measured viscosity
-- <sigma_xy>/rate against the fluid's, and the velocity profile against the
-- imposed linear one. The default study until the Jeffery orbit lands.
local dim       = param("dim", 2, "dimension (2 or 3)", { choices = { 2, 3 } })
local L         = param("box", 1e-3, "cell edge [m]")
local n         = param("n", 20, "particles across the cell")
local eta       = param("viscosity", 0.02, "dynamic viscosity [Pa s]")
local rho       = param("density", 1000.0, "density [kg/m^3]")
local rate      = param("rate", 10.0, "shear rate [1/s]")
local strain    = param("strain", 2.0, "total strain (>= 1)", { min = 1 })
local model     = param("viscosity_model", "stabilised", "viscous operator",
                        { choices = { "stabilised", "stress_tensor", "central", "morris" } })
local kernel    = param("kernel", "cubic_spline", "kernel", { choices = { "cubic_spline", "wendland_c2" } })
local h_over_dx = param("h_over_dx", 1.0, "smoothing length / lattice spacing", { min = 0.5, max = 3 })
local integrator = param("integrator", "explicit", "time integrator (imex: implicit viscosity, dt free of the viscous limit)",
                         { choices = { "explicit", "imex" } })
local implicit_tolerance = param("implicit_tolerance", 1e-8, "imex: viscous solve tolerance, fraction of v_ref", { min = 1e-14, max = 0.1 })
-- The fluid's own response to its stiffness, without a body (reports/jeffery.md: a held disk's torque grows
-- with K): what the arrangement of a sheared, shifted fluid turns into pressure stress and velocity noise.
local sound_speed = param("sound_speed", 0.0, "artificial sound speed c0 [m/s] (0: automatic)", { min = 0 })
local shifting  = param("shifting", 0.5, "fluid particle shifting strength A (0: off)", { min = 0 })
local jitter    = param("jitter", 0.0, "random displacement of the initial lattice, fraction of dx (0: the perfect "
                        .. "lattice, which a shear keeps ordered)", { min = 0, max = 0.3 })
local seed      = param("seed", 1, "seed of the jitter", { min = 0 })
local pressure_gradient = param("pressure_gradient", "symmetric",
  "pressure term of eq. (1): symmetric or renormalised (stabilised or stress_tensor)", { choices = { "symmetric", "renormalised" } })

local dx = L / n
local sim = slurry.scene{
  dim = dim, box = dim == 2 and { L, L } or { L, L, L },
  dx = dx, h = h_over_dx * dx, kernel = kernel, viscosity_model = model,
  fluid = { viscosity = eta, density = rho, sound_speed = sound_speed > 0 and sound_speed or nil },
  shear_rate = rate, integrator = integrator, shifting = shifting, jitter = jitter, seed = seed,
  pressure_gradient = pressure_gradient,
  implicit_tolerance = integrator == "imex" and implicit_tolerance or nil,
}
local info = sim:info()
-- K = rho0 c0^2 / (eta rate): the bulk modulus over the viscous stress scale; c0 h / nu: whether a sound
-- wave of the kernel's length is damped by viscosity before it crosses the kernel.
local stiffness_K = rho * info.sound_speed^2 / (eta * rate)
local c0h_nu = info.sound_speed * info.h * rho / eta
slurry.log(string.format("shear_cell: %d particles, c0 = %.3g m/s (K = %.3g, c0 h / nu = %.3g), dt = %.3g s, Re = %.3g",
                         sim:particle_count(), info.sound_speed, stiffness_K, c0h_nu, info.dt, info.Re))

-- Sample the stress over the last whole strain unit: on a lattice, adjacent
-- rows realign every unit of strain, which modulates the stress by a few %
-- with that period, so the average must cover whole periods.
local t_end = strain / rate
local t_avg = (strain - 1) / rate
local sum, count = 0, 0
-- Over the same window: the pressure part's normal stress difference and mean (a lattice in shear makes
-- none; a disordered one makes both, growing with K), and the velocity noise relative to the imposed shear.
local n1_p, p_mean, noise = 0, 0, 0
local stress_csv = slurry.csv("stress.csv", { "t", "sigma_xy", "eta_apparent" })
local samples_per_strain = 20
local stats = sim:run{ t_end = t_end, sample_every = 1 / (rate * samples_per_strain), on_sample = function(s)
  local parts = s:stress_parts()
  local sxy = parts.total.xy
  stress_csv:row(s:time(), sxy, sxy / rate)
  -- samples at strain in [strain - 1, strain): one full period, each phase once
  if s:time() >= t_avg - 1e-9 / rate and s:time() < t_end - 1e-9 / rate then
    sum, count = sum + sxy, count + 1
    n1_p = n1_p + parts.pressure.xx - parts.pressure.yy
    p_mean = p_mean - (parts.pressure.xx + parts.pressure.yy) / 2
    noise = noise + s:info().velocity_noise
  end
end }
stress_csv:close()

local profile = slurry.csv("profile.csv", { "y", "vx_sim", "vx_imposed" })
local max_dev = 0
for _, b in ipairs(sim:velocity_profile(n)) do
  local imposed = rate * (b.y - L / 2)
  profile:row(b.y, b.vx, imposed)
  max_dev = math.max(max_dev, math.abs(b.vx - imposed))
end
profile:close()

local eta_measured = sum / count / rate
slurry.result{
  eta_measured = eta_measured, eta = eta, eta_error = eta_measured / eta - 1,
  profile_max_deviation = max_dev / (rate * L / 2),
  particles = sim:particle_count(), steps = stats.steps, wall_time_s = stats.wall_time_s, integrator = integrator,
  operator_applications_per_step = stats.operator_applications_per_step, dt = stats.dt_max,
  Re = stats.Re, Mach = stats.Mach, rho_min = stats.rho_min, rho_max = stats.rho_max,
  sound_speed = info.sound_speed, stiffness_K = stiffness_K, c0h_nu = c0h_nu,
  -- over eta rate, and over the wall speed rate L / 2
  pressure_N1 = n1_p / count / (eta * rate), pressure_mean = p_mean / count / (eta * rate),
  velocity_noise = noise / count / (rate * L / 2),
}
slurry.log(string.format("shear_cell: eta measured %.5g Pa s (error %+.3f%%), %d steps in %.2f s",
                         eta_measured, 100 * (eta_measured / eta - 1), stats.steps, stats.wall_time_s))
