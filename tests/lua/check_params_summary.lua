-- Reads the summary.json of params.lua run with h=2.5e-4 n=7 label=abc flag=true.
local path = param("summary", "", "path to summary.json")
local f = assert(io.open(path, "r"), "cannot open " .. path)
local text = f:read("a")
f:close()
local function expect(pattern)
  if not text:find(pattern) then error("summary.json lacks " .. pattern .. ":\n" .. text) end
end
expect('"h": 0.00025')
expect('"n": 7')
expect('"label": "abc"')
expect('"flag": true')
expect('"h_seen": 0.00025')
expect('"n_seen": 7')
expect('"status": "ok"')
expect('"revision": "')
expect('"wall_time_s": ')
expect('"overridden": %["h", "n", "label", "flag"%]')
