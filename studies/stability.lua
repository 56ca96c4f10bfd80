-- The stability map (issue 7, part 1): for a Lees-Edwards shear cell started
-- from a jittered lattice, sweep the time step across the viscous limit (a
-- low-Reynolds cell, where it binds) and the acoustic limit (a high-Reynolds
-- cell), for every viscous operator, both kernels, h/dx = 1 and 1.3, 2D and
-- 3D. Each run either stays bounded for `steps` steps or is stopped by the
-- blow-up detection (non-finite values, density outside [0.5, 1.5] rho0,
-- runaway kinetic energy) or its velocity noise grows: the peculiar kinetic
-- energy at the end more than 10 times that after the first tenth of the
-- steps (the jitter's own noise decays or stays; an unstable mode grows).
-- The largest stable multiple of the textbook limit is recorded next to the
-- automatic step, which must sit inside.
--   textbook limits (physics.md section 1): viscous 0.125 h^2 rho/eta, acoustic 0.25 h/c0
local steps   = param("steps", 400, "steps per run (an unstable mode grows by e^20 or more)")
local factors = param("factors", "0.25,0.5,0.75,1,1.25,1.5,2,3,4,6,8,12", "dt / textbook limit, comma-separated")
local dims    = param("dims", "2,3", "dimensions")
local n2      = param("n2", 12, "particles across a 2D cell")
local n3      = param("n3", 8, "particles across a 3D cell")

local function list(s, conv)
  local out = {}
  for x in s:gmatch("[^,]+") do out[#out + 1] = conv and assert(tonumber(x), "not a number: " .. x) or x end
  return out
end
local fs = list(factors, true)
local models = { "stabilised", "stress_tensor", "central", "morris" }
local kernels = { "cubic_spline", "wendland_c2" }
local ratios = { 1.0, 1.3 }
-- Two regimes on the same cell (L = 1 mm, rate 10/s, rho 1000): eta = 1 Pa s
-- makes the viscous limit bind (Re 0.005), eta = 1e-4 the acoustic one (Re 50).
local regimes = { { name = "viscous", eta = 1.0 }, { name = "acoustic", eta = 1e-4 } }

local csv = slurry.csv("stability.csv", { "dim", "model_index", "kernel_index", "h_over_dx", "regime_index",
  "factor", "dt", "dt_auto", "dt_textbook", "stable", "steps_done", "energy_growth" })
local summary = {}
for _, dim in ipairs(list(dims, true)) do
  local n = dim == 2 and n2 or n3
  local L = 1e-3
  for mi, model in ipairs(models) do
    for ki, kernel in ipairs(kernels) do
      for _, hdx in ipairs(ratios) do
        for ri, regime in ipairs(regimes) do
          local dx = L / n
          local function make()
            return slurry.scene{
              dim = dim, box = dim == 2 and { L, L } or { L, L, L }, dx = dx, h = hdx * dx,
              kernel = kernel, viscosity_model = model, shear_rate = 10, jitter = 0.05, seed = 7,
              fluid = { viscosity = regime.eta, density = 1000 },
            }
          end
          local probe = make()
          local info = probe:info()
          local textbook = regime.name == "viscous" and 0.125 * info.h ^ 2 * 1000 / regime.eta
                                                    or 0.25 * info.h / info.sound_speed
          local largest_stable, smallest_unstable = 0, math.huge
          for _, f in ipairs(fs) do
            local sim = make()
            local dt = f * textbook
            local early = math.max(1, steps // 10)
            local e1, growth = 0, math.huge
            local ok = pcall(function()
              sim:run{ t_end = early * dt, dt = dt }
              e1 = sim:peculiar_kinetic_energy()
              sim:run{ t_end = steps * dt, dt = dt }
            end)
            if ok then
              growth = sim:peculiar_kinetic_energy() / math.max(e1, 1e-300)
              if not (growth <= 10) then ok = false end
            end
            csv:row(dim, mi, ki, hdx, ri, f, dt, info.dt, textbook, ok and 1 or 0, sim:steps(),
                    growth == math.huge and -1 or growth)
            if ok then largest_stable = math.max(largest_stable, f)
            else smallest_unstable = math.min(smallest_unstable, f) end
          end
          local auto = info.dt / textbook
          summary[#summary + 1] = {
            dim = dim, model = model, kernel = kernel, h_over_dx = hdx, regime = regime.name,
            largest_stable = largest_stable, smallest_unstable = smallest_unstable ~= math.huge and smallest_unstable or nil,
            auto_factor = auto, auto_inside = auto <= largest_stable,
          }
          slurry.log(string.format("stability %dD %-13s %-12s h/dx=%.1f %-8s: stable up to %.2fx, auto %.2fx%s",
            dim, model, kernel, hdx, regime.name, largest_stable, auto, auto <= largest_stable and "" or "  AUTO OUTSIDE"))
        end
      end
    end
  end
end
csv:close()
slurry.result{ cases = summary, models = models, kernels = kernels, regimes = { "viscous", "acoustic" } }
