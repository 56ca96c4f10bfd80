-- Bounds on parameters: min/max inclusive, above exclusive (a zero rate would divide by zero later on).
local rate = param("rate", 30.0, "shear rate [1/s]", { above = 0 })
local phi = param("phi", 0.1, "volume fraction", { min = 0, max = 0.3 })
slurry.result{ rate_seen = rate, phi_seen = phi }
