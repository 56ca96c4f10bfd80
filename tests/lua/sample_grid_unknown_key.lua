local sim = slurry.scene{ dim = 2, box = { 1e-3, 1e-3 }, dx = 1e-4, fluid = { viscosity = 0.002 }, shear_rate = 10 }
local g = sim:sample_grid{ n = { 4, 4 }, feilds = { "velocity" } }
