-- The stability map of the imex integrator (issue 7, parts 1 and 3): is its
-- stable time step independent of the viscosity? The same jittered
-- Lees-Edwards shear cell as studies/stability.lua (1 mm, rate 10/s, rho
-- 1000), and the Jeffery ellipse (studies/jeffery.lua's, h = dx = 0.2 mm, at
-- a real density 994 kg/m^3), each at several viscosities with the sound
-- speed held fixed, so that the acoustic limit 0.25 h / c0 is the same for
-- all of them while the explicit viscous limit 0.125 h^2 rho / eta falls in
-- proportion to 1 / eta. dt is swept as a multiple of the acoustic limit.
-- A run counts as stable when it is not stopped (blow-up detection, or the
-- viscous solve not converging in implicit_max_iterations: recorded apart,
-- since that is a cost limit, not an instability) and its peculiar kinetic
-- energy grew less than 10x between the first tenth of the steps and the
-- end (studies/stability.lua's criterion). The advective limit 0.25 h / v_ref
-- is recorded too: imex does not lift it.
-- The cell's c0 is 10 m/s (K = rho0 c0^2 / (eta rate) = 1e4 .. 1 over the
-- viscosities): at 100 m/s the jittered start's density error releases
-- acoustic waves of ~0.2 m/s (50 v_ref) that a low viscosity (1 Pa s) does
-- not damp within 16 steps, and the blow-up detection stops them as runaway
-- kinetic energy: the start, not the integrator.
local steps   = param("steps", 200, "steps per run")
local factors = param("factors", "1,3,10,30,100,300,1000,3000,10000,30000", "dt / acoustic limit 0.25 h/c0, comma-separated")
local cell_viscosities = param("cell_viscosities", "1,10,100,1000,10000", "shear cell: viscosities [Pa s], comma-separated")
local jeffery_viscosities = param("jeffery_viscosities", "3,30,300", "Jeffery ellipse: viscosities [Pa s], comma-separated ('' for none)")
local dims    = param("dims", "2,3", "shear cell: dimensions")
local n2      = param("n2", 12, "particles across a 2D cell")
local n3      = param("n3", 8, "particles across a 3D cell")
local cell_c0 = param("cell_sound_speed", 10.0, "shear cell: sound speed [m/s] (the automatic one at 10 Pa s)", { min = 0 })
local jeffery_c0 = param("jeffery_sound_speed", 20.0, "Jeffery ellipse: sound speed [m/s]", { min = 0 })
local max_iterations = param("implicit_max_iterations", 2000, "imex: BiCGSTAB iterations before a run is stopped", { min = 1 })

local function list(s)
  local out = {}
  for x in s:gmatch("[^,]+") do out[#out + 1] = assert(tonumber(x), "not a number: " .. x) end
  return out
end
local fs = list(factors)

local csv = slurry.csv("stability_imex.csv", { "scene_index", "dim", "viscosity", "factor", "dt", "dt_acoustic",
  "dt_viscous", "dt_advective", "outcome", "steps_done", "energy_growth", "applications_per_step" })
-- scene_index: 1 the shear cell, 2 the Jeffery ellipse
-- outcome: 1 stable, 0 unstable (stopped or energy growth >= 10), -1 the solve did not converge
local summary = {}

local function sweep(name, dim, eta, make)
  local info = make():info()
  local acoustic = 0.25 * info.h / info.sound_speed
  local viscous = 0.125 * info.h ^ 2 * info.density / eta
  local advective = 0.25 * info.h / info.reference_speed
  local largest, first_unstable, first_unconverged = 0, nil, nil
  local stopped = {}
  for _, f in ipairs(fs) do
    local sim = make()
    local dt = f * acoustic
    local early = math.max(1, steps // 10)
    local e1, growth, apps = 0, math.huge, 0
    local ok, err = pcall(function()
      local s1 = sim:run{ t_end = early * dt, dt = dt }
      e1 = sim:peculiar_kinetic_energy()
      local s2 = sim:run{ t_end = steps * dt, dt = dt }
      apps = (s1.operator_applications + s2.operator_applications) / math.max(1, s1.steps + s2.steps)
    end)
    local outcome = 0
    if not ok then stopped[#stopped + 1] = { factor = f, reason = (tostring(err):gsub("^[^:]*:%d+: ", ""):gsub(" at step .*", "")) } end
    if ok then
      growth = sim:peculiar_kinetic_energy() / math.max(e1, 1e-300)
      outcome = growth <= 10 and 1 or 0
    elseif tostring(err):find("did not converge", 1, true) or tostring(err):find("implicit_max_iterations", 1, true) then
      outcome = -1
    end
    csv:row(name == "cell" and 1 or 2, dim, eta, f, dt, acoustic, viscous, advective, outcome, sim:steps(),
            growth == math.huge and -1 or growth, apps)
    if outcome == 1 then largest = math.max(largest, f)
    elseif outcome == 0 then first_unstable = first_unstable or f
    else first_unconverged = first_unconverged or f end
    slurry.log(string.format("imex %-7s %dD eta %-6g dt %5gx acoustic (%8.3gx viscous): %s%s", name, dim, eta, f,
      dt / viscous, outcome == 1 and "stable" or outcome == 0 and "UNSTABLE" or "solve not converged",
      ok and string.format(", %.1f applications/step", apps) or ""))
  end
  summary[#summary + 1] = {
    scene = name, dim = dim, viscosity = eta, dt_acoustic = acoustic, dt_viscous = viscous, dt_advective = advective,
    largest_stable_factor = largest, largest_stable_dt = largest * acoustic,
    largest_stable_over_viscous = largest * acoustic / viscous,
    first_unstable_factor = first_unstable, first_unconverged_factor = first_unconverged, stopped = stopped,
  }
end

for _, dim in ipairs(list(dims)) do
  local n = dim == 2 and n2 or n3
  local L = 1e-3
  for _, eta in ipairs(list(cell_viscosities)) do
    sweep("cell", dim, eta, function()
      return slurry.scene{
        dim = dim, box = dim == 2 and { L, L } or { L, L, L }, dx = L / n, shear_rate = 10, jitter = 0.05, seed = 7,
        fluid = { viscosity = eta, density = 1000, sound_speed = cell_c0 }, integrator = "imex",
        implicit_acoustic_factor = 1e4, implicit_max_iterations = max_iterations,
      }
    end)
  end
end
-- The Jeffery ellipse (1.3 x 0.9 mm, 5 mm cell, rate 30, h = dx = 0.2 mm).
for _, eta in ipairs(list(jeffery_viscosities)) do
  local L = 5e-3
  sweep("jeffery", 2, eta, function()
    local sim = slurry.scene{
      dim = 2, box = { L, L }, dx = 0.2e-3, shear_rate = 30, shifting = 0.5,
      fluid = { viscosity = eta, density = 994, sound_speed = jeffery_c0 }, integrator = "imex",
      implicit_acoustic_factor = 1e4, implicit_max_iterations = max_iterations,
    }
    sim:add_body(slurry.shape.ellipse{ axes = { 1.3e-3, 0.9e-3 }, center = { L / 2, L / 2 }, axis = { 0, 1 } })
    return sim
  end)
end
csv:close()
slurry.result{ cases = summary, factors = fs, steps = steps }
