-- Bad input must fail with a message naming the argument, at this line.
slurry.reference.fit_aspect({0, 0.1, 0.2}, {0, 0/0, 20}, 30)
