-- Fuzz-style input-safety test (issue 9): many randomly malformed option
-- tables fed to the API. Every call must either succeed or raise a Lua error
-- with a message; a crash, abort or hang fails the test (CTest sees the exit
-- status). The generator is seeded, so a failure reproduces.
local seed = param("seed", 12345, "random seed")
local rounds = param("rounds", 400, "malformed tables per API function")
math.randomseed(seed)

local function pick(list) return list[math.random(#list)] end
local weird_numbers = { 0, -1, 1e-300, 1e300, 0 / 0, math.huge, -math.huge, 2 ^ 53, -0.0, 3, 0.5, 1e-4, 1e-3 }
local function any_value(depth)
  depth = depth or 0
  local kind = math.random(8)
  if kind == 1 then return pick(weird_numbers)
  elseif kind == 2 then return pick({ "", "shear", "rest", "cubic_spline", "wendland_c2", "stabilised", "morris", "x" })
  elseif kind == 3 then return math.random() < 0.5
  elseif kind == 4 and depth < 2 then
    local t = {}
    for i = 1, math.random(0, 4) do t[i] = any_value(depth + 1) end
    return t
  elseif kind == 5 then return function() return pick(weird_numbers), pick(weird_numbers) end
  elseif kind == 6 then return { 1e-3, 1e-3 }
  elseif kind == 7 then return { 1e-3, 1e-3, 1e-3 }
  end
  return nil
end

local scene_keys = { "dim", "box", "dx", "h", "kernel", "fluid", "shear_rate", "initial_velocity",
                     "viscosity_model", "stabilisation", "dt_safety", "jitter", "seed", "dimm", "bx", 1 }
local fluid_keys = { "viscosity", "density", "sound_speed", "background_pressure", "eos", "tait_gamma", "viscosty" }

local function malformed_scene()
  if math.random() < 0.6 then
    -- A valid small scene with one or two keys mutated: reaches the deeper checks.
    local t = pick({ { dim = 2, box = { 1e-3, 1e-3 }, dx = 2.5e-4, fluid = { viscosity = 1 }, shear_rate = 10 },
                     { dim = 3, box = { 1e-3, 1e-3, 1e-3 }, dx = 2.5e-4, fluid = { viscosity = 1 }, shear_rate = 10 },
                     { dim = 2, box = { 1e-3, 1e-3 }, dx = 2.5e-4, fluid = { viscosity = 1, sound_speed = 1 } } })
    for _ = 1, math.random(0, 2) do
      if math.random() < 0.5 and type(t.fluid) == "table" then t.fluid[pick(fluid_keys)] = any_value() else t[pick(scene_keys)] = any_value() end
    end
    return t
  end
  local t = { dim = pick({ 2, 2, 3, 4, "2", 2.5 }), box = pick({ { 1e-3, 1e-3 }, { 1e-3, 1e-3, 1e-3 }, { 1e-3 }, "box", { 0 / 0, 1 } }),
              dx = pick({ 2.5e-4, 1e-4, 0, -1, 0 / 0, "a" }),
              fluid = { viscosity = pick({ 1, 0, -1, 0 / 0, "v" }), density = pick({ 1000, 0, 1e-9 }) } }
  if math.random() < 0.5 then t.fluid[pick(fluid_keys)] = any_value() end
  for _ = 1, math.random(0, 3) do t[pick(scene_keys)] = any_value() end
  if math.random() < 0.2 then t.fluid = any_value() end
  return t
end

local counts = { ok = 0, error = 0 }
local function try(f, ...)
  local ok, err = pcall(f, ...)
  if ok then counts.ok = counts.ok + 1
  else
    assert(type(err) == "string" and #err > 0, "an error without a message")
    counts.error = counts.error + 1
  end
  return ok, err
end

for _ = 1, rounds do
  local ok, sim = try(slurry.scene, malformed_scene())
  if ok and sim:particle_count() <= 2000 then
    local opts = { t_end = pick({ 1e-6, 1e-5, -1, 0, 0 / 0, "t" }) }
    for _ = 1, math.random(0, 3) do
      opts[pick({ "t_end", "dt", "sample_every", "on_sample", "tend" })] = any_value()
    end
    try(sim.run, sim, opts)
    try(sim.velocity_profile, sim, any_value())
    try(sim.stress, sim)
  end
  local placement = { dim = pick({ 2, 3, 5 }), box = any_value(), shape = pick({ "sphere", "disk", "spheroid", "ellipse", "cube" }) }
  for _ = 1, math.random(0, 4) do
    placement[pick({ "d", "axes", "n", "phi", "orientation", "axis", "min_gap", "seed", "max_attempts", "nn" })] = any_value()
  end
  if placement.n and type(placement.n) == "number" and placement.n > 500 then placement.n = 500 end
  placement.max_attempts = 200
  try(slurry.random_placement, placement)
  if slurry.reference then
    for _, name in ipairs({ "jeffery_angle", "jeffery_period", "fit_period", "batchelor" }) do
      local f = slurry.reference[name]
      if f then try(f, any_value(), any_value(), any_value()) end
    end
  end
end
slurry.result(counts)
assert(counts.error > rounds / 2, "the generator should mostly produce bad input")
