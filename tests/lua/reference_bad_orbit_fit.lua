-- fit_orbit needs at least 4 points (two parameters and a residual to judge them by).
slurry.reference.fit_orbit({0, 0.1, 0.2}, {0, 10, 20})
