-- A runtime error in the script itself.
local t = nil
local x = t.field
