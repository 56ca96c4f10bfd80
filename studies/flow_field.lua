-- The flow around a rigid ellipse in shear (the paper's Fig. 3, issue 9):
-- the scene of studies/jeffery.lua, run until the major axis reaches each
-- of the requested orientation angles, where the SPH velocity and shear
-- rate are sampled on a regular grid over the cell (sim:sample_grid).
-- Writes field_phiNNN.csv (x, y, vx, vy, shear_rate) and field_phiNNN.vti
-- (ParaView) per angle; scripts/make_reports.py flow_field draws the shear
-- rate / rate with the lab-frame streamlines and the ellipse outline.
-- Angles as in studies/jeffery.lua: phi from the gradient direction y
-- towards the flow x, unwrapped (180 is the start orientation again, after
-- the disturbance flow has developed; at t = 0 the fluid is still in pure shear).
local h        = param("h", 0.2e-3, "smoothing length = lattice spacing [m]", { above = 0 })
local a        = param("a", 1.3e-3, "major axis, full length [m]", { above = 0 })
local b        = param("b", 0.9e-3, "minor axis, full length [m]", { above = 0 })
local L        = param("box", 5e-3, "cell edge [m]", { above = 0 })
local rate     = param("rate", 30.0, "shear rate [1/s]", { above = 0 })
local eta      = param("viscosity", 3.0, "dynamic viscosity [Pa s]", { above = 0 })
local Re       = param("Re", 0.1, "particle Reynolds number rate (a/2)^2 rho / eta (sets the density)", { above = 0 })
local angles_s = param("angles", "45,180", "orientation angles [deg] at which to sample, comma-separated, increasing")
local n        = param("n", 100, "grid points along each edge of the cell")
local digits   = param("digits", 17, "significant digits in the CSV (17: exact)")
local weights  = param("weights", "linear", "grid interpolation weights", { choices = { "linear", "shepard" } })

local angles = {}
for s in angles_s:gmatch("[^,]+") do
  local v = tonumber(s)
  if not v or v <= 0 or (#angles > 0 and v <= angles[#angles]) then
    error("angles: '" .. s .. "' is not a positive angle above the previous one")
  end
  angles[#angles + 1] = v
end

local r = a / b
local rho = Re * eta / (rate * (a / 2)^2)
local T_ref = 2 * math.pi * (r + 1 / r) / rate
local sim = slurry.scene{
  dim = 2, box = { L, L }, dx = h, h = h, fluid = { viscosity = eta, density = rho }, shear_rate = rate,
}
local body = sim:add_body(slurry.shape.ellipse{ axes = { a, b }, center = { L / 2, L / 2 }, axis = { 0, 1 } })
slurry.log(string.format("flow_field: %d particles, r = %.3f, T_ref = %.4g s, sampling at %s deg on a %d x %d grid",
                         sim:particle_count(), r, T_ref, angles_s, n, n))

local results = { angles = {}, aspect = r, period_ref = T_ref, density = rho, particles = sim:particle_count(),
                  body_particles = body:particle_count(), grid_n = n, weights = weights }
local next_angle, grid_seconds = 1, 0
local function sample(s)
  local phi = body:orientation_angle()
  if next_angle > #angles or phi < angles[next_angle] then return end
  local clock = os.clock()
  local g = s:sample_grid{ n = { n, n }, lo = { 0, 0 }, hi = { L, L }, fields = { "velocity", "shear_rate" },
                           weights = weights }
  grid_seconds = math.max(grid_seconds, os.clock() - clock)
  local name = string.format("field_phi%03d", math.floor(angles[next_angle] + 0.5))
  g:write_csv(name .. ".csv", { digits = digits })
  g:write_vti(name .. ".vti")
  local X, ax = body:position(), body:axis()
  local mean, peak = 0, 0
  for k = 1, g.count do
    mean = mean + g.shear_rate[k] / g.count
    peak = math.max(peak, g.shear_rate[k])
  end
  results.angles[#results.angles + 1] = {
    target = angles[next_angle], phi = phi, t = s:time(), strain = rate * s:time(), file = name,
    center = { X[1], X[2] }, axis = { ax[1], ax[2] }, omega = body:angular_velocity(),
    mean_shear_rate = mean, max_shear_rate = peak,
  }
  slurry.log(string.format("flow_field: phi = %.2f deg at t = %.4g s: %s (mean shear rate / rate %.4f, max %.3f)",
                           phi, s:time(), name, mean / rate, peak / rate))
  next_angle = next_angle + 1
end
-- Sampled at the first of 1000 samples per period at or past each angle (a
-- sample is at most ~0.5 deg late). The run goes 10% past Jeffery's time for
-- the last angle (at h = 0.2 mm the simulated orbit is ~4% slow).
local stats = sim:run{ t_end = 1.1 * T_ref * angles[#angles] / 360, sample_every = T_ref / 1000, on_sample = sample }
if next_angle <= #angles then error("the body did not reach " .. angles[next_angle] .. " deg") end
results.grid_seconds = grid_seconds
results.steps, results.wall_time_s = stats.steps, stats.wall_time_s
slurry.result(results)
