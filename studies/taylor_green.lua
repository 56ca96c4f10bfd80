-- Taylor-Green vortex (2D, periodic): the velocity decays as exp(-2 nu k^2 t)
-- (physics.md; an exact Navier-Stokes solution at any Reynolds number).
-- Runs a sequence of resolutions for each viscous operator and writes the
-- decay-rate error, the observed convergence order and the wall time
-- (error against run time) to taylor_green.csv; scripts/make_reports.py turns
-- the committed copy in reports/data/ into reports/taylor_green.md.
local L      = param("box", 1e-3, "box edge = wavelength [m]")
local eta    = param("viscosity", 1e-3, "dynamic viscosity [Pa s]")
local rho    = param("density", 1000.0, "density [kg/m^3]")
local U      = param("U", 1e-3, "velocity amplitude [m/s] (Re = rho U L / eta)")
local decays = param("decay_times", 0.5, "run length in units of 1/(2 nu k^2)")
local ns     = param("resolutions", "16,32,64", "particles per wavelength, comma-separated")
local models = param("models", "stabilised,stress_tensor,morris", "viscous operators, comma-separated")
local h_over_dx = param("h_over_dx", 1.0, "smoothing length / spacing", { min = 0.5, max = 3 })

local function split(s, conv)
  local out = {}
  for item in s:gmatch("[^,]+") do out[#out + 1] = conv and conv(item) or item end
  return out
end
local resolutions = split(ns, function(x)
  local v = tonumber(x)
  if not v or v < 4 or v ~= math.floor(v) then error("resolutions: '" .. x .. "' is not an integer >= 4") end
  return v
end)

local k = 2 * math.pi / L
local nu = eta / rho
local t_end = decays / (2 * nu * k * k)
local csv = slurry.csv("taylor_green.csv",
  { "model_index", "n", "h", "particles", "steps", "wall_time_s", "rate_sim", "rate_exact", "rate_error" })
local results = {}
for mi, model in ipairs(split(models)) do
  local previous
  for _, n in ipairs(resolutions) do
    local dx = L / n
    local sim = slurry.scene{
      dim = 2, box = { L, L }, dx = dx, h = h_over_dx * dx, viscosity_model = model,
      fluid = { viscosity = eta, density = rho },
      initial_velocity = function(x, y)
        return U * math.sin(k * x) * math.cos(k * y), -U * math.cos(k * x) * math.sin(k * y)
      end,
    }
    local ke0 = sim:kinetic_energy()
    local stats = sim:run{ t_end = t_end }
    local rate = -math.log(sim:kinetic_energy() / ke0) / (2 * sim:time())
    local exact = 2 * nu * k * k
    local err = rate / exact - 1
    csv:row(mi, n, h_over_dx * dx, sim:particle_count(), stats.steps, stats.wall_time_s, rate, exact, err)
    local order
    if previous then order = math.log(math.abs(previous.err / err)) / math.log(n / previous.n) end
    results[#results + 1] = { model = model, n = n, rate_error = err, wall_time_s = stats.wall_time_s,
                              observed_order = order, Re = rho * U * L / eta, Mach = stats.Mach }
    slurry.log(string.format("taylor_green %-13s n=%4d error %+.3e  %6.1f s%s", model, n, err,
                             stats.wall_time_s, order and string.format("  order %.2f", order) or ""))
    previous = { n = n, err = err }
  end
end
csv:close()
slurry.result{ runs = results, models = split(models), Re = rho * U * L / eta }
