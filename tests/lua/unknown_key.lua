-- A misspelt option key must be an error naming the key and the closest valid one.
local sim = slurry.scene{
  dim = 2, box = {1e-3, 1e-3}, dx = 1e-4,
  fluid = { viscosty = 1.0, density = 1000 },
  shear_rate = 10,
}
