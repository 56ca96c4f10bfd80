-- A syntax error: slurry must report file:line and exit non-zero.
local a = 1
local b = = 2
