-- Shared by the CHECK_SUMMARY scripts (tests/lua/CMakeLists.txt): reads a
-- study's summary.json and checks bounds. A check script loads it from its own
-- folder:
--   local here = debug.getinfo(1, "S").source:match("^@(.*[/\\])") or ""
--   local summary = dofile(here .. "summary_reader.lua").open(param("summary", "", "path to summary.json"))
local M = {}

-- summary.number(key[, text]): the first number written as "key": value (in
-- `text`, a block of the summary, when given); an error naming the key if absent.
-- summary.block(key): the {...} written after "key".
function M.open(path)
  local f = assert(io.open(path, "r"), "cannot open " .. path)
  local s = { path = path, text = f:read("a") }
  f:close()
  function s.number(key, where)
    local v = (where or s.text):match('"' .. key .. '": ([-%d.eE+]+)')
    if not v then error("summary.json has no " .. key, 2) end
    return tonumber(v)
  end
  function s.block(key)
    local b = s.text:match('"' .. key .. '": (%b{})')
    if not b then error("summary.json has no " .. key, 2) end
    return b
  end
  return s
end

-- checks: a list of { name, value, bound }; an error for the first value not <= its bound
-- (NaN fails).
function M.check_bounds(checks)
  for _, c in ipairs(checks) do
    if not (c[2] <= c[3]) then error(string.format("%s = %.4g exceeds %.4g", c[1], c[2], c[3]), 2) end
  end
end

return M
