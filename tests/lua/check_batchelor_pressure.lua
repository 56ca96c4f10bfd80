-- Checks the summary.json of studies/batchelor.lua with pressure_gradient =
-- renormalised: 9 spheres at phi 0.075, 4 particles across, the 1.28 mm cell,
-- averaged over strain 2-3. In Stokes flow the fluid's pressure is isotropic
-- and carries no shear stress. The symmetric (paper's) pressure gradient gives
-- it +0.029 of eta_s rate here, rising to +0.06 by strain 6, as the fluid around
-- the spheres disorders (reports/batchelor.md); the renormalised one measured
-- +0.0002. Bound 0.005: a sixth of the symmetric form's value here.
local here = debug.getinfo(1, "S").source:match("^@(.*[/\\])") or ""
local reader = dofile(here .. "summary_reader.lua")
local summary = reader.open(param("summary", "", "path to summary.json"))
local number = summary.number
assert(number("bodies") == 9, "expected 9 spheres")
assert(summary.block("parameters"):match('"pressure_gradient": "renormalised"'),
       "expected pressure_gradient = renormalised (given, or the study's default)")
local p = number("fluid_pressure_part")
if not (math.abs(p) < 0.005) then
  error(string.format("fluid_pressure_part = %.5f: |.| >= 0.005 of eta_s rate", p))
end
local eta_rel, stresslet = number("eta_rel"), number("eta_rel_stresslet")
if not (eta_rel > 1.05 and eta_rel < 1.3) then error(string.format("eta_rel = %.4f outside (1.05, 1.3)", eta_rel)) end
