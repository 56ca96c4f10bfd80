// Random placement of non-overlapping bodies (issues 6 and 8): the
// Perram-Wertheim overlap test on configurations whose answer is known, no
// overlap in a placed set (checked independently by sampling surfaces),
// reproducibility from the seed, the volume fraction reached, and a clean
// error for an impossible target.
#define BOOST_TEST_MODULE placement
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <numbers>

#include <Eigen/Geometry>  // cross

#include "slurry/placement.hpp"

using namespace slurry;
using placement_detail::inverse_shape;

BOOST_AUTO_TEST_CASE(perram_wertheim_known_configurations) {
  const double a = 2.0, b = 1.0, e = 1e-6;  // semi-axes
  const Vec<3> x = Vec<3>::UnitX(), y = Vec<3>::UnitY();
  const Mat<3> Ax = inverse_shape<3>(x, a, b), Ay = inverse_shape<3>(y, a, b);
  const Mat<3> S = inverse_shape<3>(x, 1.0, 1.0);
  // Spheres of radius 1: contact at distance 2.
  BOOST_TEST(ellipsoids_overlap<3>(Vec<3>(2 - e, 0, 0), S, S));
  BOOST_TEST(!ellipsoids_overlap<3>(Vec<3>(2 + e, 0, 0), S, S));
  // Parallel spheroids along x: end to end at 2a, side by side at 2b.
  BOOST_TEST(ellipsoids_overlap<3>(Vec<3>(2 * a - e, 0, 0), Ax, Ax));
  BOOST_TEST(!ellipsoids_overlap<3>(Vec<3>(2 * a + e, 0, 0), Ax, Ax));
  BOOST_TEST(ellipsoids_overlap<3>(Vec<3>(0, 2 * b - e, 0), Ax, Ax));
  BOOST_TEST(!ellipsoids_overlap<3>(Vec<3>(0, 2 * b + e, 0), Ax, Ax));
  // Crossed (T): one along x, the other along y, separated along x: contact at a + b.
  BOOST_TEST(ellipsoids_overlap<3>(Vec<3>(a + b - e, 0, 0), Ax, Ay));
  BOOST_TEST(!ellipsoids_overlap<3>(Vec<3>(a + b + e, 0, 0), Ax, Ay));
  // 2D ellipses likewise.
  const Mat<2> Ex = inverse_shape<2>(Vec<2>::UnitX(), a, b);
  BOOST_TEST(ellipsoids_overlap<2>(Vec<2>(0, 2 * b - e), Ex, Ex));
  BOOST_TEST(!ellipsoids_overlap<2>(Vec<2>(0, 2 * b + e), Ex, Ex));
}

// Independent check: points on body i's surface never lie strictly inside body j.
template <int D>
double worst_penetration(const std::vector<PlacedBody<D>>& bodies, const Vec<D>& box, double a, double b) {
  double worst = 1e300;  // smallest (x - c_j)^T A_j (x - c_j) over sampled surface points
  const int m = D == 2 ? 720 : 60;
  for (size_t i = 0; i < bodies.size(); ++i) {
    const Vec<D> p = bodies[i].axis;
    // an orthonormal frame (p, q[, s])
    Vec<D> q, s2;
    if constexpr (D == 2) {
      q = Vec<D>(-p[1], p[0]);
    } else {
      Vec<D> t = std::fabs(p[0]) < 0.9 ? Vec<D>::UnitX() : Vec<D>::UnitY();
      q = (t - t.dot(p) * p).normalized();
      s2 = p.cross(q);
    }
    for (size_t j = 0; j < bodies.size(); ++j) {
      if (i == j) continue;
      Vec<D> r = bodies[i].center - bodies[j].center;
      for (int k = 0; k < D; ++k) r[k] -= box[k] * std::floor(r[k] / box[k] + 0.5);
      if (r.norm() > 2 * std::max(a, b)) continue;
      const Mat<D> Aj = inverse_shape<D>(bodies[j].axis, a, b).inverse();
      for (int u = 0; u < m; ++u) {
        const double th = std::numbers::pi * 2 * u / m;
        for (int v = 0; v < (D == 2 ? 1 : m); ++v) {
          Vec<D> x;
          if constexpr (D == 2) {
            x = a * std::cos(th) * p + b * std::sin(th) * q;
          } else {
            const double ph = std::numbers::pi * (v + 0.5) / m;
            x = a * std::cos(ph) * p + b * std::sin(ph) * (std::cos(th) * q + std::sin(th) * s2);
          }
          const Vec<D> y = r + x;  // surface point relative to c_j
          worst = std::min(worst, y.dot(Aj * y));
        }
      }
    }
  }
  return worst;
}

