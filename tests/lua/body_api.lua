-- Rigid bodies through the Lua API: every shape constructor, the body
-- accessors and a short run (2D and 3D).
local function near(a, b, tol, what)
  if math.abs(a - b) > tol then error(string.format("%s: %.17g, expected %.17g", what, a, b), 2) end
end

local sim = slurry.scene{ dim = 2, box = { 2e-3, 2e-3 }, dx = 1e-4,
                          fluid = { viscosity = 0.01, density = 1000 }, shear_rate = 10 }
local e = sim:add_body(slurry.shape.ellipse{ axes = { 0.9e-3, 0.5e-3 }, center = { 0.6e-3, 1.0e-3 }, axis = { 0, 2 } })
local d = sim:add_body(slurry.shape.disk{ d = 0.4e-3, center = { 1.5e-3, 1.0e-3 } }, { density = 2000 })
local r = sim:add_body(slurry.shape.rectangle{ size = { 0.4e-3, 0.2e-3 }, center = { 1.5e-3, 0.4e-3 } })
local i = sim:add_body(slurry.shape.implicit{
  inside = function(x, y) return (x - 1.5e-3)^2 + (y - 1.6e-3)^2 < (0.2e-3)^2 end,
  bounds = { { 1.2e-3, 1.3e-3 }, { 1.8e-3, 1.9e-3 } } })
assert(e:particle_count() > 20 and d:particle_count() > 5 and r:particle_count() == 8 and i:particle_count() > 5,
       "particle counts " .. e:particle_count() .. " " .. d:particle_count() .. " " .. r:particle_count() .. " " .. i:particle_count())
near(e:orientation_angle(), 0, 1e-12, "ellipse axis along y: phi = 0")
local ax = e:axis()
near(ax.x, 0, 1e-15, "axis x")
near(ax[2], 1, 1e-15, "axis y")
near(r:orientation_angle(), 90, 1e-12, "rectangle axis defaults to x: phi = 90")
local p = e:position()
near(p.x, 0.6e-3, 1e-12, "ellipse centre x")
near(p.y, 1.0e-3, 1e-12, "ellipse centre y")
near(d:mass() / (d:particle_count() * sim:info().mass), 2.0, 1e-12, "density ratio scales the member masses")
-- Started from the shear: the disk's velocity is the shear at its centre and
-- its spin the shear's rotation, -rate/2 (the lattice sum, measured within 2%).
near(d:velocity().x, 10 * (1.0e-3 - 1.0e-3), 1e-12, "disk velocity")
assert(type(d:angular_velocity()) == "number")
near(d:angular_velocity(), -5, 0.1, "disk spin from the shear")
local q = e:quaternion()
near(q.w, 1, 1e-15, "initial quaternion")
assert(#e:force() == 2 and type(e:torque()) == "number")
-- The pressure part of the torque is split by imex only; elsewhere asking is an error.
local ok, msg = pcall(function() return e:pressure_torque() end)
assert(not ok and tostring(msg):find("imex"), "pressure_torque under the explicit step: " .. tostring(msg))
do
  local si = slurry.scene{ dim = 2, box = { 2e-3, 2e-3 }, dx = 1e-4, fluid = { viscosity = 0.01, density = 1000 },
                           shear_rate = 10, integrator = "imex" }
  local ei = si:add_body(slurry.shape.ellipse{ axes = { 0.9e-3, 0.5e-3 }, center = { 1e-3, 1e-3 }, axis = { 1, 1 } })
  si:run{ t_end = 2e-4 }
  local tp, t = ei:pressure_torque(), ei:torque()
  assert(type(tp) == "number" and tp == tp and math.abs(tp) <= 10 * math.abs(t) + 1e-30,
         "imex pressure torque " .. tostring(tp) .. " against the total " .. tostring(t))
end
sim:run{ t_end = 2e-4 }
local phi = e:orientation_angle()
assert(phi > 0, "the ellipse turns from +y towards +x in u = rate y e_x, phi = " .. phi)
q = e:quaternion()
near(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z, 1, 1e-12, "unit quaternion")

local s3 = slurry.scene{ dim = 3, box = { 1.2e-3, 1.2e-3, 1.2e-3 }, dx = 1e-4,
                         fluid = { viscosity = 0.01, density = 1000 }, shear_rate = 10 }
local b3 = s3:add_body(slurry.shape.ellipsoid{ axes = { 0.6e-3, 0.4e-3, 0.3e-3 }, center = { 0.6e-3, 0.6e-3, 0.6e-3 },
                                               axis = { 0, 1, 0 }, second_axis = { 1, 0, 0 } })
local s = s3:add_body(slurry.shape.sphere{ d = 0.2e-3, center = { 0.2e-3, 0.2e-3, 0.2e-3 } })
local bx = s3:add_body(slurry.shape.box{ size = { 0.2e-3, 0.2e-3, 0.4e-3 }, center = { 1.0e-3, 1.0e-3, 1.0e-3 } })
assert(b3:particle_count() > 20 and s:particle_count() > 0 and bx:particle_count() == 16, "3D counts " .. bx:particle_count())
local w = b3:angular_velocity()
assert(w.z and w[3], "3D angular velocity is a vector")
near(b3:orientation_angle(), 0, 1e-9, "ellipsoid axis along y")
s3:run{ t_end = 1e-4 }
assert(b3:orientation_angle() > 0)
slurry.result{ phi_2d = phi, phi_3d = b3:orientation_angle() }
