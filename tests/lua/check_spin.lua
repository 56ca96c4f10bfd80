-- Checks the summary.json of studies/spin.lua at its defaults (disk 10 across,
-- cell 4 d, Re_p = 0.1, h = 1.5 dx, imex, A = 0.5, exact lattice) to strain 10.
-- Measured: early spin (strain 0.3 .. 1.2) 0.9879 of -rate/2, late (strain
-- 5 .. 10) 0.9894, late fluid disorder 0.0108. reports/jeffery.md, 'The disk's
-- spin': from jittered starts the early spin is 0.9888 +- 0.0012 and the late
-- 0.9923 +- 0.0045 (explicit, A = 0.5). The bounds are the measured deficit plus
-- three of those standard deviations (early 1.21 + 0.36 points, late 1.06 + 1.35):
-- a change that moves the spin by more than the starts scatter fails. They do
-- not assert the issue's 1% target, which this start misses late by 0.06
-- points and the jittered ensembles meet by their means. At h = dx the same
-- study spins at 0.95-0.97 early and fails. The disorder must stay the ordered
-- fluid's of h = 1.5 dx (0.0104-0.0109 at A = 0.5 and 2), well below h = dx's
-- 0.033 at A = 0.5: bound 0.02.
local here = debug.getinfo(1, "S").source:match("^@(.*[/\\])") or ""
local reader = dofile(here .. "summary_reader.lua")
local summary = reader.open(param("summary", "", "path to summary.json"))
local number = summary.number
reader.check_bounds({
  { "|spin_early - 1|", math.abs(number("spin_early") - 1), 0.0157 },
  { "|spin_late - 1|", math.abs(number("spin_late") - 1), 0.0241 },
  { "fluid_disorder_late", number("fluid_disorder_late"), 0.02 },
})
assert(number("fluid_disorder_late") > 0, "fluid_disorder_late must be positive")
