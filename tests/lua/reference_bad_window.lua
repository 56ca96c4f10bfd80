-- Bad input must fail with a message naming the argument, at this line.
slurry.reference.jeffery_ensemble{aspect = 1.25, n = 10, strain = 5, window = {1, 8}}
