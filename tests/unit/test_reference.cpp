// The reference module: Jeffery's closed forms, CVODE orbits, ensembles,
// fits and the dilute viscosity laws. Every tolerance says where it comes from.
#define BOOST_TEST_MODULE reference
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <omp.h>

#include <boost/test/unit_test.hpp>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "slurry/reference/fit.hpp"
#include "slurry/reference/jeffery.hpp"
#include "slurry/reference/orbit.hpp"
#include "slurry/reference/viscosity.hpp"

using namespace slurry::reference;

namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = 180.0 / kPi;

// Runs f and checks that it throws std::invalid_argument whose message
// contains every one of `parts`.
template <class F>
void check_throws(F f, std::initializer_list<std::string> parts) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    for (const auto& p : parts) {
      BOOST_TEST_INFO("message: " << msg);
      BOOST_TEST(msg.find(p) != std::string::npos, "'" << p << "' not in '" << msg << "'");
    }
    return;
  }
  BOOST_FAIL("no std::invalid_argument thrown (expected one mentioning '" << *parts.begin() << "')");
}

std::vector<double> linspace(double a, double b, int n) {
  std::vector<double> v(n);
  for (int k = 0; k < n; ++k) v[k] = a + (b - a) * k / (n - 1);
  return v;
}
}  // namespace

BOOST_AUTO_TEST_SUITE(closed_form)

BOOST_AUTO_TEST_CASE(period_and_bretherton) {
  // Plain arithmetic: round-off only.
  BOOST_TEST(jeffery_period(1.0, 1.0) == 4.0 * kPi, boost::test_tools::tolerance(1e-15));
  BOOST_TEST(jeffery_period(1.44, 30.0) == 2.0 * kPi * (1.44 + 1.0 / 1.44) / 30.0,
             boost::test_tools::tolerance(1e-15));
  BOOST_TEST(bretherton(1.0) == 0.0);
  BOOST_TEST(bretherton(2.0) == 0.6, boost::test_tools::tolerance(1e-15));
  BOOST_TEST(bretherton(0.5) == -0.6, boost::test_tools::tolerance(1e-15));
}

BOOST_AUTO_TEST_CASE(angle_matches_paper_formula_and_unwraps) {
  const double r = 1.44, g = 30.0, T = jeffery_period(r, g);
  // Within the first quarter turn the paper's eq. (3) applies literally;
  // 1e-12 deg: round-off of atan/tan at these arguments.
  for (double t : linspace(0.0, 0.24 * T, 50)) {
    const double paper = std::atan(r * std::tan(g * t / (r + 1.0 / r))) * kDeg;
    BOOST_TEST(std::fabs(jeffery_angle(t, r, g) - paper) < 1e-12);
  }
  // Exact values at quarter periods (tan(phi) = r tan(psi) maps quadrants onto quadrants).
  for (int k = 0; k <= 12; ++k) {
    BOOST_TEST(std::fabs(jeffery_angle(k * T / 4.0, r, g) - 90.0 * k) < 1e-10);
  }
  // Continuous and increasing over three periods, with steps bounded by the
  // fastest rate (at phi = 0 mod 180: dphi/dt = g r^2 / (r^2 + 1)).
  const auto ts = linspace(0.0, 3.0 * T, 3001);
  const double dt = ts[1] - ts[0], fastest = g * r * r / (r * r + 1.0) * kDeg;
  for (size_t k = 1; k < ts.size(); ++k) {
    const double d = jeffery_angle(ts[k], r, g) - jeffery_angle(ts[k - 1], r, g);
    BOOST_TEST(d > 0.0);
    BOOST_TEST(d <= fastest * dt * (1.0 + 1e-9));
  }
}

BOOST_AUTO_TEST_CASE(start_angle_and_phase_inversion) {
  const double r = 1.44, g = 30.0, T = jeffery_period(r, g);
  for (double phi0 : {-190.0, -90.0, -30.0, 0.0, 17.0, 45.0, 90.0, 135.0, 179.9, 400.0}) {
    // 1e-10 deg: round-off of the phase inversion (atan2 of O(1) numbers).
    BOOST_TEST(std::fabs(jeffery_angle(0.0, r, g, phi0) - phi0) < 1e-10);
    BOOST_TEST(std::fabs(jeffery_angle_at_phase(jeffery_phase(phi0, r), r) - phi0) < 1e-10);
    // Any start: half a period later the axis has turned by exactly 180 deg.
    BOOST_TEST(std::fabs(jeffery_angle(T / 2.0, r, g, phi0) - (phi0 + 180.0)) < 1e-9);
    // phi0 is a point of the phi0 = 0 trajectory shifted in time.
    const double t_shift = jeffery_phase(phi0, r) * (r + 1.0 / r) / g;
    for (double t : {0.01, 0.1, 0.3}) {
      BOOST_TEST(std::fabs(jeffery_angle(t, r, g, phi0) - jeffery_angle(t + t_shift, r, g)) < 1e-9);
    }
  }
}

