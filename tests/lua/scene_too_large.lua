-- 550^3 = 1.66e8 particles (below the 2e8 cap) at h = 3 dx, ~720 neighbours each: at least ~5 TB,
-- more than any machine this runs on. Refused before anything is allocated.
local s = slurry.scene{ dim = 3, box = { 550e-5, 550e-5, 550e-5 }, dx = 1e-5, h = 3e-5, fluid = { viscosity = 1, density = 1000 } }
