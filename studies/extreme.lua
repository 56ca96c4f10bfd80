-- Extreme cases (issue 7, part 2), the slow one: the coarse Jeffery ellipse
-- (studies/jeffery.lua's defaults: r = 1.444, box 5 mm, rate 30, eta 3,
-- Re 0.1, h = dx = 0.2 mm, 625 particles) for many Jeffery periods. Records
-- the time of every 180-degree turn (the orbit period must not drift: first
-- against last half-turns; the first, from the start-up of the flow around the
-- body, is skipped: 'first' is the second), the total mass and the momentum (fluid + bodies)
-- relative to M v_ref. The members' shape is rebuilt from the body frame
-- every step (checked to 1e-14 dx in tests/unit/test_extreme.cpp and
-- test_bodies.cpp; not visible from Lua).
-- Cost (explicit): ~24 s per period on one loaded core; 100 periods ~40 min.
-- integrator=imex (factor 30 by default here) takes far fewer steps.
local periods = param("periods", 3, "simulated time in Jeffery periods")
local h       = param("h", 0.2e-3, "smoothing length = dx [m]")
local integrator = param("integrator", "explicit", "time integrator", { choices = { "explicit", "imex" } })
local acoustic_factor = param("implicit_acoustic_factor", 30.0, "imex: dt up to this multiple of the acoustic limit",
                              { min = 1e-3 })
local shifting = param("shifting", 0.5, "fluid particle shifting strength A (0: off; its velocity correction does not conserve momentum)",
                       { min = 0 })
local a, b, L, rate, eta, Re = 1.3e-3, 0.9e-3, 5e-3, 30.0, 3.0, 0.1
local r = a / b
local rho = Re * eta / (rate * (a / 2)^2)
local T_ref = 2 * math.pi * (r + 1 / r) / rate

local sim = slurry.scene{ dim = 2, box = { L, L }, dx = h, fluid = { viscosity = eta, density = rho }, shear_rate = rate,
                          integrator = integrator, shifting = shifting,
                          implicit_acoustic_factor = integrator == "imex" and acoustic_factor or nil }
local body = sim:add_body(slurry.shape.ellipse{ axes = { a, b }, center = { L / 2, L / 2 }, axis = { 0, 1 } })
local info = sim:info()
local mass0 = sim:particle_count() * info.mass
local p_ref = mass0 * info.reference_speed

local csv = slurry.csv("extreme_long.csv", { "t", "phi_deg", "px", "py" })
local turns, next_turn = {}, 180
local max_p = 0
local stats = sim:run{ t_end = periods * T_ref, sample_every = T_ref / 200, on_sample = function(s)
  local phi = body:orientation_angle()
  local p = s:momentum()
  max_p = math.max(max_p, math.sqrt(p[1]^2 + p[2]^2) / p_ref)
  csv:row(s:time(), phi, p[1] / p_ref, p[2] / p_ref)
  while phi >= next_turn do
    turns[#turns + 1] = s:time()
    next_turn = next_turn + 180
  end
end }
csv:close()
local half = {}
for k = 1, #turns do half[k] = turns[k] - (turns[k - 1] or 0) end
local mass1 = sim:particle_count() * sim:info().mass
slurry.result{
  periods = periods, T_ref = T_ref, half_turns = half, turns = #turns, integrator = integrator,
  first_half_period = half[2], last_half_period = half[#half],
  period_drift = (#half >= 3) and (half[#half] / half[2] - 1) or nil,
  mass_change = mass1 / mass0 - 1, max_momentum = max_p,
  steps = stats.steps, wall_time_s = stats.wall_time_s,
  cost_100_periods_s = stats.wall_time_s / periods * 100,
}
