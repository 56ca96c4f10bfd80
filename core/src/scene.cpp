// SPH scene (filled in by the fluid core)
