// Lees-Edwards cells for the body tests (test_bodies, test_extreme,
// test_suspension): a square/cubic cell of edge box_over_d * d on a lattice of
// n spacings per d (h = dx), shear rate `rate`, density rho, and the viscosity
// that gives the particle Reynolds number Re_p = rate (d/2)^2 rho / eta.
#pragma once

#include <cmath>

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

}  // namespace slurry::testing
