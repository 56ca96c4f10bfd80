-- sim:sample_grid (issue 9) on sheared lattices, where the SPH fields are
-- known exactly: u = rate (y - Ly/2) e_x, the same density on every
-- particle, the SPH velocity gradient the imposed one. The scene runs until
-- the Lees-Edwards offset is no whole number of dx, and the grid reaches past
-- the cell on every side, so points near and beyond the y boundary are
-- sampled from images displaced by the offset and carrying the velocity jump
-- (leaving out the jump would put errors of rate * Ly = 1 m/s there).
local rate = 1.0
local function check(dim)
  local L = dim == 2 and 1.0 or 0.5
  local box = dim == 2 and { L, L } or { L, L, L }
  local sim = slurry.scene{ dim = dim, box = box, dx = 0.05, fluid = { viscosity = 0.01 }, shear_rate = rate }
  sim:run{ t_end = 0.37 }  -- offset rate Ly t = 0.37 Ly: 7.4 dx in 2D, 3.7 dx in 3D
  local info = sim:info()
  local n = dim == 2 and { 27, 31 } or { 9, 11, 7 }
  local lo = dim == 2 and { -0.13, -0.21 } or { -0.07, -0.11, -0.05 }
  local hi = dim == 2 and { L + 0.17, L + 0.23 } or { L + 0.09, L + 0.13, L + 0.04 }
  local out = {}
  for _, weights in ipairs{ "linear", "shepard" } do
    local g = sim:sample_grid{ n = n, lo = lo, hi = hi, weights = weights }
    assert(g.count == (dim == 2 and 27 * 31 or 9 * 11 * 7), "count " .. g.count)
    assert(math.abs(g.y[g.count] - hi[2]) < 1e-12 and g.x[1] == lo[1], "grid coordinates")
    local ev, ea, er, ed, across = 0, 0, 0, 0, 0
    for k = 1, g.count do
      local e = math.abs(g.vx[k] - rate * (g.y[k] - L / 2))
      ev = math.max(ev, e)
      if g.y[k] < 0.1 or g.y[k] > L - 0.1 then across = math.max(across, e) end
      ea = math.max(ea, math.abs(g.vy[k]), dim == 3 and math.abs(g.vz[k]) or 0)
      er = math.max(er, math.abs(g.shear_rate[k] / rate - 1))
      -- Every particle has the same density (checked: rho_min = rho_max).
      ed = math.max(ed, math.abs(g.density[k] / (1000 * info.rho_min) - 1))
    end
    slurry.log(string.format("%dD %s: max |vx error| %.3g m/s (near/beyond the y boundary %.3g), |vy,vz| %.3g, " ..
                             "shear rate %.3g, density %.3g", dim, weights, ev, across, ea, er, ed))
    out[weights] = { v = ev, across = across, transverse = ea, rate = er, density = ed }
  end
  assert(math.abs(info.rho_max / info.rho_min - 1) < 1e-12, "the sheared lattice keeps one density")
  -- The first-moment corrected weights return the linear field to round-off
  -- (|u| <= 0.7 m/s here); Shepard's plain weights miss it by the gradient
  -- times the neighbours' centroid offset (measured 9e-5 m/s = 1.8e-3 rate dx in 2D, 4e-3 rate dx in 3D).
  assert(out.linear.v < 1e-12 and out.linear.across < 1e-12, "linear weights: vx error " .. out.linear.v)
  assert(out.linear.transverse < 1e-12, "linear weights: vy error " .. out.linear.transverse)
  assert(out.shepard.v < 0.01 * rate * 0.05 and out.shepard.v > 1e-9, "shepard: vx error " .. out.shepard.v)
  -- Constant fields are exact with both: the interpolated gradient and density.
  for w, o in pairs(out) do
    assert(o.rate < 1e-11, w .. ": shear rate error " .. o.rate)
    assert(o.density < 1e-12, w .. ": density error " .. o.density)
  end
  return out
end
local r2, r3 = check(2), check(3)
slurry.result{ linear_v_error_2d = r2.linear.v, shepard_v_error_2d = r2.shepard.v,
               linear_v_error_3d = r3.linear.v, shepard_v_error_3d = r3.shepard.v }
