-- Options of add_body are checked strictly.
local sim = slurry.scene{ dim = 2, box = { 2e-3, 2e-3 }, dx = 1e-4, fluid = { viscosity = 1, density = 1000 }, shear_rate = 10 }
sim:add_body(slurry.shape.disk{ d = 0.6e-3, center = { 1e-3, 1e-3 } }, { densty = 2000 })
