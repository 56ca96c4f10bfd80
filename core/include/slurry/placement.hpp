// Random non-overlapping placement of N spheres or spheroids (disks or
// ellipses in 2D) in a periodic cell, for suspension set-ups (issues 6, 8).
// Random sequential addition: each body gets a uniform random centre (and a
// random orientation, uniform on the circle or sphere) until it overlaps none
// placed before; a target that cannot be reached within the attempt budget
// is an error that says how far it got. Seeded and reproducible: the random
// numbers come from std::mt19937_64 through our own uniform and normal
// transforms, so the placement does not depend on the standard library's
// distributions.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "vec.hpp"

namespace slurry {

template <int D>
struct PlacementOptions {
  Vec<D> box = Vec<D>::Ones();
  int n = 0;
  double major = 1.0;   // full length along the axis
  double minor = 1.0;   // full length across it (major == minor: sphere / disk)
  // Axes uniform on the sphere (circle). Drawn for equal lengths too: a
  // sphere's tracked axis is what an orientation study of spheres averages
  // (issue 8, aspect 1.0); the sphere/disk shapes of the Lua API switch it off.
  bool random_orientation = true;
  Vec<D> axis = Vec<D>::UnitY();  // the common axis when not random
  double min_gap = 0.0;           // smallest surface-to-surface distance
  unsigned long seed = 1;
  long max_attempts = 200000;     // per body
};

template <int D>
struct PlacedBody {
  Vec<D> center;
  Vec<D> axis;  // unit
};

// Volume (area in 2D) of one body.
template <int D>
double body_volume(double major, double minor) {
  if constexpr (D == 2) return std::numbers::pi / 4 * major * minor;
  return std::numbers::pi / 6 * major * minor * minor;
}

namespace placement_detail {

struct Random {
  std::mt19937_64 engine;
  explicit Random(unsigned long seed) : engine(seed) {}
  double uniform() { return static_cast<double>(engine() >> 11) * 0x1.0p-53; }
  double normal() {  // Box-Muller
    double u1 = uniform();
    while (u1 <= 0) u1 = uniform();
    const double u2 = uniform();
    return std::sqrt(-2 * std::log(u1)) * std::cos(2 * std::numbers::pi * u2);
  }
};

// Inverse shape matrix of a spheroid with semi-axes a (along p) and b:
// A^-1 = b^2 I + (a^2 - b^2) p p^T.
template <int D>
Mat<D> inverse_shape(const Vec<D>& p, double a, double b) {
  return b * b * Mat<D>::Identity() + (a * a - b * b) * p * p.transpose();
}

}  // namespace placement_detail

// Perram & Wertheim (1985) contact function: two ellipsoids with inverse
// shape matrices Ai, Aj and centre separation r overlap iff
// max over lambda in [0, 1] of lambda (1 - lambda) r^T [(1 - lambda) Ai + lambda Aj]^-1 r < 1.
// The function is concave in lambda: golden-section search.
template <int D>
bool ellipsoids_overlap(const Vec<D>& r, const Mat<D>& Ai, const Mat<D>& Aj) {
  auto F = [&](double l) {
    const Mat<D> M = (1 - l) * Ai + l * Aj;
    return l * (1 - l) * r.dot(M.inverse() * r);
  };
  const double g = (std::sqrt(5.0) - 1) / 2;
  double lo = 0, hi = 1;
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  double f1 = F(x1), f2 = F(x2);
  for (int it = 0; it < 60 && hi - lo > 1e-10; ++it) {
    if (f1 >= 1 || f2 >= 1) return false;  // already separated
    if (f1 < f2) {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + g * (hi - lo);
      f2 = F(x2);
    } else {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - g * (hi - lo);
      f1 = F(x1);
    }
  }
  return std::max(f1, f2) < 1;
}

template <int D>
std::vector<PlacedBody<D>> place_random(const PlacementOptions<D>& o) {
  using namespace placement_detail;
  if (o.n < 1) throw std::invalid_argument("placement: n must be at least 1");
  if (!(o.major > 0 && o.minor > 0)) throw std::invalid_argument("placement: body lengths must be > 0");
  if (!(o.min_gap >= 0)) throw std::invalid_argument("placement: min_gap must be >= 0");
  const double a = 0.5 * (o.major + o.min_gap), b = 0.5 * (o.minor + o.min_gap);  // inflated semi-axes
  for (int k = 0; k < D; ++k) {
    if (2 * std::max(a, b) >= o.box[k]) {
      throw std::invalid_argument("placement: a body (with its gap) is not smaller than the cell");
    }
  }
  const double fraction = o.n * body_volume<D>(o.major, o.minor) / o.box.prod();
  if (fraction >= (D == 2 ? 0.9069 : 0.7405)) {
    std::ostringstream s;
    s << "placement: volume fraction " << fraction << " is above close packing: impossible";
    throw std::invalid_argument(s.str());
  }
  Random rng(o.seed);
  std::vector<PlacedBody<D>> placed;
  std::vector<Mat<D>> shapes;
  const double reach = 2 * std::max(a, b), close = 2 * std::min(a, b);
  for (int i = 0; i < o.n; ++i) {
    bool done = false;
    for (long attempt = 0; attempt < o.max_attempts && !done; ++attempt) {
      PlacedBody<D> c;
      for (int k = 0; k < D; ++k) c.center[k] = rng.uniform() * o.box[k];
      if (o.random_orientation) {
        Vec<D> p;
        do {
          for (int k = 0; k < D; ++k) p[k] = rng.normal();
        } while (p.norm() < 1e-12);
        c.axis = p.normalized();
      } else {
        c.axis = o.axis.normalized();
      }
      const Mat<D> Ai = inverse_shape<D>(c.axis, a, b);
      bool free = true;
      for (size_t j = 0; j < placed.size() && free; ++j) {
        Vec<D> r = c.center - placed[j].center;
        for (int k = 0; k < D; ++k) r[k] -= o.box[k] * std::floor(r[k] / o.box[k] + 0.5);
        const double dist = r.norm();
        if (dist >= reach) continue;
        if (dist < close || ellipsoids_overlap<D>(r, Ai, shapes[j])) free = false;
      }
      if (free) {
        placed.push_back(c);
        shapes.push_back(Ai);
        done = true;
      }
    }
    if (!done) {
      std::ostringstream s;
      s << "placement: could not place body " << i + 1 << " of " << o.n << " after " << o.max_attempts
        << " attempts (reached volume fraction " << i * body_volume<D>(o.major, o.minor) / o.box.prod()
        << " of the target " << fraction << "; random sequential addition jams near 0.38 for spheres"
        << " and 0.55 for disks): lower the fraction, the gap, or the number of bodies";
      throw std::runtime_error(s.str());
    }
  }
  return placed;
}

}  // namespace slurry
