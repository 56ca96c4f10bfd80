-- Checks the summary.json of studies/jeffery.lua at a slurry's real density
-- (Re 0.0042, rho0 = 994 kg/m^3, h = 0.2 mm, 0.55 periods) with a low
-- stiffness K = rho0 c0^2 / (eta rate) = 42 (sound_speed = 1.95, imex with
-- implicit_acoustic_factor = 2, so dt = 4.6e-5 s as in the automatic-c0 run).
-- reports/jeffery.md, "The orbit against the artificial sound speed": this run
-- gave a max angle error of 1.79 deg and a fitted aspect of 1.465 (true
-- 1.444), against 11.1 deg and 1.574 at the automatic c0 (K = 1000) and
-- 3.3 .. 7.6 deg at K = 16 and 87. The bounds (2.5 deg, 0.04) sit between
-- this run and its neighbours, so a change that loses the low-K accuracy, or
-- a sound_speed that does not reach the scene, fails.
local here = debug.getinfo(1, "S").source:match("^@(.*[/\\])") or ""
local reader = dofile(here .. "summary_reader.lua")
local summary = reader.open(param("summary", "", "path to summary.json"))
local number = summary.number
local checks = {
  { "|sound_speed - 1.95|", math.abs(number("sound_speed") - 1.95), 1e-12 },
  { "|stiffness_K - rho0 c0^2 / (3 Pa s * 30 /s)|",
    math.abs(number("stiffness_K") - number("density") * number("sound_speed")^2 / 90), 1e-9 * number("stiffness_K") },
  { "|stiffness_K - 42|", math.abs(number("stiffness_K") - 42), 0.5 },
  { "max_angle_error_deg", number("max_angle_error_deg"), 2.5 },
  { "|fitted_aspect - 1.4444|", math.abs(number("fitted_aspect") - 1.3 / 0.9), 0.04 },
}
reader.check_bounds(checks)
slurry.result{ max_angle_error_deg = number("max_angle_error_deg"), fitted_aspect = number("fitted_aspect"),
               stiffness_K = number("stiffness_K") }
