-- Table 3 of the paper, theory column: the time- and ensemble-averaged
-- projected angle atan(|p_x|/|p_y|) of spheroids with random initial axes
-- (uniform on the sphere) following Jeffery's equation, for r = 1, 1.25, 1.5.
--
-- Writes the data (CSV) and the report generated from it:
--   slurry run studies/table3_theory.lua            (defaults: the committed report)
-- The report is never edited by hand; rerun this script instead.

-- Parameters ---------------------------------------------------------------
local n        = param("n", 2000, "orientations per aspect ratio", { min = 2 })
local strain   = param("strain", 500.0, "total strain gdot t of every orbit", { min = 1 })
local w_start  = param("window_start", 0.0, "start of the averaging window in strain (it ends at strain)", { min = 0 })
local seed     = param("seed", 1, "GSL seed of the random initial axes", { min = 0 })
local per_unit = param("samples_per_strain", 10, "outputs per unit strain (trapezoidal time average)", { min = 1 })
local rtol     = param("rtol", 1e-7, "CVODE relative tolerance")
local atol     = param("atol", 1e-9, "CVODE absolute tolerance")
local sens     = param("sensitivity", true, "also run with n/2, strain/2 and a short strain of 50")
local report   = param("report", "reports/table3.md", "Markdown report (path relative to the working directory)")
local data     = param("data", "reports/data/table3_theory.csv", "CSV the report is generated from")

local R = slurry.reference
local paper = {  -- the paper's Table 3
  [1.0] = { theory = 45.00, sim = 45.69 },
  [1.25] = { theory = 49.10, sim = 50.08 },
  [1.5] = { theory = 52.24, sim = 54.41 },
}
local aspects = { 1.0, 1.25, 1.5 }

