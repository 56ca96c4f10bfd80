-- A small sheared cell with an ellipse: the study the checkpoint, resume,
-- signal and thread-count tests run (tests/io/test_resume.sh). It exercises
-- everything a resumed run must restore: the scene with a body and
-- shifting, the sample times, on_sample's accumulators (numbers and
-- tables), CSV rows, snapshots and a second run{} on the same scene.
local n        = param("n", 20, "particles across the cell")
local strain   = param("strain", 1.0, "total strain of the first run")
local ck_steps = param("checkpoint_steps", 40, "steps between checkpoints (0: none)")
local slow     = param("slow", 0.0, "busy-wait per sample [s] (to give a test time to kill the run)")
local integrator = param("integrator", "explicit", "time integrator", { choices = { "explicit", "imex" } })

local L, rate, eta = 1e-3, 10.0, 0.002
local dx = L / n
local sim = slurry.scene{
  dim = 2, box = { L, L }, dx = dx, fluid = { viscosity = eta, density = 1000 },
  shear_rate = rate, jitter = 0.05, seed = 3, integrator = integrator,
}
local body = sim:add_body(slurry.shape.ellipse{ axes = { 0.4 * L, 0.2 * L }, center = { L / 2, L / 2 }, axis = { 1, 1 } })

local csv = slurry.csv("samples.csv", { "t", "sigma_xy", "angle" })
local sum, count, angles = 0, 0, {}
local state = { max_sxy = -math.huge, writer = csv }
local function record(s)
  local sxy = s:stress().xy
  csv:row(s:time(), sxy, body:orientation_angle())
  sum, count = sum + sxy, count + 1
  angles[#angles + 1] = body:orientation_angle()
  state.max_sxy = math.max(state.max_sxy, sxy)
  if slow > 0 then
    local t0 = os.clock()
    while os.clock() - t0 < slow do end
  end
end
local checkpoint = ck_steps > 0 and { every_steps = ck_steps } or nil
local stats = sim:run{ t_end = strain / rate, sample_every = 0.05 / rate, on_sample = record,
                       snapshots = { every = 0.25 / rate, path = "snap/" }, checkpoint = checkpoint }
-- A second run on the same scene (the checkpoint names which run it was in).
local stats2 = sim:run{ t_end = (strain + 0.5) / rate, sample_every = 0.05 / rate, on_sample = record,
                        checkpoint = checkpoint }
csv:close()
sim:write_vtu("final.vtu")
local last = 0
for _, a in ipairs(angles) do last = a end
slurry.result{
  mean_sxy = sum / count, samples = count, n_angles = #angles, last_angle = last, max_sxy = state.max_sxy,
  steps = stats.steps, steps2 = stats2.steps, dt_min = stats.dt_min, rho_max = stats.rho_max,
  x = body:position()[1], omega = body:angular_velocity(),
}
