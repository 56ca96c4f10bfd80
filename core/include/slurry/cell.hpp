// The periodic simulation cell, with Lees-Edwards images for simple shear
// (physics.md section 2). Flow x, gradient y, vorticity z.
//
// All image handling is here: `displacement` is the one image-offset function
// every pair traversal calls, and `wrap` maps a particle leaving the cell back
// in. A later halo exchange reuses both.
#pragma once

#include <cmath>

#include "vec.hpp"

namespace slurry {

template <int D>
struct Cell {
  Vec<D> L = Vec<D>::Ones();
  double shear_rate = 0.0;  // Lees-Edwards: u = shear_rate * (y - Ly/2) e_x
  double offset = 0.0;      // shear offset of the image above, in [0, Lx)

  bool sheared() const { return shear_rate != 0.0; }
  // Velocity of the image above relative to the cell: shear_rate * Ly (in x).
  double velocity_jump() const { return shear_rate * L[1]; }
  double volume() const { return L.prod(); }

  // offset(t) = shear_rate * Ly * t  (mod Lx)
  void set_time(double t) {
    if (!sheared()) return;
    offset = std::fmod(shear_rate * L[1] * t, L[0]);
    if (offset < 0) offset += L[0];
  }

  // Imposed shear velocity at height y.
  double shear_velocity(double y) const { return shear_rate * (y - 0.5 * L[1]); }

  // Minimum-image x_i - x_j. `image` is the Lees-Edwards image index of j
  // (+1: the image above, -1: below); j's image then moves with
  // v_j + image * velocity_jump() in x, so v_ij = v_i - v_j - image * jump e_x.
  // Positions are kept inside [0, L), so each component needs at most one
  // (two for x after the Lees-Edwards shift) whole-cell correction: branches,
  // not floor(), in the innermost loop of the neighbour search.
  Vec<D> displacement(const Vec<D>& xi, const Vec<D>& xj, int& image) const {
    Vec<D> d = xi - xj;
    image = 0;
    if (d[1] > 0.5 * L[1]) {
      d[1] -= L[1];
      image = 1;
    } else if (d[1] < -0.5 * L[1]) {
      d[1] += L[1];
      image = -1;
    }
    if (sheared()) {
      d[0] -= image * offset;
      if (d[0] < -0.5 * L[0]) d[0] += L[0];
    } else {
      image = 0;
    }
    if (d[0] > 0.5 * L[0]) d[0] -= L[0];
    if (d[0] > 0.5 * L[0]) d[0] -= L[0];
    if (d[0] < -0.5 * L[0]) d[0] += L[0];
    if constexpr (D == 3) {
      if (d[2] > 0.5 * L[2]) {
        d[2] -= L[2];
      } else if (d[2] < -0.5 * L[2]) {
        d[2] += L[2];
      }
    }
    return d;
  }

  // Brings x back into [0, L); across a Lees-Edwards boundary the particle
  // re-enters shifted by the offset with its x velocity changed by the jump.
  void wrap(Vec<D>& x, Vec<D>& v) const {
    if (sheared()) {
      while (x[1] >= L[1]) {
        x[1] -= L[1];
        x[0] -= offset;
        v[0] -= velocity_jump();
      }
      while (x[1] < 0.0) {
        // A point within round-off below 0 would land on y = Ly exactly and
        // be put at 0 by the fold below, shifted and remapped as if it had
        // crossed: it is at y = 0 without crossing (a body centred on the
        // boundary, V_y ~ 1e-16, hit this every few steps and blew up).
        if (x[1] + L[1] >= L[1]) {
          x[1] = 0.0;
          break;
        }
        x[1] += L[1];
        x[0] += offset;
        v[0] += velocity_jump();
      }
    }
    for (int k = 0; k < D; ++k) {
      x[k] -= L[k] * std::floor(x[k] / L[k]);
      if (x[k] >= L[k]) x[k] = 0.0;  // round-off at the upper edge
    }
  }
};

}  // namespace slurry
