-- Jeffery ensembles from Lua: spheres average 45 deg within the standard
-- error, the initial orientation tensor is isotropic, explicit initial axes
-- reproduce a seeded run, options are recorded.
local R = slurry.reference

local e = R.jeffery_ensemble{aspect = 1.0, n = 600, strain = 60, seed = 5, series = true}
-- Independent per-particle averages: 3 sigma (p = 0.997, fixed seed).
if not (math.abs(e.mean_angle_deg - 45) < 3 * e.stderr_deg) then
  error(string.format("sphere ensemble: %.4f +- %.4f deg", e.mean_angle_deg, e.stderr_deg))
end
-- Isotropic initial tensor: sampling sigma sqrt(4/45/n) (diagonal) and sqrt(1/15/n); 4 sigma.
local sd, so = math.sqrt(4 / 45 / e.n), math.sqrt(1 / 15 / e.n)
for _, c in ipairs{"xx", "yy", "zz"} do
  assert(math.abs(e.tensor_initial[c] - 1 / 3) < 4 * sd, c .. " = " .. e.tensor_initial[c])
end
for _, c in ipairs{"xy", "xz", "yz"} do assert(math.abs(e.tensor_initial[c]) < 4 * so, c) end
assert(e.n == 600 and e.strain == 60 and e.seed == 5 and e.p0 == "random")
assert(e.rtol == 1e-7 and e.atol == 1e-9 and e.method == R.method, "tolerances recorded")
assert(e.window[1] == 0 and e.window[2] == 60, "default window: the whole run")
assert(#e.series == e.samples + 1 and e.series[1].strain == 0 and e.series[#e.series].strain == 60)
assert(math.abs(e.series[1].angle_deg - e.initial_angle_deg) < 1e-12)

-- The same axes given explicitly: the same result, bit for bit.
local axes = R.random_orientations{n = 50, seed = 9}
local a = R.jeffery_ensemble{aspect = 1.5, n = 50, seed = 9, strain = 20}
local b = R.jeffery_ensemble{aspect = 1.5, p0 = axes, strain = 20}
assert(a.mean_angle_deg == b.mean_angle_deg and b.p0 == "explicit", "explicit p0 reproduces the seeded run")

-- A window of whole half periods gives the long-time value (see test_reference.cpp: 1e-3 deg).
local half = math.pi * (1.5 + 1 / 1.5)
local w = R.jeffery_ensemble{aspect = 1.5, n = 20, strain = 8 * half, window = {2 * half, 8 * half},
                             samples = 20 * math.ceil(8 * half)}
assert(math.abs(w.mean_angle_deg - R.jeffery_mean_projected_angle(1.5)) < 1e-3,
       "whole half periods: " .. w.mean_angle_deg)
assert(w.window[1] == 2 * half)

slurry.result{sphere_mean_deg = e.mean_angle_deg, sphere_stderr_deg = e.stderr_deg,
              window_mean_15 = w.mean_angle_deg}
