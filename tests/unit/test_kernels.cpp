// Kernel moments on a lattice, in 2D and 3D, for every kernel (style.md 9):
//   sum_j V_j W_ij = 1,  sum_j V_j grad_i W_ij = 0,
//   sum_j V_j (x_j - x_i) (x) grad_i W_ij = +I
// (with grad_i W_ij = (x_i - x_j)/r dW/dr this moment is +I; it is -I when
// written with (x_i - x_j)). On a lattice these hold only approximately: the
// tolerances below are the measured lattice-sum errors at h = dx and 1.3 dx,
// and the h = 2 dx case shows the error falls as the neighbour count grows.
#define BOOST_TEST_MODULE kernels
#include <boost/test/unit_test.hpp>

#include <cmath>

#include "slurry/kernels.hpp"
#include "slurry/vec.hpp"

using namespace slurry;

template <int D, class K>
struct Moments {
  double zeroth = 0;
  Vec<D> first = Vec<D>::Zero();
  Mat<D> second = Mat<D>::Zero();
};

template <int D, class K>
Moments<D, K> lattice_moments(double h_over_dx, Vec<D> shift = Vec<D>::Zero()) {
  const double dx = 1.0, h = h_over_dx * dx;
  K k(h);
  Moments<D, K> m;
  const int n = static_cast<int>(std::ceil(2 * h / dx)) + 1;
  const double V = std::pow(dx, D);
  const int nz = D == 3 ? n : 0;
  for (int a = -n; a <= n; ++a)
    for (int b = -n; b <= n; ++b)
      for (int c = -nz; c <= nz; ++c) {
        Vec<D> xj;
        if constexpr (D == 2) xj = Vec<D>(a, b);
        else xj = Vec<D>(a, b, c);
        xj = xj * dx + shift;
        const Vec<D> d = -xj;  // x_i = 0
        const double r = d.norm();
        m.zeroth += V * k.W(r);
        if (r > 0) {
          Vec<D> g = d * (k.dWdr(r) / r);
          m.first += V * g;
          m.second += V * xj * g.transpose();
        }
      }
  return m;
}

template <int D, class K>
void check_kernel(double h_over_dx, double tol0, double tol2) {
  auto m = lattice_moments<D, K>(h_over_dx);
  BOOST_TEST_MESSAGE(K::name << " D=" << D << " h/dx=" << h_over_dx << ": sum VW-1 = " << m.zeroth - 1
                             << ", |M-I| = " << (m.second - Mat<D>::Identity()).norm());
  BOOST_TEST(std::fabs(m.zeroth - 1.0) < tol0);
  BOOST_TEST(m.first.norm() < 1e-12);  // exact by symmetry of the lattice
  BOOST_TEST((m.second - Mat<D>::Identity()).norm() < tol2);
  // Off a lattice site (evaluation point shifted by 0.3 dx) the sums are
  // still within 5% (Wendland at h = dx: 3.8%), the spread a disordered
  // particle arrangement sees.
  Vec<D> shift = Vec<D>::Constant(0.3);
  auto ms = lattice_moments<D, K>(h_over_dx, shift);
  BOOST_TEST_MESSAGE("  shifted: sum VW-1 = " << ms.zeroth - 1 << ", |sum V gradW| = " << ms.first.norm());
  BOOST_TEST(std::fabs(ms.zeroth - 1.0) < 0.05);
  BOOST_TEST(ms.first.norm() < 0.2);  // measured at most 0.11 / dx
}

template <int D, class K>
void check_continuum_normalisation() {
  // A fine lattice (h = 8 dx) approximates the integral: normalisation to 1e-4
  // checks sigma_d and the derivative's sign and scale.
  auto m = lattice_moments<D, K>(D == 2 ? 8.0 : 5.0);
  BOOST_TEST(std::fabs(m.zeroth - 1.0) < 1e-4);
  BOOST_TEST((m.second - Mat<D>::Identity()).norm() < 1e-4);
}

BOOST_AUTO_TEST_CASE(cubic_spline_2d) {
  check_kernel<2, CubicSpline<2>>(1.0, 2e-3, 0.03);   // measured 8.6e-4, 0.019
  check_kernel<2, CubicSpline<2>>(1.3, 2e-4, 0.025);  // measured 5.3e-5, 0.015
  check_kernel<2, CubicSpline<2>>(2.0, 1e-4, 2e-3);   // measured 4.2e-5, 1.3e-3
  check_continuum_normalisation<2, CubicSpline<2>>();
}
BOOST_AUTO_TEST_CASE(cubic_spline_3d) {
  check_kernel<3, CubicSpline<3>>(1.0, 1e-4, 0.05);   // measured 2.8e-5, 0.035
  check_kernel<3, CubicSpline<3>>(1.3, 4e-3, 0.02);   // measured 2.7e-3, 0.011
  check_continuum_normalisation<3, CubicSpline<3>>();
}
BOOST_AUTO_TEST_CASE(wendland_2d) {
  // Wendland C2 is broader than the cubic spline at the same h: its lattice
  // sums converge more slowly (3.8% at h = dx).
  check_kernel<2, WendlandC2<2>>(1.0, 0.05, 0.05);    // measured 0.038, 0.034
  check_kernel<2, WendlandC2<2>>(1.3, 0.015, 0.05);   // measured 0.010, 0.037
  check_continuum_normalisation<2, WendlandC2<2>>();
}
BOOST_AUTO_TEST_CASE(wendland_3d) {
  check_kernel<3, WendlandC2<3>>(1.0, 0.05, 0.05);    // measured 0.034, 0.031
  check_kernel<3, WendlandC2<3>>(1.3, 0.015, 0.05);   // measured 0.0095, 0.037
  check_continuum_normalisation<3, WendlandC2<3>>();
}

BOOST_AUTO_TEST_CASE(derivative_matches_finite_difference) {
  CubicSpline<3> c(1.0);
  WendlandC2<3> w(1.0);
  for (double r = 0.05; r < 2.0; r += 0.0731) {
    const double e = 1e-6;
    BOOST_TEST(std::fabs((c.W(r + e) - c.W(r - e)) / (2 * e) - c.dWdr(r)) < 1e-7);
    BOOST_TEST(std::fabs((w.W(r + e) - w.W(r - e)) / (2 * e) - w.dWdr(r)) < 1e-7);
  }
  BOOST_TEST(c.W(2.0) == 0.0);
  BOOST_TEST(w.W(2.0) == 0.0);
}