BOOST_AUTO_TEST_CASE(placed_spheroids_do_not_overlap) {
  PlacementOptions<3> o;
  o.box = Vec<3>::Constant(1.0);
  o.major = 0.15;
  o.minor = 0.1;  // aspect 1.5
  // 22% by volume, the paper's Table 3 fraction.
  o.n = static_cast<int>(std::lround(0.22 / body_volume<3>(o.major, o.minor)));
  o.seed = 3;
  const auto bodies = place_random<3>(o);
  BOOST_TEST(static_cast<int>(bodies.size()) == o.n);
  const double w = worst_penetration<3>(bodies, o.box, o.major / 2, o.minor / 2);
  BOOST_TEST_MESSAGE("spheroids " << bodies.size() << ": smallest surface-point level " << w);
  BOOST_TEST(w >= 1.0 - 1e-9);  // 1: on the surface; below 1: inside
  for (const auto& b : bodies) {
    BOOST_TEST(std::fabs(b.axis.norm() - 1) < 1e-12);
    for (int k = 0; k < 3; ++k) BOOST_TEST((b.center[k] >= 0 && b.center[k] < 1));
  }
}

BOOST_AUTO_TEST_CASE(placed_ellipses_with_gap) {
  PlacementOptions<2> o;
  o.box = Vec<2>(1.0, 0.8);
  o.major = 0.12;
  o.minor = 0.06;
  o.min_gap = 0.01;
  o.n = 30;
  const auto bodies = place_random<2>(o);
  // With the gap, bodies inflated by half the gap do not overlap.
  const double w = worst_penetration<2>(bodies, o.box, (o.major + o.min_gap) / 2, (o.minor + o.min_gap) / 2);
  BOOST_TEST(w >= 1.0 - 1e-9);
}

BOOST_AUTO_TEST_CASE(reproducible_from_the_seed) {
  PlacementOptions<3> o;
  o.box = Vec<3>::Constant(1.0);
  o.major = o.minor = 0.1;
  o.n = 100;
  o.seed = 11;
  const auto a = place_random<3>(o), b = place_random<3>(o);
  o.seed = 12;
  const auto c = place_random<3>(o);
  bool same = true, differs = false;
  for (size_t i = 0; i < a.size(); ++i) {
    same = same && a[i].center == b[i].center;
    differs = differs || a[i].center != c[i].center;
  }
  BOOST_TEST(same);
  BOOST_TEST(differs);
}

// Equal lengths (a sphere as a spheroid of aspect 1) still draw random axes:
// the anisotropy study tracks a sphere's axis, so the axes must sample the
// sphere (mean |p_k| = 1/2 for each component, sampling error 0.29/sqrt(n));
// with random_orientation off every body keeps the common axis.
BOOST_AUTO_TEST_CASE(equal_lengths_get_random_axes) {
  PlacementOptions<3> o;
  o.box = Vec<3>::Constant(1.0);
  o.major = o.minor = 0.05;
  o.n = 400;
  o.seed = 4;
  const auto bodies = place_random<3>(o);
  Vec<3> mean_abs = Vec<3>::Zero();
  for (const auto& b : bodies) {
    BOOST_TEST(std::fabs(b.axis.norm() - 1) < 1e-12);
    mean_abs += b.axis.cwiseAbs() / o.n;
  }
  // |p_k| is uniform on [0, 1] for axes uniform on the sphere: 5 sigma bound.
  for (int k = 0; k < 3; ++k) BOOST_TEST(std::fabs(mean_abs[k] - 0.5) < 5 * 0.2887 / std::sqrt(o.n));
  o.random_orientation = false;
  for (const auto& b : place_random<3>(o)) BOOST_TEST((b.axis == Vec<3>::UnitY()));
}

BOOST_AUTO_TEST_CASE(impossible_fractions_fail_cleanly) {
  PlacementOptions<3> o;
  o.box = Vec<3>::Constant(1.0);
  o.major = o.minor = 0.1;
  // Above close packing: refused before trying.
  o.n = static_cast<int>(0.8 / body_volume<3>(0.1, 0.1));
  BOOST_CHECK_THROW(place_random<3>(o), std::invalid_argument);
  // 50%: below close packing but beyond what random sequential addition reaches (~38%).
  o.n = static_cast<int>(0.5 / body_volume<3>(0.1, 0.1));
  o.max_attempts = 2000;
  try {
    place_random<3>(o);
    BOOST_ERROR("placement at 50% should fail");
  } catch (const std::runtime_error& e) {
    BOOST_TEST(std::string(e.what()).find("could not place body") != std::string::npos);
  }
  // A body larger than the cell.
  o.n = 1;
  o.major = o.minor = 1.2;
  BOOST_CHECK_THROW(place_random<3>(o), std::invalid_argument);
}
