-- A value out of range raised by the C++ side while a script call is on the stack.
local sim = slurry.scene{ dim = 4, box = {1e-3, 1e-3}, dx = 1e-4, fluid = { viscosity = 1 } }
