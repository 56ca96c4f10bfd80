-- Bodies are added before the first run.
local sim = slurry.scene{ dim = 2, box = { 2e-3, 2e-3 }, dx = 1e-4, fluid = { viscosity = 1, density = 1000 }, shear_rate = 10 }
sim:run{ t_end = 1e-6 }
sim:add_body(slurry.shape.disk{ d = 0.6e-3, center = { 1e-3, 1e-3 } })
