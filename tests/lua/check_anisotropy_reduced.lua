-- Checks studies/anisotropy.lua run reduced at aspect 1 over a short strain
-- (27 spheres at 22%, h = d/4, dx = 8.25 um to fit the cell, strain 0.6, window [0.3, 0.6]):
-- 1. The mean projected angle is 45 deg within 3 of its standard errors.
--    Spheres turn about z, which leaves an isotropic set of axes isotropic,
--    so 45 is exact for any spin rate; a broken axis tracking or angle
--    convention (axes collapsing onto a direction, p rotated about the wrong
--    axis) moves it. 3 sigma: the error is itself estimated from 27 bodies
--    (about 14% uncertain), and 3 sigma leaves a 0.3% false alarm for a
--    correct code (the run is deterministic: a failure is a change, not luck).
-- 1b. Paired with Jeffery from the same initial axes over the same window
--    (sim_minus_theory_paired, its error the standard error of the 27
--    per-body differences): within 3 of its errors. This cancels the
--    sampling of the initial axes that makes check 1 wide (+-5.8 deg), so
--    it sees a spin or axis-tracking error of a few percent. Measured
--    -0.03 +- 0.29 deg.
-- 2. The spheres spin at -rate/2: the body-averaged omega_z over the window
--    in [0.8, 1.2] of -rate/2. Measured 1.025 (docs/bodies.md: a single
--    sphere 1.022 over strain 0.3 .. 1.2, 0.82 .. 0.98 later); a sphere that
--    does not turn (0), or turns with the Morris operator's spurious torque
--    (about 2), fails.
-- 3. <p_z p_z> stays at its initial value: a rotation about z leaves p_z
--    unchanged, only interactions tilt the spin axis. Measured change 0.0017
--    over this window; bound 0.01.
-- 4. Placement reproducible from the seed: bodies.csv (the centres and axes
--    the study used) equals slurry.random_placement with the same cell,
--    lengths and seed; another seed gives other centres and axes; and the
--    first orientation sample is the mean projected angle of those axes (the
--    bodies start on the placement's axes).
local here = debug.getinfo(1, "S").source:match("^@(.*[/\\])") or ""
local summary = dofile(here .. "summary_reader.lua").open(param("summary", "", "path to summary.json"))
local number, block, text = summary.number, summary.block, summary.text
local dir = summary.path:gsub("summary%.json$", "")
assert(text:find('"status": "ok"', 1, true), "the run did not finish")
local function check(name, ok, msg)
  if not ok then error(name .. ": " .. msg) end
end

local phi_sim, err = number("phi_sim"), number("phi_sim_err")
check("mean angle", err > 0 and math.abs(phi_sim - 45) <= 3 * err,
      string.format("phi_sim = %.3f +- %.3f deg, more than 3 sigma from 45", phi_sim, err))
local paired, paired_err = number("sim_minus_theory_paired"), number("sim_minus_theory_err")
check("paired with Jeffery", paired_err > 0 and math.abs(paired) <= 3 * paired_err,
      string.format("sim - Jeffery (same axes) = %.3f +- %.3f deg, more than 3 sigma from 0", paired, paired_err))
local spin = number("spin_ratio")
check("spin", spin >= 0.8 and spin <= 1.2, string.format("spin_ratio = %.3f outside [0.8, 1.2]", spin))
local zz_sim, zz0 = number("zz", block("tensor_sim")), number("zz", block("tensor_initial"))
check("p_z p_z", math.abs(zz_sim - zz0) <= 0.01, string.format("<p_z p_z> %.4f against %.4f initially", zz_sim, zz0))

-- Placement --------------------------------------------------------------------
local function read_csv(name)
  local rows, header = {}, nil
  for line in io.lines(dir .. name) do
    local cells = {}
    for c in (line .. ","):gmatch("([^,]*),") do cells[#cells + 1] = c end
    if not header then
      header = cells
    else
      local r = {}
      for k, h in ipairs(header) do r[h] = tonumber(cells[k]) end
      rows[#rows + 1] = r
    end
  end
  return rows
end
local used = read_csv("bodies.csv")
local L = number("cell")
local a, b = text:match('"axes": %[%s*([-%d.eE+]+),%s*([-%d.eE+]+)')
a, b = tonumber(a), tonumber(b)
local seed = number("seed", block("parameters"))
local function place(s)
  return slurry.random_placement{ dim = 3, box = { L, L, L }, shape = "spheroid", axes = { a, b }, n = #used,
                                  orientation = "random", seed = s }
end
local same, other = place(seed), place(seed + 1)
check("placement", #same.bodies == #used, "body count differs")
local function close(x, y, scale) return math.abs(x - y) <= 1e-8 * scale end  -- CSV keeps 10 digits
local differs = 0
local mean0 = 0
for i, u in ipairs(used) do
  local p, q = same.bodies[i], other.bodies[i]
  check("placement", close(u.x, p.center.x, L) and close(u.y, p.center.y, L) and close(u.z, p.center.z, L)
        and close(u.px, p.axis.x, 1) and close(u.py, p.axis.y, 1) and close(u.pz, p.axis.z, 1),
        "body " .. i .. " is not where seed " .. seed .. " puts it")
  if not (close(u.x, q.center.x, L) and close(u.px, q.axis.x, 1)) then differs = differs + 1 end
  mean0 = mean0 + math.deg(math.atan(math.abs(u.px), math.abs(u.py))) / #used
end
check("placement", differs == #used, string.format("seed %d repeats %d of %d bodies", seed + 1, #used - differs, #used))
local first = read_csv("orientation.csv")[1]
check("initial axes", math.abs(first.mean_angle_deg - mean0) < 1e-6,
      string.format("first sample %.8f deg, placement axes %.8f deg", first.mean_angle_deg, mean0))
slurry.result{ phi_sim = phi_sim, phi_sim_err = err, sim_minus_theory_paired = paired, spin_ratio = spin }