BOOST_AUTO_TEST_CASE(gradient_matches_finite_differences) {
  // Central differences with relative step 1e-6: truncation ~1e-12 relative,
  // round-off ~1e-16/1e-6 = 1e-10 relative of phi (~100 deg): 1e-6 is safe.
  for (double phi0 : {0.0, 30.0, -75.0}) {
    for (double r : {0.7, 1.44, 3.0}) {
      for (double t : {0.0, 0.05, 0.3, 1.7}) {
        const double g = 30.0;
        const auto j = jeffery_angle_grad(t, r, g, phi0);
        const double hg = 1e-6 * g, hr = 1e-6 * r;
        const double fdg = (jeffery_angle(t, r, g + hg, phi0) - jeffery_angle(t, r, g - hg, phi0)) / (2 * hg);
        const double fdr = (jeffery_angle(t, r + hr, g, phi0) - jeffery_angle(t, r - hr, g, phi0)) / (2 * hr);
        BOOST_TEST(j.phi_deg == jeffery_angle(t, r, g, phi0));
        BOOST_TEST(std::fabs(j.dphi_drate_deg - fdg) < 1e-6 * (1.0 + std::fabs(fdg)));
        BOOST_TEST(std::fabs(j.dphi_daspect_deg - fdr) < 1e-6 * (1.0 + std::fabs(fdr)));
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(projected_angle_and_orbit_constant) {
  BOOST_TEST(projected_angle({0.0, 1.0, 0.0}) == 0.0);
  BOOST_TEST(projected_angle({-1.0, 0.0, 0.3}) == 90.0);
  BOOST_TEST(std::fabs(projected_angle({-0.5, -0.5, 0.7}) - 45.0) < 1e-13);
  BOOST_TEST(projected_angle({0.0, 0.0, 1.0}) == 0.0);  // documented convention
  BOOST_TEST(std::fabs(azimuth({1.0, 0.0, 0.0}) - 90.0) < 1e-13);
  BOOST_TEST(std::isinf(orbit_constant({1.0, 0.0, 0.0}, 1.5)));
  // theta = 45 deg, phi = 0 (axis in the y-z plane): C = tan(45) r / r = 1.
  BOOST_TEST(std::fabs(orbit_constant({0.0, 1.0, 1.0}, 1.5) - 1.0) < 1e-14);
  // phi = 90: C = tan(theta) / r.
  BOOST_TEST(std::fabs(orbit_constant({1.0, 0.0, 1.0}, 2.0) - 0.5) < 1e-14);
}

BOOST_AUTO_TEST_CASE(mean_projected_angle_closed_form) {
  // Against a midpoint quadrature of (2/pi) int_0^{pi/2} atan(r tan s) ds:
  // smooth integrand, 2e5 points: error ~(pi/2/2e5)^2 ~ 1e-10 rad.
  for (double r : {0.4, 0.8, 1.0, 1.25, 1.44, 1.5, 2.0, 5.0}) {
    const int N = 200000;
    double s = 0.0;
    for (int k = 0; k < N; ++k) s += std::atan(r * std::tan((k + 0.5) * kPi / 2.0 / N));
    const double quad = s / N * kDeg;
    BOOST_TEST(std::fabs(jeffery_mean_projected_angle(r) - quad) < 1e-8, "r = " << r);
    // r <-> 1/r swaps the axis with the minor one: mean -> 90 - mean.
    BOOST_TEST(std::fabs(jeffery_mean_projected_angle(1.0 / r) - (90.0 - quad)) < 1e-8);
  }
  BOOST_TEST(std::fabs(jeffery_mean_projected_angle(1.0) - 45.0) < 1e-12);
}

BOOST_AUTO_TEST_CASE(bad_arguments_name_themselves) {
  check_throws([] { jeffery_period(0.0, 1.0); }, {"jeffery_period", "aspect", "> 0"});
  check_throws([] { jeffery_period(1.0, -2.0); }, {"jeffery_period", "shear_rate"});
  check_throws([] { jeffery_angle(NAN, 1.0, 1.0); }, {"jeffery_angle", "t", "finite"});
  check_throws([] { jeffery_angle(1.0, -1.0, 1.0); }, {"jeffery_angle", "aspect"});
  check_throws([] { jeffery_angle(1.0, 1.0, 1.0, INFINITY); }, {"jeffery_angle", "phi0"});
  check_throws([] { jeffery_mean_projected_angle(0.0); }, {"aspect"});
}

BOOST_AUTO_TEST_SUITE_END()

BOOST_AUTO_TEST_SUITE(viscosity)

BOOST_AUTO_TEST_CASE(laws) {
  // Plain polynomials: round-off only.
  BOOST_TEST(batchelor(0.0) == 1.0);
  BOOST_TEST(batchelor(0.1) == 1.0 + 0.25 + 0.062, boost::test_tools::tolerance(1e-15));
  BOOST_TEST(einstein(0.1) == 1.25, boost::test_tools::tolerance(1e-15));
  BOOST_TEST(einstein_2d(0.1) == 1.2, boost::test_tools::tolerance(1e-15));
  // The paper's volume fractions: Batchelor above Einstein by 6.2 phi^2.
  for (double phi : {0.015, 0.03, 0.045, 0.06, 0.075}) {
    BOOST_TEST(batchelor(phi) - einstein(phi) == 6.2 * phi * phi, boost::test_tools::tolerance(1e-12));
  }
  check_throws([] { batchelor(-0.1); }, {"batchelor", "phi", "[0, 1)"});
  check_throws([] { einstein(1.0); }, {"einstein", "phi"});
  check_throws([] { einstein_2d(NAN); }, {"einstein_2d", "phi", "finite"});
}

BOOST_AUTO_TEST_SUITE_END()

BOOST_AUTO_TEST_SUITE(orbits)

BOOST_AUTO_TEST_CASE(in_plane_orbit_matches_closed_form) {
  // The paper's 2D case: r = 1.44, gdot = 30 1/s, axis starting in the x-y
  // plane at 17 deg, 10 periods, default (recorded) tolerances.
  OrbitOptions o;
  o.aspect = 1.44;
  o.shear_rate = 30.0;
  o.p0 = {std::sin(17.0 / kDeg), std::cos(17.0 / kDeg), 0.0};
  o.t_end = 10.0 * jeffery_period(o.aspect, o.shear_rate);
  o.samples = 4000;
  const auto res = jeffery_orbit(o);
  BOOST_TEST(res.rtol == 1e-12);
  BOOST_TEST(res.atol == 1e-14);
  BOOST_TEST(res.samples.size() == 4001u);
  double max_err = 0.0;
  for (const auto& s : res.samples) {
    max_err = std::max(max_err, std::fabs(s.phi_deg - jeffery_angle(s.t, o.aspect, o.shear_rate, 17.0)));
    BOOST_TEST(s.p[2] == 0.0);  // dp_z/dt = -lambda (p.Ep) p_z: exactly 0 stays 0
  }
  BOOST_TEST_MESSAGE("in-plane orbit, 10 periods, rtol 1e-12: max |phi - closed form| = "
                     << max_err << " deg, " << res.steps << " steps");
  // Measured 5e-9 deg (global error grows ~linearly, 10 periods of ~400
  // steps at rtol 1e-12); 1e-7 leaves a factor 20 and is still 10x below the
  // 1e-6 deg requirement.
  BOOST_TEST(max_err < 1e-7);
  BOOST_TEST(std::fabs(res.samples.back().phi_deg - (17.0 + 3600.0)) < 1e-7);
}

BOOST_AUTO_TEST_CASE(orbit_constant_conserved_in_3d) {
  for (double r : {0.5, 1.5, 3.0}) {
    for (Vec3 p0 : {Vec3{0.3, 0.5, 0.8}, Vec3{-0.9, 0.1, 0.2}, Vec3{0.05, -0.3, -0.95}}) {
      OrbitOptions o;
      o.aspect = r;
      o.p0 = p0;
      o.t_end = 10.0 * jeffery_period(r, 1.0);
      o.samples = 2000;
      const auto res = jeffery_orbit(o);
      const double C0 = res.samples.front().orbit_constant;
      double max_rel = 0.0, max_phi = 0.0;
      const double phi0 = res.samples.front().phi_deg;
      for (const auto& s : res.samples) {
        max_rel = std::max(max_rel, std::fabs(s.orbit_constant / C0 - 1.0));
        // The azimuth follows the 2D law on every orbit (independent of C).
        max_phi = std::max(max_phi, std::fabs(s.phi_deg - jeffery_angle(s.t, r, 1.0, phi0)));
      }
      BOOST_TEST_MESSAGE("r = " << r << ", C = " << C0 << ": max |C/C0 - 1| = " << max_rel
                                << ", max azimuth error " << max_phi << " deg");
      // Measured 2e-11 (r = 1.5) at rtol 1e-12 over 10 periods; the factor
      // 50 covers the other shapes and starts (C amplifies the error of p
      // by up to 1/cos(theta)).
      BOOST_TEST(max_rel < 1e-9);
      BOOST_TEST(max_phi < 1e-7);  // as in the in-plane test
    }
  }
}

BOOST_AUTO_TEST_CASE(unit_length_is_kept_and_reported) {
  OrbitOptions o;
  o.aspect = 2.0;
  o.p0 = {0.0, 3.0, 4.0};  // not a unit vector: normalised on input
  o.t_end = 10.0 * jeffery_period(2.0, 1.0);
  o.samples = 500;
  double drift_tight = 0.0;
  for (double rtol : {1e-12, 1e-6}) {
    o.tol = {rtol, rtol * 1e-2};
    const auto res = jeffery_orbit(o);
    BOOST_TEST(res.rtol == rtol);
    for (const auto& s : res.samples) {
      const double n = std::sqrt(s.p[0] * s.p[0] + s.p[1] * s.p[1] + s.p[2] * s.p[2]);
      BOOST_TEST(std::fabs(n - 1.0) < 4e-16);  // normalised outputs: a few ulp
    }
    BOOST_TEST_MESSAGE("rtol " << rtol << ": max | |p| - 1 | before normalising = " << res.max_norm_drift);
    // The drift is an integration error: bounded by ~100 rtol over 10
    // periods (measured 1e-11 at rtol 1e-12, 4e-5 at 1e-6 with r = 1.5).
    BOOST_TEST(res.max_norm_drift < 100.0 * rtol);
    if (rtol == 1e-12) drift_tight = res.max_norm_drift;
    if (rtol == 1e-6) BOOST_TEST(res.max_norm_drift > drift_tight);  // it is measured, not assumed
  }
}

BOOST_AUTO_TEST_CASE(bad_orbit_input) {
  OrbitOptions o;
  o.aspect = 1.5;
  o.t_end = 1.0;
  o.p0 = {0.0, 0.0, 0.0};
  check_throws([&] { jeffery_orbit(o); }, {"jeffery_orbit", "p0", "zero"});
  o.p0 = {0.0, 1.0, 0.0};
  o.tol.rtol = 0.0;
  check_throws([&] { jeffery_orbit(o); }, {"jeffery_orbit", "rtol"});
  o.tol.rtol = 1e-10;
  o.t_end = -1.0;
  check_throws([&] { jeffery_orbit(o); }, {"jeffery_orbit", "t_end"});
  o.t_end = 1.0;
  o.aspect = 0.0;
  check_throws([&] { jeffery_orbit(o); }, {"jeffery_orbit", "aspect"});
}

BOOST_AUTO_TEST_SUITE_END()

BOOST_AUTO_TEST_SUITE(ensembles)

BOOST_AUTO_TEST_CASE(random_orientations_are_uniform_and_reproducible) {
  const int n = 20000;
  const auto a = random_orientations(n, 7), b = random_orientations(n, 7), c = random_orientations(n, 8);
  BOOST_TEST(a == b);
  BOOST_TEST(a != c);
  double m[3] = {0, 0, 0}, q[6] = {0, 0, 0, 0, 0, 0};
  for (const auto& p : a) {
    BOOST_TEST(std::fabs(p[0] * p[0] + p[1] * p[1] + p[2] * p[2] - 1.0) < 1e-14);
    for (int k = 0; k < 3; ++k) m[k] += p[k] / n;
    q[0] += p[0] * p[0] / n, q[1] += p[0] * p[1] / n, q[2] += p[0] * p[2] / n;
    q[3] += p[1] * p[1] / n, q[4] += p[1] * p[2] / n, q[5] += p[2] * p[2] / n;
  }
  // Uniform on the sphere: Var(p_x) = 1/3, Var(p_x^2) = 1/5 - 1/9 = 4/45,
  // Var(p_x p_y) = 1/15. 4 sigma (a fixed seed: deterministic, but a
  // correct generator passes with probability > 0.9999 per moment).
  for (int k = 0; k < 3; ++k) BOOST_TEST(std::fabs(m[k]) < 4.0 * std::sqrt(1.0 / 3.0 / n));
  for (int k : {0, 3, 5}) BOOST_TEST(std::fabs(q[k] - 1.0 / 3.0) < 4.0 * std::sqrt(4.0 / 45.0 / n));
  for (int k : {1, 2, 4}) BOOST_TEST(std::fabs(q[k]) < 4.0 * std::sqrt(1.0 / 15.0 / n));
}

BOOST_AUTO_TEST_CASE(sphere_ensemble_averages_45_degrees) {
  EnsembleOptions o;
  o.aspect = 1.0;
  o.n = 1000;
  o.strain = 100.0;
  o.seed = 3;
  const auto res = jeffery_ensemble(o);
  BOOST_TEST_MESSAGE("r = 1, n = 1000, strain 100: " << res.mean_angle_deg << " +- " << res.stderr_deg);
  // The per-particle time averages are independent (independent initial
  // axes), so the ensemble mean is normal around 45 with this standard
  // error: 3 sigma (p = 0.997; the seed is fixed, the check deterministic).
  BOOST_TEST(std::fabs(res.mean_angle_deg - 45.0) < 3.0 * res.stderr_deg);
  BOOST_TEST(res.stderr_deg > 0.0);
  BOOST_TEST(res.stderr_deg < 0.05);  // spread of 100-strain averages / sqrt(1000), measured 0.016
  // Initial tensor isotropic within sampling error (sigmas as above, 4 sigma).
  const double sd = std::sqrt(4.0 / 45.0 / o.n), so = std::sqrt(1.0 / 15.0 / o.n);
  for (int k : {0, 3, 5}) BOOST_TEST(std::fabs(res.a2_initial[k] - 1.0 / 3.0) < 4.0 * sd);
  for (int k : {1, 2, 4}) BOOST_TEST(std::fabs(res.a2_initial[k]) < 4.0 * so);
  // A sphere rotates rigidly about z: p_z is constant (exactly: lambda = 0),
  // so <p_z^2> over the window equals the initial one up to the
  // normalisation of the outputs, i.e. to 2 x the norm drift; and
  // xx + yy + zz = 1 (normalised axes; trapezoidal weights sum to 1).
  BOOST_TEST(std::fabs(res.a2[5] - res.a2_initial[5]) <= 2.0 * res.max_norm_drift + 1e-14);
  // The drift is global integration error: ~1e3 steps of local error <= rtol
  // (1e-7) give <= 1e-4 (measured 4e-5); the projected angle does not see
  // it (it depends on p_x / p_y only).
  BOOST_TEST(res.max_norm_drift < 2e-4);
  BOOST_TEST(std::fabs(res.a2[0] + res.a2[3] + res.a2[5] - 1.0) < 1e-12);
  BOOST_TEST(res.rtol == 1e-7);
  BOOST_TEST(res.atol == 1e-9);
}

BOOST_AUTO_TEST_CASE(whole_half_periods_give_the_long_time_limit) {
  // phi_i(t) = F(t + tau_i) with one F for all orbits (the azimuth's law does
  // not depend on the orbit constant): averaged over a whole number of half
  // periods every particle gives exactly the long-time mean, whatever its start.
  for (double r : {1.25, 1.5}) {
    EnsembleOptions o;
    o.aspect = r;
    o.n = 40;
    const double half = kPi * (r + 1.0 / r);
    o.strain = 12.0 * half;
    o.window_start = 2.0 * half;  // a window that is not [0, strain] as well
    o.window_end = 12.0 * half;
    o.samples = 20 * static_cast<int>(o.strain);
    const auto res = jeffery_ensemble(o);
    BOOST_TEST_MESSAGE("r = " << r << ", 10 half periods: " << res.mean_angle_deg << " (std "
                              << res.std_deg << "), closed form " << res.long_time_deg);
    // Trapezoidal rule at 20 samples per strain across the kinks of |phi|
    // at 0 and 90 deg: error < 1e-3 deg (estimate s h^2/6 per kink);
    // the integration error (rtol 1e-7) is ~1e-5 deg.
    BOOST_TEST(std::fabs(res.mean_angle_deg - res.long_time_deg) < 1e-3);
    BOOST_TEST(res.std_deg < 2e-3);
    BOOST_TEST(res.window_start == o.window_start);
  }
}

BOOST_AUTO_TEST_CASE(independent_of_thread_count_and_of_how_p0_is_given) {
  EnsembleOptions o;
  o.aspect = 1.5;
  o.n = 300;  // blocks of 10: batches of several particles
  o.strain = 30.0;
  o.seed = 11;
  o.series = true;
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const auto one = jeffery_ensemble(o);
  omp_set_num_threads(2);
  const auto two = jeffery_ensemble(o);
  omp_set_num_threads(saved);
  // Bitwise: fixed blocks, fixed summation order.
  BOOST_TEST(one.mean_angle_deg == two.mean_angle_deg);
  BOOST_TEST(one.stderr_deg == two.stderr_deg);
  BOOST_TEST(one.a2 == two.a2);
  BOOST_TEST(one.steps == two.steps);
  BOOST_REQUIRE(one.series.size() == two.series.size());
  for (size_t k = 0; k < one.series.size(); ++k) {
    BOOST_TEST(one.series[k].angle_deg == two.series[k].angle_deg);
  }
  // The same axes given explicitly reproduce the seeded run exactly.
  EnsembleOptions e = o;
  e.p0 = random_orientations(o.n, o.seed);
  const auto expl = jeffery_ensemble(e);
  BOOST_TEST(expl.explicit_p0);
  BOOST_TEST(expl.mean_angle_deg == one.mean_angle_deg);
  BOOST_TEST(expl.series.back().angle_deg == one.series.back().angle_deg);
  // Series: strain 0 is the initial ensemble, the last point the end.
  BOOST_TEST(one.series.front().strain == 0.0);
  BOOST_TEST(one.series.back().strain == o.strain);
  BOOST_TEST(std::fabs(one.series.front().angle_deg - one.initial_angle_deg) < 1e-12);
}

BOOST_AUTO_TEST_CASE(batches_match_one_particle_at_a_time) {
  // n = 2048: 32 blocks of 64, so the default batch (64) is used in full.
  EnsembleOptions o;
  o.aspect = 1.5;
  o.n = 2048;
  o.strain = 20.0;
  o.seed = 4;
  o.batch = 1;
  const auto single = jeffery_ensemble(o);
  o.batch = 64;
  const auto batched = jeffery_ensemble(o);
  BOOST_TEST(batched.batch == 64);
  BOOST_TEST_MESSAGE("batch 1 vs 64: " << single.mean_angle_deg << " vs " << batched.mean_angle_deg << ", steps "
                                        << single.steps << " vs " << batched.steps);
  // Both meet rtol 1e-7 per particle; the angles then differ by ~1e-6 deg
  // (measured); 1e-5 deg is far below anything Table 3 resolves.
  BOOST_TEST(std::fabs(single.mean_angle_deg - batched.mean_angle_deg) < 1e-5);
  BOOST_TEST(std::fabs(single.stderr_deg - batched.stderr_deg) < 1e-6);
  for (int c = 0; c < 6; ++c) BOOST_TEST(std::fabs(single.a2[c] - batched.a2[c]) < 1e-6);
}

BOOST_AUTO_TEST_CASE(bad_ensemble_input) {
  EnsembleOptions o;
  o.aspect = 1.25;
  o.n = 10;
  o.strain = 10.0;
  o.window_start = 5.0;
  o.window_end = 20.0;
  check_throws([&] { jeffery_ensemble(o); }, {"jeffery_ensemble", "window", "strain"});
  o.window_end = -1.0;
  o.n = 1;
  check_throws([&] { jeffery_ensemble(o); }, {"jeffery_ensemble", "n"});
  o.n = 10;
  o.p0 = {{0.0, 1.0, 0.0}, {0.0, 0.0, 0.0}};
  check_throws([&] { jeffery_ensemble(o); }, {"jeffery_ensemble", "p0[2]"});
}

BOOST_AUTO_TEST_SUITE_END()

BOOST_AUTO_TEST_SUITE(fits)

BOOST_AUTO_TEST_CASE(exact_series_is_recovered) {
  const double r = 1.44, g = 29.51;
  const auto t = linspace(0.0, 0.6, 121);
  std::vector<double> phi;
  for (double tt : t) phi.push_back(jeffery_angle(tt, r, g, 5.0));
  const auto f = fit_shear_rate(t, phi, r, 5.0);
  // Noise-free: the fit stops at the optimiser's tolerances (1e-14 steps).
  BOOST_TEST(std::fabs(f.value / g - 1.0) < 1e-10);
  BOOST_TEST(f.rms_residual_deg < 1e-9);
  const auto a = fit_aspect(t, phi, g, 5.0);
  BOOST_TEST(std::fabs(a.value / r - 1.0) < 1e-10);
  // An oblate body (r < 1) is found on its own branch, not as 1/r.
  std::vector<double> phi_ob;
  for (double tt : t) phi_ob.push_back(jeffery_angle(tt, 0.6, g));
  BOOST_TEST(std::fabs(fit_aspect(t, phi_ob, g).value / 0.6 - 1.0) < 1e-10);
}

BOOST_AUTO_TEST_CASE(noisy_series_rate_and_error_estimate) {
  // The paper's Jeffery case: r = 1.44, nominal gdot 30, "measured" 29.51,
  // one period sampled 400 times, Gaussian noise sigma = 0.5 deg.
  const double r = 1.44, g = 29.51, sigma = 0.5;
  const auto t = linspace(0.0, jeffery_period(r, g), 400);
  gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 2024);
  const int trials = 60;
  double sum = 0.0, sum2 = 0.0, err_sum = 0.0;
  for (int k = 0; k < trials; ++k) {
    std::vector<double> phi;
    for (double tt : t) phi.push_back(jeffery_angle(tt, r, g) + gsl_ran_gaussian(rng, sigma));
    const auto f = fit_shear_rate(t, phi, r);
    if (k == 0) {
      BOOST_TEST_MESSAGE("noisy fit: rate " << f.value << " +- " << f.error << ", rms " << f.rms_residual_deg);
      // 4 formal standard errors (p = 0.99994 for a correct error estimate).
      BOOST_TEST(std::fabs(f.value - g) < 4.0 * f.error);
      // rms residual estimates sigma: relative sampling error 1/sqrt(2n) = 3.5%; 15% is ~4 sigma.
      BOOST_TEST(std::fabs(f.rms_residual_deg / sigma - 1.0) < 0.15);
    }
    sum += f.value;
    sum2 += f.value * f.value;
    err_sum += f.error;
  }
  gsl_rng_free(rng);
  const double mean = sum / trials, sd = std::sqrt((sum2 - trials * mean * mean) / (trials - 1));
  const double err = err_sum / trials;
  BOOST_TEST_MESSAGE("60 noisy fits: mean " << mean << ", spread " << sd << ", mean formal error " << err);
  // The formal error matches the actual scatter: a standard deviation from 60
  // samples is known to 1/sqrt(2*59) = 9%; 30% is > 3 sigma.
  BOOST_TEST(std::fabs(sd / err - 1.0) < 0.3);
  BOOST_TEST(std::fabs(mean - g) < 4.0 * err / std::sqrt(trials));  // unbiased
}

BOOST_AUTO_TEST_CASE(joint_orbit_fit_tells_rate_from_aspect) {
  const double r = 1.44, g = 29.51;
  const double T = jeffery_period(r, g);
  // Noise-free, a full turn and a shifted start: both recovered to the optimiser's tolerance.
  const auto t = linspace(0.0, T, 200);
  std::vector<double> phi;
  for (double tt : t) phi.push_back(jeffery_angle(tt, r, g, 5.0));
  const auto f = fit_orbit(t, phi, 5.0);
  BOOST_TEST(std::fabs(f.rate / g - 1.0) < 1e-9);
  BOOST_TEST(std::fabs(f.aspect / r - 1.0) < 1e-9);
  BOOST_TEST(f.rms_residual_deg < 1e-8);
  // The point of the joint fit: a body of the right shape turning 2% too
  // slowly. fit_aspect at the nominal 30 puts the slow-down into r (which of
  // r, 1/r: the longer one, as T ~ r + 1/r grows); fit_orbit gives both back.
  const double nominal = g / 0.98;
  BOOST_TEST(fit_aspect(t, phi, nominal, 5.0).value > 1.03 * r);
  // Oblate in-plane (r < 1) and half a turn only: its own branch, both recovered.
  const auto th = linspace(0.0, 0.55 * jeffery_period(0.6, g), 120);
  std::vector<double> ph;
  for (double tt : th) ph.push_back(jeffery_angle(tt, 0.6, g));
  const auto o = fit_orbit(th, ph);
  BOOST_TEST(std::fabs(o.aspect / 0.6 - 1.0) < 1e-9);
  BOOST_TEST(std::fabs(o.rate / g - 1.0) < 1e-9);
  // A nearly round body: r = 1.02 turns almost uniformly, yet the fit still finds it.
  std::vector<double> pr;
  for (double tt : t) pr.push_back(jeffery_angle(tt, 1.02, 30.0));
  const auto round = fit_orbit(t, pr);
  BOOST_TEST(std::fabs(round.aspect / 1.02 - 1.0) < 1e-8);
  BOOST_TEST(std::fabs(round.rate / 30.0 - 1.0) < 1e-8);
}

BOOST_AUTO_TEST_CASE(joint_orbit_fit_error_estimate) {
  // One period of r = 1.44 sampled 400 times with sigma = 0.5 deg: the formal
  // errors of rate and aspect match the scatter of 60 fits, and the fit is unbiased.
  const double r = 1.44, g = 29.51, sigma = 0.5;
  const auto t = linspace(0.0, jeffery_period(r, g), 400);
  gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 7);
  const int trials = 60;
  double sg = 0.0, sg2 = 0.0, sr = 0.0, sr2 = 0.0, eg = 0.0, er = 0.0, sgr = 0.0, corr = 0.0;
  for (int k = 0; k < trials; ++k) {
    std::vector<double> phi;
    for (double tt : t) phi.push_back(jeffery_angle(tt, r, g) + gsl_ran_gaussian(rng, sigma));
    const auto f = fit_orbit(t, phi);
    sg += f.rate;
    sg2 += f.rate * f.rate;
    sr += f.aspect;
    sr2 += f.aspect * f.aspect;
    sgr += f.rate * f.aspect;
    eg += f.rate_error;
    er += f.aspect_error;
    corr += f.correlation;
  }
  gsl_rng_free(rng);
  const double mg = sg / trials, mr = sr / trials;
  const double sdg = std::sqrt((sg2 - trials * mg * mg) / (trials - 1));
  const double sdr = std::sqrt((sr2 - trials * mr * mr) / (trials - 1));
  const double cgr = (sgr - trials * mg * mr) / (trials - 1) / (sdg * sdr);
  BOOST_TEST_MESSAGE("60 joint fits: rate " << mg << " spread " << sdg << " formal " << eg / trials << "; aspect " << mr
                     << " spread " << sdr << " formal " << er / trials << "; correlation " << cgr << " formal "
                     << corr / trials);
  // A standard deviation from 60 samples is known to 9%; 30% is > 3 sigma.
  BOOST_TEST(std::fabs(sdg / (eg / trials) - 1.0) < 0.3);
  BOOST_TEST(std::fabs(sdr / (er / trials) - 1.0) < 0.3);
  BOOST_TEST(std::fabs(mg - g) < 4.0 * sdg / std::sqrt(trials));
  BOOST_TEST(std::fabs(mr - r) < 4.0 * sdr / std::sqrt(trials));
  // The sample correlation of 60 pairs has a standard error ~ (1 - c^2)/sqrt(60) <= 0.13.
  BOOST_TEST(std::fabs(cgr - corr / trials) < 0.4);
}

BOOST_AUTO_TEST_CASE(period_from_crossings) {
  const double r = 1.44, g = 30.0, T = jeffery_period(r, g);
  const auto t = linspace(0.0, 1.2 * T, 2401);
  std::vector<double> phi;
  for (double tt : t) phi.push_back(jeffery_angle(tt, r, g));
  const auto p = fit_period(t, phi);
  BOOST_REQUIRE(p.period.has_value());
  BOOST_TEST(p.from == "t360");
  // Linear interpolation over dt = T/2000 of a curve whose rate varies
  // smoothly: error ~ phi'' dt^2 / 8 / phi' ~ 1e-7 T.
  BOOST_TEST(std::fabs(*p.period / T - 1.0) < 1e-6);
  BOOST_TEST(std::fabs(*p.t90 / (T / 4) - 1.0) < 1e-5);
  BOOST_TEST(std::fabs(*p.t180 / (T / 2) - 1.0) < 1e-5);
  BOOST_TEST(std::fabs(*p.t270 / (0.75 * T) - 1.0) < 1e-5);
  // Half a turn only: the period is twice the 180-deg time.
  const auto th = linspace(0.0, 0.6 * T, 1201);
  std::vector<double> ph;
  for (double tt : th) ph.push_back(jeffery_angle(tt, r, g));
  const auto q = fit_period(th, ph);
  BOOST_TEST(q.from == "t180");
  BOOST_TEST(!q.t270.has_value());
  BOOST_TEST(std::fabs(*q.period / T - 1.0) < 1e-5);
  // A quarter turn: no period.
  const auto tq = linspace(0.0, 0.3 * T, 100);
  std::vector<double> pq;
  for (double tt : tq) pq.push_back(jeffery_angle(tt, r, g));
  BOOST_TEST(fit_period(tq, pq).from == "none");
  BOOST_TEST(!fit_period(tq, pq).period.has_value());
  // A series that starts before the reference angle: t0 is its crossing.
  std::vector<double> shifted;
  for (double tt : t) shifted.push_back(jeffery_angle(tt, r, g, -20.0));
  const auto s = fit_period(t, shifted);
  BOOST_TEST(s.t0 > 0.0);
  BOOST_TEST(std::fabs(*s.period / T - 1.0) < 1e-5);
}

BOOST_AUTO_TEST_CASE(bad_series_are_named) {
  const std::vector<double> t{0.0, 0.1, 0.2, 0.3}, phi{0.0, 10.0, 20.0, 30.0};
  check_throws([&] { fit_shear_rate({}, {}, 1.44); }, {"fit_shear_rate", "t is empty"});
  check_throws([&] { fit_shear_rate(t, {0.0, 1.0}, 1.44); },
               {"fit_shear_rate", "t and phi_deg have different lengths (4 and 2)"});
  check_throws([&] { fit_shear_rate({0.0, 0.2, 0.1, 0.3}, phi, 1.44); },
               {"fit_shear_rate", "t must increase strictly", "t[3]"});
  check_throws([&] { fit_shear_rate(t, {0.0, NAN, 1.0, 2.0}, 1.44); }, {"fit_shear_rate", "phi_deg[2]", "finite"});
  check_throws([&] { fit_shear_rate(t, phi, -1.0); }, {"fit_shear_rate", "aspect", "> 0"});
  check_throws([&] { fit_shear_rate(t, {30.0, 20.0, 10.0, 0.0}, 1.44); }, {"fit_shear_rate", "phi_deg", "grow"});
  check_throws([&] { fit_aspect(t, phi, 0.0); }, {"fit_aspect", "shear_rate"});
  check_throws([&] { fit_aspect({0.0, 1.0}, {0.0, 1.0}, 1.0); }, {"fit_aspect", "at least 3 points"});
  check_throws([&] { fit_orbit({0.0, 0.1, 0.2}, {0.0, 1.0, 2.0}); }, {"fit_orbit", "at least 4 points"});
  check_throws([&] { fit_orbit(t, {30.0, 20.0, 10.0, 0.0}); }, {"fit_orbit", "phi_deg", "grow"});
  check_throws([&] { fit_orbit(t, phi, NAN); }, {"fit_orbit", "phi0", "finite"});
  check_throws([&] { fit_period({0.0}, {}); }, {"fit_period", "phi_deg is empty"});
  check_throws([&] { fit_period(t, {5.0, 10.0, 20.0, 30.0}); }, {"fit_period", "above phi_ref"});
  check_throws([&] { fit_period({0.0, 0.1, 0.1, 0.3}, phi); }, {"fit_period", "t[3]"});
}

BOOST_AUTO_TEST_SUITE_END()
