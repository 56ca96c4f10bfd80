-- Parameters declared with param(); the test passes overrides and checks summary.json.
local h = param("h", 0.1e-3, "smoothing length [m]")
local n = param("n", 10, "a count")
local label = param("label", "none", "a label")
local flag = param("flag", false, "a switch")
slurry.result{ h_seen = h, n_seen = n, label_seen = label, flag_seen = flag }
