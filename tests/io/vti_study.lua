-- Grids for tests/io/check_vti.py: sim:sample_grid on a sheared 2D lattice
-- (offset not a whole number of dx) written by grid:write_vti,
-- slurry.write_vti and grid:write_csv, and a 3D slab.
local L, rate = 1e-3, 10.0
local sim = slurry.scene{ dim = 2, box = { L, L }, dx = L / 16, fluid = { viscosity = 0.002, density = 1000 },
                          shear_rate = rate }
sim:run{ t_end = 0.013 / rate }
local g = sim:sample_grid{ n = { 21, 17 }, lo = { -0.1 * L, -0.2 * L }, hi = { 1.1 * L, 1.2 * L } }
g:write_vti("grid.vti")
slurry.write_vti("copy", g)          -- ".vti" appended
g:write_csv("grid")                  -- ".csv" appended, 17 digits (exact)
g:write_csv("short.csv", { digits = 4 })
local sim3 = slurry.scene{ dim = 3, box = { L, L, L }, dx = L / 8, fluid = { viscosity = 0.002, density = 1000 },
                           shear_rate = rate }
local g3 = sim3:sample_grid{ n = { 5, 6, 1 }, lo = { 0, 0, 0.5 * L }, hi = { L, L, 0.5 * L }, fields = { "velocity", "pressure" } }
g3:write_vti("slab.vti")
slurry.result{ L = L, rate = rate, t = sim:time(), count = g.count, count3 = g3.count }
