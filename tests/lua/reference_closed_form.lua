-- slurry.reference closed forms from Lua: Jeffery's period and angle (number
-- and list forms, start angle), the long-time mean projected angle, the
-- viscosity laws. Exact relations: tolerances are round-off (see each).
local R = slurry.reference

local function near(a, b, tol, what)
  if not (math.abs(a - b) <= tol) then
    error(string.format("%s: %.15g vs %.15g (tolerance %g)", what, a, b, tol), 2)
  end
end

local r, g = 1.44, 30.0
local T = R.jeffery_period(r, g)
near(T, 2 * math.pi * (r + 1 / r) / g, 1e-15, "period")

-- Quarter periods: exactly 90 deg steps (tan(phi) = r tan(psi) keeps quadrants), round-off 1e-10.
for k = 0, 8 do near(R.jeffery_angle(k * T / 4, r, g), 90 * k, 1e-10, "phi(kT/4)") end
-- The paper's eq. (3) inside the first quarter turn.
near(R.jeffery_angle(0.02, r, g), math.deg(math.atan(r * math.tan(g * 0.02 / (r + 1 / r)))), 1e-12, "eq. 3")

-- A list of times gives a list; a start angle other than 0 is honoured.
local ts = {0, T / 8, T / 2, 3 * T}
local phis = R.jeffery_angle(ts, r, g, 25.0)
assert(#phis == 4, "list in, list out")
near(phis[1], 25.0, 1e-10, "phi(0) = phi0")
near(phis[3], 205.0, 1e-9, "half a period later: +180")
near(phis[4], 25.0 + 1080.0, 1e-9, "unwrapped after 3 periods")
for k = 1, 3 do assert(phis[k + 1] > phis[k], "increasing") end
near(R.jeffery_angle(T / 8, r, g, 25.0), phis[2], 0, "scalar and list forms agree")

-- Long-time mean projected angle (closed form with the dilogarithm):
-- r = 1 exactly 45; r and 1/r mirror about 45.
near(R.jeffery_mean_projected_angle(1.0), 45.0, 1e-12, "sphere")
near(R.jeffery_mean_projected_angle(1.25) + R.jeffery_mean_projected_angle(0.8), 90.0, 1e-10, "mirror")
local m125, m15 = R.jeffery_mean_projected_angle(1.25), R.jeffery_mean_projected_angle(1.5)
-- Paper's Table 3 theory column: 49.10 and 52.24; the infinite-strain values
-- differ by 0.04 and 0.09 deg (a finite window; see docs/reference.md).
near(m125, 49.10, 0.3, "r = 1.25 vs paper")
near(m15, 52.24, 0.3, "r = 1.5 vs paper")

near(R.bretherton(2.0), 0.6, 1e-15, "bretherton")
near(R.projected_angle({-1, 1, 5}), 45.0, 1e-13, "projected angle")
near(R.orbit_constant({0, 1, 1}, 1.5), 1.0, 1e-14, "orbit constant")

near(R.batchelor(0.06), 1 + 2.5 * 0.06 + 6.2 * 0.06 ^ 2, 1e-15, "Batchelor")
near(R.einstein(0.06), 1.15, 1e-15, "Einstein")
near(R.einstein_2d(0.06), 1.12, 1e-15, "2D disks")

slurry.result{period = T, mean_projected_125 = m125, mean_projected_15 = m15, method = R.method}
