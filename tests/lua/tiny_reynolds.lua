-- Issue 7 (extreme cases): the paper's Jeffery set-up (eta 3 Pa s, rate 30/s,
-- r = 1.44) scaled down 100x without density scaling, rho = 1000: particle
-- Reynolds number ~6e-7. The explicit viscous limit (~9e-11 s) would need
-- ~5e9 steps for one Jeffery period: run{} refuses before starting, naming
-- the viscous limit and the density that brings Re to ~0.1.
local L, h = 50e-6, 2.5e-6
local sim = slurry.scene{ dim = 2, box = { L, L }, dx = h, shear_rate = 30,
                          fluid = { viscosity = 3.0, density = 1000 } }
sim:add_body(slurry.shape.ellipse{ axes = { 13e-6, 9e-6 }, center = { L / 2, L / 2 }, axis = { 0, 1 } })
sim:run{ t_end = 0.447 }
