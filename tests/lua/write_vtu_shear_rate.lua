local sim = slurry.scene{ dim = 2, box = { 1e-3, 1e-3 }, dx = 1e-4, fluid = { viscosity = 0.002 }, shear_rate = 10,
                          viscosity_model = "central", h = 1.3e-4 }
sim:write_vtu("x.vtu", { "shear_rate" })
