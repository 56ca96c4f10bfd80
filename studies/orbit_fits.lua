-- Rate or shape? The joint fit of shear rate and aspect ratio
-- (slurry.reference.fit_orbit) over every committed Jeffery run: does a body
-- turn uniformly too slowly (the fitted rate is off, the aspect right), or
-- like a rounder or longer body (the aspect is off)? The one-parameter fits
-- that studies/jeffery.lua wrote into each summary cannot tell: fit_aspect at
-- the nominal rate puts a uniform slow-down into r as well.
--
-- Reads <data>/**/orientation_<tag>.csv (t, phi_sim, phi_ref) with the
-- summary_<tag>.json beside it (the nominal rate and a/b), writes one row per
-- run to <data>/orbit_fits.csv; scripts/make_reports.py jeffery reads it.
--   slurry run studies/orbit_fits.lua                  (the committed data)
local data = param("data", "reports/data/jeffery", "folder of the Jeffery runs (searched recursively)")
local out  = param("out", "", "CSV written (default: <data>/orbit_fits.csv)")
if out == "" then out = data .. "/orbit_fits.csv" end
local R = slurry.reference

local function read_all(path)
  local f = io.open(path, "r")
  if not f then return nil end
  local s = f:read("a")
  f:close()
  return s
end

-- The committed runs, in a fixed order (find's is the file system's).
local list = io.popen("find '" .. data .. "' -name 'orientation_*.csv' | LC_ALL=C sort")
local files = {}
for line in list:lines() do files[#files + 1] = line end
list:close()
if #files == 0 then error("orbit_fits: no orientation_*.csv under data = " .. data) end

local rows = {}
for _, path in ipairs(files) do
  local summary = read_all(path:gsub("orientation_([^/]*)%.csv$", "summary_%1.json"))
  local params = summary and summary:match('"parameters": (%b{})')
  local rate = params and tonumber(params:match('"rate": ([-%d.eE+]+)'))
  local a = params and tonumber(params:match('"a": ([-%d.eE+]+)'))
  local b = params and tonumber(params:match('"b": ([-%d.eE+]+)'))
  local ts, phis = {}, {}
  local f = assert(io.open(path, "r"))
  local header = f:read("l")
  if header ~= "t,phi_sim,phi_ref" then error("orbit_fits: " .. path .. " has header '" .. tostring(header) ..
                                              "', expected t,phi_sim,phi_ref") end
  for line in f:lines() do
    local t, phi = line:match("^([^,]+),([^,]+)")
    ts[#ts + 1], phis[#phis + 1] = tonumber(t), tonumber(phi)
  end
  f:close()
  if not (rate and a and b) then
    slurry.log("orbit_fits: " .. path .. ": no summary with rate, a and b beside it; skipped")
  elseif #ts < 4 then
    slurry.log("orbit_fits: " .. path .. ": fewer than 4 samples; skipped")
  else
    local ok, fo = pcall(R.fit_orbit, ts, phis)
    local ok2, fa = pcall(R.fit_aspect, ts, phis, rate)
    if not ok then
      slurry.log("orbit_fits: " .. path .. ": " .. tostring(fo))
    else
      rows[#rows + 1] = { path:sub(#data + 2), rate, a / b, #ts, phis[#phis], fo.rate, fo.rate_err, fo.aspect,
                          fo.aspect_err, fo.correlation, fo.rms_residual_deg, ok2 and fa.aspect or 0 / 0 }
    end
  end
end

local csv = assert(io.open(out, "w"))
csv:write("run,nominal_rate,aspect,samples,final_angle_deg,orbit_rate,orbit_rate_err,orbit_aspect,orbit_aspect_err,",
          "correlation,rms_residual_deg,aspect_at_nominal_rate\n")
for _, r in ipairs(rows) do
  csv:write(string.format("%s,%.10g,%.10g,%d,%.6g,%.10g,%.4g,%.10g,%.4g,%.6f,%.6g,%.10g\n", table.unpack(r)))
end
csv:close()
slurry.log(string.format("orbit_fits: %d runs fitted, %s", #rows, out))
slurry.result{ runs = #rows, out = out }
