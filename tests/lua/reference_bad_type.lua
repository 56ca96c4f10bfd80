-- Bad input must fail with a message naming the argument, at this line.
slurry.reference.jeffery_angle({0, 'x'}, 1.44, 30)
