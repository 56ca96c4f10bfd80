-- An error inside an on_sample callback keeps the callback's own line.
local sim = slurry.scene{ dim = 2, box = {1e-3, 1e-3}, dx = 1e-4, fluid = { viscosity = 1.0 }, shear_rate = 10 }
sim:run{ t_end = 1e-5, sample_every = 1e-6, on_sample = function(s)
  error("deliberate failure at t = " .. s:time())
end }
