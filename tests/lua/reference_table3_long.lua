-- Long check (label "long"): Table 3's theory column at n = 2000, strain 500
-- reproduces the paper's 49.10 and 52.24 deg within 0.3 deg, and is stable
-- when n and strain double (n = 4000, strain 1000).
local R = slurry.reference
local paper = { [1.25] = 49.10, [1.5] = 52.24 }
local out = {}
for _, r in ipairs{ 1.25, 1.5 } do
  local a = R.jeffery_ensemble{ aspect = r, n = 2000, strain = 500, seed = 1 }
  local b = R.jeffery_ensemble{ aspect = r, n = 4000, strain = 1000, seed = 2 }
  local limit = R.jeffery_mean_projected_angle(r)
  slurry.log(string.format("r = %.2f: %.4f +- %.4f (2000 x 500), %.4f +- %.4f (4000 x 1000), limit %.4f, paper %.2f",
                           r, a.mean_angle_deg, a.stderr_deg, b.mean_angle_deg, b.stderr_deg, limit, paper[r]))
  -- The paper's value: within 0.3 deg (the brief's tolerance; the measured
  -- difference is 0.04 / 0.08 deg, a finite-window effect of their run).
  for _, e in ipairs{ a, b } do
    if math.abs(e.mean_angle_deg - paper[r]) > 0.3 then
      error(string.format("r = %.2f: %.4f deg is not within 0.3 of the paper's %.2f", r, e.mean_angle_deg, paper[r]))
    end
  end
  -- Doubling n and strain: the window bias is O(1/S) (measured < 0.01 deg
  -- at S >= 500) and the sampling error ~0.002 deg: 0.02 deg is > 4x both.
  if math.abs(a.mean_angle_deg - b.mean_angle_deg) > 0.02 then
    error(string.format("r = %.2f: not stable when n and strain double: %.4f vs %.4f", r, a.mean_angle_deg, b.mean_angle_deg))
  end
  -- And both are close to the infinite-strain limit (same bound).
  if math.abs(b.mean_angle_deg - limit) > 0.02 then
    error(string.format("r = %.2f: %.4f deg vs the long-time limit %.4f", r, b.mean_angle_deg, limit))
  end
  out[string.format("r%03d_2000x500", math.floor(r * 100 + 0.5))] = a.mean_angle_deg
  out[string.format("r%03d_4000x1000", math.floor(r * 100 + 0.5))] = b.mean_angle_deg
end
slurry.result(out)