-- Ensembles ------------------------------------------------------------------
local variants = { { name = "main", n = n, strain = strain, seed = seed } }
if sens then
  -- half_n draws an independent ensemble (seed + 1), not a subset of the main one.
  variants[#variants + 1] = { name = "half_n", n = math.max(2, n // 2), strain = strain, seed = seed + 1 }
  variants[#variants + 1] = { name = "half_strain", n = n, strain = strain / 2, seed = seed }
  variants[#variants + 1] = { name = "strain_50", n = n, strain = 50.0, seed = seed }
end

local columns = { "aspect", "variant", "n", "strain", "window_start", "window_end", "seed", "samples",
                  "rtol", "atol", "mean_deg", "stderr_deg", "std_deg", "long_time_deg",
                  "paper_theory_deg", "paper_sim_deg", "steps" }
local rows = {}
local clock0, time0 = os.clock(), os.time()
for _, r in ipairs(aspects) do
  for _, v in ipairs(variants) do
    local ws = math.min(w_start, 0.5 * v.strain)  -- a variant shorter than the window keeps its second half
    local e = R.jeffery_ensemble{ aspect = r, n = v.n, strain = v.strain, seed = v.seed, rtol = rtol, atol = atol,
                                  samples = math.ceil(per_unit * v.strain), window = { ws, v.strain } }
    rows[#rows + 1] = { aspect = r, variant = v.name, n = e.n, strain = e.strain, window_start = e.window[1],
                        window_end = e.window[2], seed = e.seed, samples = e.samples, rtol = e.rtol, atol = e.atol,
                        mean_deg = e.mean_angle_deg, stderr_deg = e.stderr_deg, std_deg = e.std_deg,
                        long_time_deg = e.long_time_deg, paper_theory_deg = paper[r].theory,
                        paper_sim_deg = paper[r].sim, steps = e.steps }
    slurry.log(string.format("r = %.2f %-11s n = %d strain = %g: %.4f +- %.4f deg", r, v.name, e.n, e.strain,
                             e.mean_angle_deg, e.stderr_deg))
  end
end
local cpu_s, wall_s = os.clock() - clock0, os.difftime(os.time(), time0)

-- Data: CSV (into the output folder and at `data`) -------------------------------
local function fmt(v)
  if type(v) == "number" then
    if math.type(v) == "integer" then return tostring(v) end
    return string.format("%.10g", v)
  end
  return tostring(v)
end
local function csv_text()
  local lines = { table.concat(columns, ",") }
  for _, row in ipairs(rows) do
    local cells = {}
    for k, c in ipairs(columns) do cells[k] = fmt(row[c]) end
    lines[#lines + 1] = table.concat(cells, ",")
  end
  return table.concat(lines, "\n") .. "\n"
end
local function write_file(path, text)
  local dir = path:match("^(.*)/[^/]*$")
  if dir and dir ~= "" then os.execute("mkdir -p '" .. dir:gsub("'", "'\\''") .. "'") end
  local f, err = io.open(path, "w")
  if not f then error("cannot write " .. path .. ": " .. tostring(err)) end
  f:write(text)
  f:close()
end
local text = csv_text()
write_file(data, text)
write_file(slurry.output_path("table3_theory.csv"), text)

-- Report: generated from the CSV file just written -------------------------------
local function read_csv(path)
  local f = assert(io.open(path, "r"), "cannot read " .. path)
  local header, out = nil, {}
  for line in f:lines() do
    local cells = {}
    for cell in (line .. ","):gmatch("([^,]*),") do cells[#cells + 1] = cell end
    if not header then
      header = cells
    else
      local row = {}
      for k, name in ipairs(header) do row[name] = tonumber(cells[k]) or cells[k] end
      out[#out + 1] = row
    end
  end
  f:close()
  return out
end
local table_rows = read_csv(data)
local by = {}
for _, row in ipairs(table_rows) do
  by[row.aspect] = by[row.aspect] or {}
  by[row.aspect][row.variant] = row
end

local md = {}
local function add(s) md[#md + 1] = s end
local main1 = by[aspects[1]].main
add("# Table 3, theory column: mean projected angle of Jeffery orbits")
add("")
add("Generated by `studies/table3_theory.lua` from `" .. data .. "` (do not edit by hand; rerun " ..
    "`slurry run studies/table3_theory.lua` with the parameters listed in the CSV).")
add("")
add(string.format("Ensemble: %d axes uniform on the sphere (GSL mt19937, seed %d) per aspect ratio, each " ..
                  "integrated with %s (rtol %g, atol %g) over strain %g; projected angle atan(|p_x|/|p_y|) " ..
                  "averaged over strain [%g, %g] (trapezoidal rule, %d outputs), then over the ensemble. " ..
                  "The error is the standard error of the %d per-particle time averages.",
                  main1.n, main1.seed, R.method, main1.rtol, main1.atol, main1.strain, main1.window_start,
                  main1.window_end, main1.samples + 1, main1.n))
add("")
add("| r_e | theory (ours) | ensemble | long-time limit (closed form) | paper theory | ours − paper | paper simulation | our simulation |")
add("| --- | --- | --- | --- | --- | --- | --- | --- |")
for _, r in ipairs(aspects) do
  local m = by[r].main
  add(string.format("| %.2f | %.3f ± %.3f° | n = %d, strain %g | %.3f° | %.2f° | %+.3f° | %.2f° | pending: studies/anisotropy.lua |",
                    r, m.mean_deg, m.stderr_deg, m.n, m.strain, m.long_time_deg, m.paper_theory_deg,
                    m.mean_deg - m.paper_theory_deg, m.paper_sim_deg))
end
add("")
add("Long-time limit: every orbit's azimuth obeys dphi/dt = gdot/2 (1 + lambda cos 2phi) whatever its orbit " ..
    "constant, so the infinite-strain average is (2/pi) int_0^{pi/2} atan(r tan s) ds for any ensemble " ..
    "(`jeffery_mean_projected_angle`, closed form with the dilogarithm).")
if sens then
  add("")
  add("## Sensitivity")
  add("")
  add("The per-particle averages over [0, S] differ from the long-time value by O(1/S) (a partial half period), " ..
      "and for an ensemble that starts isotropic this does not average out: the bias is systematic, oscillates " ..
      "in sign with S and is not covered by the standard error. half_n is an independent ensemble (seed + 1) " ..
      "of half the size (sampling error); half_strain and strain_50 show the window bias. The paper's theory " ..
      "values lie within the spread a window of strain ~50-100 gives (docs/reference.md: strain 70 gives " ..
      "49.10 and 52.23); the paper does not state its window.")
  add("")
  add("| r_e | variant | n | strain | mean | − main | − long-time limit |")
  add("| --- | --- | --- | --- | --- | --- | --- |")
  for _, r in ipairs(aspects) do
    local m = by[r].main
    for _, v in ipairs(variants) do
      local row = by[r][v.name]
      add(string.format("| %.2f | %s | %d | %g | %.4f ± %.4f° | %+.4f° | %+.4f° |", r, v.name, row.n, row.strain,
                        row.mean_deg, row.stderr_deg, row.mean_deg - m.mean_deg, row.mean_deg - row.long_time_deg))
    end
  end
end
add("")
add(string.format("Run: slurry %s (git %s), %d ensembles, CPU time %.1f s (all threads), wall time ~%d s.",
                  slurry.version, slurry.revision, #rows, cpu_s, wall_s))
write_file(report, table.concat(md, "\n") .. "\n")

-- Summary ------------------------------------------------------------------------
local results = { report = report, data = data, cpu_s = cpu_s, wall_s = wall_s }
for _, r in ipairs(aspects) do
  local key = string.format("r%03d", math.floor(r * 100 + 0.5))
  results["theory_" .. key] = by[r].main.mean_deg
  results["stderr_" .. key] = by[r].main.stderr_deg
  results["long_time_" .. key] = by[r].main.long_time_deg
end
slurry.result(results)
