-- A scene with bodies refuses the Morris viscosity (not stress-free for a rigid rotation).
local sim = slurry.scene{ dim = 2, box = { 2e-3, 2e-3 }, dx = 1e-4, viscosity_model = "morris",
                          fluid = { viscosity = 1, density = 1000 }, shear_rate = 10 }
local b = sim:add_body(slurry.shape.disk{ d = 0.5e-3, center = { 1e-3, 1e-3 } })
