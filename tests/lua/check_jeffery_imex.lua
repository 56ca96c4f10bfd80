-- Checks the summary.json of studies/jeffery.lua at a slurry's real density
-- (Re 0.0042, rho0 = 994 kg/m^3, h = 0.2 mm) with integrator = "imex",
-- implicit_acoustic_factor = 30, over 0.55 periods, against the explicit
-- step's committed run of the same scene (reports/jeffery.md, integrators
-- section): explicit t90 error +2.74% (the same at dt_safety 0.8 and 0.9);
-- imex here +2.65%. The half-period error is not a sharp measure at this
-- resolution: two explicit runs at dt_safety 0.9 and 0.8 gave +3.01% and
-- +1.90%, imex +2.56% (factor 30) .. +4.06% (factor 1), so only a coarse bound.
local here = debug.getinfo(1, "S").source:match("^@(.*[/\\])") or ""
local reader = dofile(here .. "summary_reader.lua")
local summary = reader.open(param("summary", "", "path to summary.json"))
local number = summary.number
local checks = {
  { "|t90_error - explicit 0.0274|", math.abs(number("t90_error") - 0.0274), 0.003 },
  { "|t180_error|", math.abs(number("t180_error")), 0.06 },
  { "steps", number("steps"), 2500 },
}
reader.check_bounds(checks)
