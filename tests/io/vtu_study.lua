-- Snapshots for tests/io/check_vtu.py: a sheared 2D cell with a disk and a
-- 3D cell without bodies, written by sim:write_vtu and by run{snapshots}.
local L, rate, n = 1e-3, 10.0, 16
local sim = slurry.scene{ dim = 2, box = { L, L }, dx = L / n, fluid = { viscosity = 0.002, density = 1000 },
                          shear_rate = rate }
local body = sim:add_body(slurry.shape.ellipse{ axes = { 0.4 * L, 0.25 * L }, center = { L / 2, L / 2 }, axis = { 1, 1 } })
sim:write_vtu("start.vtu", { "velocity", "density", "pressure", "body_id", "shear_rate" })
sim:run{ t_end = 0.2 / rate, snapshots = { every = 0.05 / rate, path = "series/cell",
                                            fields = { "velocity", "density", "body_id" } } }
sim:write_vtu("end")
local X, w = body:position(), body:angular_velocity()
local ax = body:axis()

local sim3 = slurry.scene{ dim = 3, box = { L, L, L }, dx = L / 8, fluid = { viscosity = 0.002, density = 1000 },
                           shear_rate = rate }
sim3:run{ t_end = 0.02 / rate, snapshots = { every = 0.01 / rate } }   -- default path "snapshots/"
slurry.result{
  L = L, rate = rate, n = n, particles = sim:particle_count(), members = body:particle_count(),
  t_end = sim:time(), body_x = X[1], body_y = X[2], body_omega = w, axis_x = ax[1], axis_y = ax[2],
  particles3 = sim3:particle_count(), t3 = sim3:time(),
}
