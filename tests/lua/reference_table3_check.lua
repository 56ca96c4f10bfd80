-- Checks the summary.json of studies/table3_theory.lua run small (n=100 strain=40):
-- it finished, recorded its parameters and the three theory values.
local path = param("summary", "", "path to summary.json")
local f = assert(io.open(path, "r"), "cannot open " .. path)
local text = f:read("a")
f:close()
local function expect(pattern)
  if not text:find(pattern) then error("summary.json lacks " .. pattern .. ":\n" .. text) end
end
expect('"status": "ok"')
expect('"n": 100')
expect('"strain": 40')
expect('"rtol": 1e%-07')
for _, key in ipairs{"r100", "r125", "r150"} do expect('"theory_' .. key .. '": ') end
-- The report was generated next to the summary.
local report = path:gsub("summary%.json$", "table3.md")
local r = assert(io.open(report, "r"), "no report at " .. report)
local md = r:read("a")
r:close()
assert(md:find("pending: studies/anisotropy.lua", 1, true), "report lacks the simulation placeholder")
assert(md:find("| 1.25 |", 1, true) and md:find("49.10", 1, true), "report lacks the r = 1.25 row")
