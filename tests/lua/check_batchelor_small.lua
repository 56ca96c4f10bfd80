-- Checks the summary.json of studies/batchelor.lua in a small cell: 3 spheres,
-- 4 particles across (h = 0.08 mm), cell 0.96 mm (phi = 0.058), strain 0.6,
-- the study's defaults (renormalised pressure gradient, contact repulsion,
-- placement gap d/8). Measured: eta_rel 1.0906, i.e. (eta_rel - 1) /
-- phi_effective = 1.55 (1.57 with the symmetric form and a gap of dx). The
-- committed report (reports/batchelor.md) puts the dilute coefficient at 4
-- across at 1.65 (it converges at first order in dx to ~2.5), the intrinsic
-- viscosity of its four same-spheres placements at 4 across at 1.53-1.79
-- (section 'Result'), and Batchelor's pair term adds at most 6.2 phi = 0.36
-- at this fraction; [1.3, 2.1] is that band with 0.3 of room for the short
-- average. A lost constraint term gives
-- ~0.3, a sign error below 0.
local here = debug.getinfo(1, "S").source:match("^@(.*[/\\])") or ""
local reader = dofile(here .. "summary_reader.lua")
local summary = reader.open(param("summary", "", "path to summary.json"))
local number = summary.number
local eta_rel, phi_eff, phi_nom = number("eta_rel"), number("phi_effective"), number("phi_nominal")
assert(number("bodies") == 3, "expected 3 spheres")
assert(math.abs(phi_nom - 3 * math.pi / 6 * 0.32e-3^3 / 0.96e-3^3) < 1e-12, "phi_nominal")
local coefficient = (eta_rel - 1) / phi_eff
if not (coefficient >= 1.3 and coefficient <= 2.1) then
  error(string.format("(eta_rel - 1) / phi_effective = %.4f outside [1.3, 2.1] (eta_rel %.5f)", coefficient, eta_rel))
end
local err = number("eta_rel_err")
if not (err > 0 and err < 0.01) then error(string.format("eta_rel_err = %.3g not in (0, 0.01)", err)) end
for _, k in ipairs({ "N1", "N2", "N1_err", "N2_err", "eta_batchelor", "eta_einstein" }) do
  local v = number(k)
  if v ~= v or v == math.huge or v == -math.huge then error(k .. " is not finite") end
end
