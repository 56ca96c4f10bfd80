-- Bad input must fail with a message naming the argument, at this line.
slurry.reference.jeffery_orbit{aspect = 1.5, p0 = {0, 0, 0}, t_end = 1}
