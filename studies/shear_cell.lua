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

local dx = L / n
local sim = slurry.scene{
  dim = dim, box = dim == 2 and { L, L } or { L, L, L },
  dx = dx, h = h_over_dx * dx, kernel = kernel, viscosity_model = model,
  fluid = { viscosity = eta, density = rho },
  shear_rate = rate, integrator = integrator,
  implicit_tolerance = integrator == "imex" and implicit_tolerance or nil,
}
local info = sim:info()
slurry.log(string.format("shear_cell: %d particles, c0 = %.3g m/s, dt = %.3g s, Re = %.3g",
                         sim:particle_count(), info.sound_speed, info.dt, info.Re))

-- Sample the stress over the last whole strain unit: on a lattice, adjacent
-- rows realign every unit of strain, which modulates the stress by a few %
-- with that period, so the average must cover whole periods.
local t_end = strain / rate
local t_avg = (strain - 1) / rate
local sum, count = 0, 0
local stress_csv = slurry.csv("stress.csv", { "t", "sigma_xy", "eta_apparent" })
local samples_per_strain = 20
local stats = sim:run{ t_end = t_end, sample_every = 1 / (rate * samples_per_strain), on_sample = function(s)
  local sxy = s:stress().xy
  stress_csv:row(s:time(), sxy, sxy / rate)
  -- samples at strain in [strain - 1, strain): one full period, each phase once
  if s:time() >= t_avg - 1e-9 / rate and s:time() < t_end - 1e-9 / rate then sum, count = sum + sxy, count + 1 end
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
}
slurry.log(string.format("shear_cell: eta measured %.5g Pa s (error %+.3f%%), %d steps in %.2f s",
                         eta_measured, 100 * (eta_measured / eta - 1), stats.steps, stats.wall_time_s))
