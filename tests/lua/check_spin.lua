-- Checks the summary.json of studies/spin.lua at its defaults (disk 10
-- across, cell 4 d, Re_p = 1, A = 0.5, exact lattice) to strain 1.2: the
-- early spin (strain 0.3 .. 1.2) measured 0.9715 of -rate/2 (reports/jeffery.md,
-- 'The disk's spin': 0.970 +- 0.004 from jittered starts); bound 1.5x its
-- deficit. The fluid's disorder over strain 0.6 .. 1.2 measured 0.016: it must
-- be reported, positive and below the late, sheared value at A = 0.5 (0.034).
local here = debug.getinfo(1, "S").source:match("^@(.*[/\\])") or ""
local reader = dofile(here .. "summary_reader.lua")
local summary = reader.open(param("summary", "", "path to summary.json"))
local number = summary.number
reader.check_bounds({
  { "|spin_early - 1|", math.abs(number("spin_early") - 1), 0.045 },
  { "fluid_disorder_late", number("fluid_disorder_late"), 0.034 },
})
assert(number("fluid_disorder_late") > 0, "fluid_disorder_late must be positive")
