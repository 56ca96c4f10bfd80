// Lees-Edwards cells for the body tests (test_bodies, test_extreme,
// test_suspension): a square/cubic cell of edge box_over_d * d on a lattice of
// n spacings per d (h = dx), shear rate `rate`, density rho, and the viscosity
// that gives the particle Reynolds number Re_p = rate (d/2)^2 rho / eta.
#pragma once

#include <cmath>
#include <numbers>

#include "slurry/scene.hpp"

namespace slurry::testing {

template <int D>
SceneConfig<D> body_shear_cell(double d, int n, double box_over_d, double rate, double rho, double re_p) {
  SceneConfig<D> c;
  c.dx = d / n;
  c.h = c.dx;
  c.box = Vec<D>::Constant(std::round(box_over_d * n) * c.dx);
  c.fluid.density = rho;
  c.fluid.viscosity = rate * 0.25 * d * d * rho / re_p;
  c.shear_rate = rate;
  return c;
}

// Start-up of shear from rest in a Lees-Edwards cell (physics.md section 2):
// the deviation w = u - rate (y - Ly/2) at time t, the sawtooth's sine series
// b_n = rate Ly (-1)^n / (pi n) decaying mode by mode at nu k_n^2.
inline double startup_deviation(double y, double t, double rate, double Ly, double nu) {
  double w = 0;
  for (int m = 1; m < 2000; ++m) {
    const double k = 2 * std::numbers::pi * m / Ly;
    w += rate * Ly * ((m % 2) ? -1.0 : 1.0) / (std::numbers::pi * m) * std::sin(k * (y - Ly / 2)) *
         std::exp(-nu * k * k * t);
  }
  return w;
}

}  // namespace slurry::testing
