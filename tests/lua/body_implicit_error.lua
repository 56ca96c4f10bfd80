-- An error inside an implicit shape's function keeps its own location.
local sim = slurry.scene{ dim = 2, box = { 2e-3, 2e-3 }, dx = 1e-4, fluid = { viscosity = 1, density = 1000 }, shear_rate = 10 }
local shape = slurry.shape.implicit{ bounds = { { 0.5e-3, 0.5e-3 }, { 1.5e-3, 1.5e-3 } },
  inside = function(x, y) error("deliberate failure in inside") end }
sim:add_body(shape)
