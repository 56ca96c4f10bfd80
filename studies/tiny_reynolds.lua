-- A tiny particle Reynolds number without density scaling (issue 7, the
-- extreme cases, with the implicit step of part 3): the paper's Jeffery
-- set-up scaled down 100x (ellipse 13 x 9 um, cell 50 um, h = dx = 2.5 um,
-- 3.6 particles across the minor axis), eta 3 Pa s, rate 30/s, a slurry's own
-- density 1000 kg/m^3: Re_p = rate (a/2)^2 rho0 / eta = 4.2e-7. The explicit
-- step refuses it (its viscous limit ~9e-11 s: ~5.7e9 steps a period,
-- tests/lua/tiny_reynolds.lua); integrator = "imex" runs it. Writes
-- tiny_reynolds.csv (t, phi_sim, phi_ref) and the angle error at the end.
local periods = param("periods", 1.0, "simulated time in Jeffery periods")
local factor  = param("implicit_acoustic_factor", 1000.0, "dt up to this multiple of the acoustic limit", { min = 1e-3 })
local density = param("density", 1000.0, "fluid density [kg/m^3] (no density scaling)", { min = 0 })
-- Until session 9 the solve's guess made the full period stop at step 2272
-- at the default tolerance 1e-8 (docs/integrators.md).
local tolerance = param("implicit_tolerance", 1e-8, "imex: solve tolerance, fraction of v_ref", { min = 1e-14, max = 0.1 })
local a, b, L, h, rate, eta = 13e-6, 9e-6, 50e-6, 2.5e-6, 30.0, 3.0
local r = a / b
local T_ref = 2 * math.pi * (r + 1 / r) / rate
local sim = slurry.scene{ dim = 2, box = { L, L }, dx = h, shear_rate = rate, integrator = "imex",
                          implicit_acoustic_factor = factor, implicit_tolerance = tolerance, fluid = { viscosity = eta, density = density } }
local body = sim:add_body(slurry.shape.ellipse{ axes = { a, b }, center = { L / 2, L / 2 }, axis = { 0, 1 } })
local info = sim:info()
local csv = slurry.csv("tiny_reynolds.csv", { "t", "phi_sim", "phi_ref" })
local max_err = 0
local stats = sim:run{ t_end = periods * T_ref, sample_every = T_ref / 100, on_sample = function(s)
  local phi, ref = body:orientation_angle(), slurry.reference.jeffery_angle(s:time(), r, rate)
  csv:row(s:time(), phi, ref)
  max_err = math.max(max_err, math.abs(phi - ref))
end }
csv:close()
slurry.result{
  Re_p = rate * (a / 2)^2 * density / eta, density = density, particles = sim:particle_count(),
  body_particles = body:particle_count(), across_minor = b / h, sound_speed = info.sound_speed,
  dt_viscous_explicit = info.dt_viscous, dt = stats.dt_max, dt_over_viscous = stats.dt_max / info.dt_viscous,
  explicit_steps_estimate = periods * T_ref / (0.9 * info.dt_viscous),
  steps = stats.steps, operator_applications_per_step = stats.operator_applications_per_step,
  wall_time_s = stats.wall_time_s, max_angle_error_deg = max_err,
  final_angle_deg = body:orientation_angle(), final_angle_ref_deg = slurry.reference.jeffery_angle(sim:time(), r, rate),
  rho_min = stats.rho_min, rho_max = stats.rho_max, Mach = stats.Mach,
}
slurry.log(string.format("tiny_reynolds: Re_p %.3g, %d steps (dt %.3g s, %.0fx the explicit viscous limit), %.1f applications/step, %.1f s; max angle error %.2f deg",
                         rate * (a / 2)^2 * density / eta, stats.steps, stats.dt_max, stats.dt_max / info.dt_viscous,
                         stats.operator_applications_per_step, stats.wall_time_s, max_err))
