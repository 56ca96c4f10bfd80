-- CVODE Jeffery orbits from Lua: an in-plane orbit against the closed form
-- over 10 periods, and the orbit constant along a 3D orbit, at the recorded
-- tolerances.
local R = slurry.reference
local r, g = 1.44, 30.0

local o = R.jeffery_orbit{aspect = r, shear_rate = g, p0 = {0, 1, 0},
                          t_end = 10 * R.jeffery_period(r, g), samples = 2000}
assert(#o == 2001, "samples + 1 records")
assert(o.rtol == 1e-12 and o.atol == 1e-14, "default tolerances recorded")
assert(type(o.method) == "string" and o.steps > 0)
local max_err = 0
for _, s in ipairs(o) do
  max_err = math.max(max_err, math.abs(s.phi - R.jeffery_angle(s.t, r, g)))
  assert(s.p.z == 0 and s.p[3] == 0, "an in-plane axis stays in the plane")
  local n = math.sqrt(s.p.x ^ 2 + s.p.y ^ 2 + s.p.z ^ 2)
  assert(math.abs(n - 1) < 4e-16, "reported axes are unit vectors")
end
-- Measured 8e-9 deg; the requirement is far below 1e-6: 1e-7 (see test_reference.cpp).
if not (max_err < 1e-7) then error("in-plane orbit deviates from the closed form by " .. max_err .. " deg") end

local o3 = R.jeffery_orbit{aspect = 1.5, p0 = {0.3, 0.5, 0.8}, t_end = 10 * R.jeffery_period(1.5, 1),
                           samples = 1000, rtol = 1e-11, atol = 1e-13}
assert(o3.rtol == 1e-11 and o3.atol == 1e-13, "given tolerances recorded")
local C0, max_c = o3[1].C, 0
for _, s in ipairs(o3) do max_c = math.max(max_c, math.abs(s.C / C0 - 1)) end
-- Measured 2e-10 at rtol 1e-11 (2e-11 at 1e-12): 1e-8 leaves a factor 50.
if not (max_c < 1e-8) then error("orbit constant drifts by " .. max_c) end
assert(o3.max_norm_drift < 1e-9, "norm drift " .. o3.max_norm_drift)

slurry.result{in_plane_max_err_deg = max_err, orbit_constant_max_rel = max_c,
              rtol = o.rtol, atol = o.atol, steps = o.steps, norm_drift = o3.max_norm_drift}
