-- Bodies sharing particles at set-up are an error.
local sim = slurry.scene{ dim = 2, box = { 2e-3, 2e-3 }, dx = 1e-4, fluid = { viscosity = 1, density = 1000 }, shear_rate = 10 }
sim:add_body(slurry.shape.disk{ d = 0.6e-3, center = { 1e-3, 1e-3 } })
sim:add_body(slurry.shape.ellipse{ axes = { 0.8e-3, 0.4e-3 }, center = { 1.4e-3, 1e-3 } })
