-- sim:sample_grid's option errors (issue 9): each names the script line and
-- the option. pcall keeps them in one script; the location is checked too.
local sim = slurry.scene{ dim = 2, box = { 1e-3, 1e-3 }, dx = 1e-4, fluid = { viscosity = 0.002 }, shear_rate = 10 }
local function fails(opts, pattern)
  local ok, msg = pcall(sim.sample_grid, sim, opts)
  assert(not ok, "expected an error matching " .. pattern)
  assert(msg:find("^[^ ]*sample_grid_errors%.lua:%d+: "), "no script location in: " .. msg)
  assert(msg:find(pattern), "message '" .. msg .. "' does not match '" .. pattern .. "'")
end
fails({ nn = { 4, 4 } }, "unknown key 'nn' in sample_grid %(did you mean 'n'%?%)")
fails({ n = { 1, 4 } }, "sample_grid.n%[1%] = 1: a grid needs at least 2 points along an axis with lo < hi")
fails({ n = { 0, 4 } }, "sample_grid.n%[1%] must lie in %[1, 100000%], got 0")
fails({ n = { 4.5, 4 } }, "sample_grid.n%[1%] must be an integer, got 4.5")
fails({ n = { 4, 4, 4 } }, "sample_grid.n: expected 2 numbers, got 3")
fails({ lo = { 0, 5e-4 }, hi = { 1e-3, 2e-4 } }, "sample_grid: lo%[2%] = 0.0005 must be below hi%[2%] = 0.0002")
fails({ lo = { 0, 5e-4 }, hi = { 1e-3, 5e-4 } }, "sample_grid: lo%[2%] = hi%[2%] = 0.0005 is a plane: give n%[2%] = 1")
fails({ fields = { "velocty" } }, "sample_grid.fields: unknown field 'velocty' %(did you mean 'velocity'%?%); known: velocity shear_rate density pressure")
fails({ weights = "sheppard" }, "sample_grid.weights: 'sheppard' is not one of: 'linear' 'shepard'")
fails(7, "sample_grid: options must be a table")
local central = slurry.scene{ dim = 2, box = { 1e-3, 1e-3 }, dx = 1e-4, h = 1.3e-4, fluid = { viscosity = 0.002 },
                              shear_rate = 10, viscosity_model = "central" }
local ok, msg = pcall(central.sample_grid, central, { fields = { "shear_rate" } })
assert(not ok and msg:find("field 'shear_rate': needs viscosity_model \"stabilised\""), msg)
-- Without shear_rate requested, the other models sample the rest by default.
local g = central:sample_grid{ n = { 3, 3 } }
assert(g.fields[1] == "velocity" and g.fields[2] == "density" and g.vx and not g.shear_rate, "central defaults")
-- A plane: n = 1 where lo = hi.
local line = sim:sample_grid{ n = { 5, 1 }, lo = { 0, 5e-4 }, hi = { 1e-3, 5e-4 } }
assert(line.count == 5 and line.y[5] == 5e-4, "a line of 5 points")
-- The grid writers refuse what is not a grid.
local ok2, msg2 = pcall(slurry.write_vti, "x.vti", { dim = 2 })
assert(not ok2 and msg2:find("slurry.write_vti grid.n is required"), msg2)
