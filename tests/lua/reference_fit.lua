-- Fits from Lua: a known shear rate is recovered from a noisy synthetic
-- series, the aspect ratio at a fixed rate, the period from the crossings.
local R = slurry.reference
local r, g, sigma = 1.44, 29.51, 0.5

-- Box-Muller on Lua's seeded generator (xoshiro256**): deterministic.
math.randomseed(42)
local function gauss() return math.sqrt(-2 * math.log(1 - math.random())) * math.cos(2 * math.pi * math.random()) end

local T = R.jeffery_period(r, g)
local t, clean, noisy = {}, {}, {}
for k = 0, 399 do
  t[#t + 1] = 1.25 * T * k / 399
  clean[#clean + 1] = R.jeffery_angle(t[#t], r, g)
  noisy[#noisy + 1] = clean[#clean] + sigma * gauss()
end

local f = R.fit_shear_rate(t, noisy, r)
-- 4 formal standard errors; the error estimate itself is checked against the
-- scatter of 60 fits in test_reference.cpp.
if not (math.abs(f.rate - g) < 4 * f.rate_err) then
  error(string.format("fitted rate %.5f +- %.5f, true %.5f", f.rate, f.rate_err, g))
end
assert(f.rate_err > 0 and f.rate_err < 0.01, "rate_err " .. f.rate_err)
-- rms residual estimates sigma: 1/sqrt(2n) = 3.5% sampling error; 15%.
assert(math.abs(f.rms_residual_deg / sigma - 1) < 0.15, "rms " .. f.rms_residual_deg)

local exact = R.fit_shear_rate(t, clean, r)
assert(math.abs(exact.rate / g - 1) < 1e-10, "noise-free rate " .. exact.rate)
local a = R.fit_aspect(t, clean, g)
assert(math.abs(a.aspect / r - 1) < 1e-10, "noise-free aspect " .. a.aspect)
local an = R.fit_aspect(t, noisy, g)
assert(math.abs(an.aspect - r) < 4 * an.aspect_err, "noisy aspect " .. an.aspect .. " +- " .. an.aspect_err)

-- Both at once: the exact series gives both back; the noisy one within 4 formal errors of each.
local o = R.fit_orbit(t, clean)
assert(math.abs(o.rate / g - 1) < 1e-9 and math.abs(o.aspect / r - 1) < 1e-9,
       "noise-free orbit fit " .. o.rate .. ", " .. o.aspect)
local on = R.fit_orbit(t, noisy)
assert(math.abs(on.rate - g) < 4 * on.rate_err and math.abs(on.aspect - r) < 4 * on.aspect_err,
       string.format("noisy orbit fit rate %.5f +- %.5f, aspect %.5f +- %.5f", on.rate, on.rate_err, on.aspect, on.aspect_err))
assert(on.correlation > 0.5 and on.correlation < 1 and on.n == #t, "correlation " .. on.correlation)

local p = R.fit_period(t, clean)
-- Linear interpolation between samples T/320 apart: ~1e-6 relative.
assert(p.from == "t360" and math.abs(p.period / T - 1) < 1e-5, "period " .. tostring(p.period))
assert(p.t0 == 0 and math.abs(p.t90 / (T / 4) - 1) < 1e-4)
local half = {}
for k = 1, 200 do half[k] = clean[k] end
local th = {}
for k = 1, 200 do th[k] = t[k] end
local q = R.fit_period(th, half)  -- 0.625 T: reaches 180 but not 270
assert(q.from == "t180" and q.t270 == nil and math.abs(q.period / T - 1) < 1e-4)

slurry.result{rate = f.rate, rate_err = f.rate_err, rms_residual_deg = f.rms_residual_deg,
              fitted_aspect = an.aspect, period = p.period}
