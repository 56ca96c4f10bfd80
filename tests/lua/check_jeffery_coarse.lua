-- Checks the summary.json of studies/jeffery.lua at its defaults (h = 0.2 mm,
-- r = 1.444, box 5 mm, Re 0.1, shifting 0.5). Tolerances from the committed
-- report (reports/jeffery.md): half-period error +3.82% at h = 0.2 mm and
-- +3.81% at 0.1 mm, fitted aspect 1.522 (+5.4% on the geometric 1.444),
-- max angle error 10.7 deg. Bounds ~1.5x those: a regression past them is a
-- physics change to investigate, not noise (the run is deterministic).
local here = debug.getinfo(1, "S").source:match("^@(.*[/\\])") or ""
local reader = dofile(here .. "summary_reader.lua")
local summary = reader.open(param("summary", "", "path to summary.json"))
local number = summary.number
local checks = {
  { "t180_error", math.abs(number("t180_error")), 0.06 },
  { "t90_error", math.abs(number("t90_error")), 0.10 },
  { "fitted_aspect / 1.444 - 1", math.abs(number("fitted_aspect") / (1.3 / 0.9) - 1), 0.08 },
  { "max_angle_error_deg", number("max_angle_error_deg"), 16 },
}
reader.check_bounds(checks)
