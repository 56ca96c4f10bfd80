-- Bad input must fail with a message naming the argument, at this line.
slurry.reference.fit_period({}, {})
