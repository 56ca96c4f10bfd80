-- A volume fraction random sequential addition cannot reach must fail with a
-- clear message at the calling line.
local p = slurry.random_placement{ dim = 3, box = {1e-3, 1e-3, 1e-3}, shape = "sphere", d = 2e-4,
                                   phi = 0.5, max_attempts = 500 }
