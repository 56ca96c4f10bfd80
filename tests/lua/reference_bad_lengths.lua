-- Bad input must fail with a message naming the argument, at this line.
slurry.reference.fit_shear_rate({0, 1, 2}, {0, 10}, 1.44)
