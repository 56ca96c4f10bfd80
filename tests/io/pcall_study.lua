-- A study that runs cases in a loop, each inside pcall (as studies/stability.lua
-- does): tests/io/test_interrupt_pcall.sh checks that SIGTERM ends the whole
-- study, not only the run it arrived in.
local cases = param("cases", 50, "runs, each in pcall")
local slow  = param("slow", 0.02, "busy-wait per sample [s]")
for k = 1, cases do
  local sim = slurry.scene{ dim = 2, box = { 1e-3, 1e-3 }, dx = 1e-4, fluid = { viscosity = 0.01, density = 1000 },
                            shear_rate = 10 }
  pcall(function()
    sim:run{ t_end = 0.01, sample_every = 0.0005, on_sample = function()
      slurry.log("running case " .. k)
      local t0 = os.clock()
      while os.clock() - t0 < slow do end
    end }
  end)
end
