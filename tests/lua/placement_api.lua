-- slurry.random_placement: a reproducible set of spheroids at a target fraction.
local box = { 1e-3, 1e-3, 1e-3 }
local function place(seed)
  return slurry.random_placement{ dim = 3, box = box, shape = "spheroid", axes = { 1.5e-4, 1e-4 },
                                  phi = 0.22, seed = seed }
end
local a, b = place(5), place(5)
assert(a.n == #a.bodies and a.n > 100, "expected >100 bodies, got " .. a.n)
assert(math.abs(a.phi - 0.22) < 0.01, "fraction " .. a.phi)
for i = 1, a.n do
  assert(a.bodies[i].center.x == b.bodies[i].center.x and a.bodies[i].axis.z == b.bodies[i].axis.z,
         "not reproducible at body " .. i)
end
local ok, err = pcall(slurry.random_placement, { dim = 3, box = box, shape = "sphere", d = 1e-4, n = 3, axes = { 1, 2 } })
assert(not ok and err:find("takes d, not axes"), err)
ok, err = pcall(slurry.random_placement, { dim = 3, box = box, shape = "sphere", d = 1e-4, n = 3, phi = 0.1 })
assert(not ok and err:find("exactly one of n"), err)
slurry.result{ n = a.n, phi = a.phi }
