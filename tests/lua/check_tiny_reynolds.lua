-- Checks the summary.json of studies/tiny_reynolds.lua periods=0.05 (Re_p
-- 4e-7 at rho0 = 1000, integrator "imex"): it runs, at a step ~7e5x the
-- explicit viscous limit, with the density bounded. Measured: 380 steps,
-- density 0.987 .. 1.006, max angle error 5.3 deg against Jeffery (a body 3.6
-- particles across its minor axis: the error is the shape's; factor 100
-- instead of 1000 changed the angle at 0.1 period by 0.004 deg). Bounds ~1.5x.
-- Operator applications per step (a count, not a timing): 69.9 with the
-- guesses of session 9, 200 with the one before, whose residual was ~4e4 m/s
-- here (docs/integrators.md); bound 100.
local here = debug.getinfo(1, "S").source:match("^@(.*[/\\])") or ""
local reader = dofile(here .. "summary_reader.lua")
local summary = reader.open(param("summary", "", "path to summary.json"))
local number = summary.number
local checks = {
  { "1e5 / dt_over_viscous", 1e5 / number("dt_over_viscous"), 1 },
  { "steps", number("steps"), 600 },
  { "1 - rho_min", 1 - number("rho_min"), 0.02 },
  { "rho_max - 1", number("rho_max") - 1, 0.01 },
  { "max_angle_error_deg", number("max_angle_error_deg"), 8 },
  { "operator_applications_per_step", number("operator_applications_per_step"), 100 },
}
reader.check_bounds(checks)
