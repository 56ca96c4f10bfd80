-- Shape tables are checked strictly.
local s = slurry.shape.ellipse{ axes = { 1e-3, 0.5e-3 }, centre = { 1e-3, 1e-3 } }
