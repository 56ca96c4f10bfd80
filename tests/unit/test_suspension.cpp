// Suspension stress with the rigid-body constraint term (issue 6, physics.md
// section 5): the constraint stresslet's algebra (what the cell stress adds,
// symmetry), its sign and scale against Einstein's stresslet for a sphere, the
// dilute viscosity coefficient of a disk (2D) and a sphere (3D), and the
// block-averaging and intrinsic-viscosity statistics of the reference module.
#define BOOST_TEST_MODULE suspension
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <numbers>
#include <random>

#include "slurry/reference/statistics.hpp"
#include "shear_cells.hpp"
#include "slurry/scene.hpp"

using namespace slurry;

namespace {
constexpr double kD = 0.32e-3, kRate = 5.0, kEta = 4.0;

// A Lees-Edwards cell of edge box_over_d * d with one disk/sphere of `across`
// particles across at its centre; Re = rate (d/2)^2 rho / eta = 0.1 (the
// batchelor study's default).
template <int D>
Scene<D> one_body_cell(int across, double box_over_d) {
  const double rho = 0.1 * kEta / (kRate * 0.25 * kD * kD);
  Scene<D> s(testing::body_shear_cell<D>(kD, across, box_over_d, kRate, rho, 0.1));
  s.add_body(make_ellipsoid<D>(0.5 * s.cell().L, Vec<D>::Constant(kD), Vec<D>::Unit(1)));
  return s;
}

struct Measured {
  double eta_rel = 0;     // <sigma_xy> / (eta rate) over the window
  double bodies_rel = 0;  // the constraint part alone, / (eta rate)
  double stresslet = 0;   // <S_xy> of the body [N m]
  double phi = 0;         // nominal fraction
  double phi_eff = 0;     // members dx^D / V
  double asym = 0;        // max |S_xy - S_yx| / |S_xy|
  double sum_error = 0;   // max |bodies part - sum S / V| / |bodies part|
};

// Runs to strain_end and averages from strain_from (the disturbance around
// the body is steady after ~Re strain units; measured: by 0.1).
template <int D>
Measured measure(Scene<D>& s, double strain_from, double strain_end) {
  Measured m;
  long n = 0;
  const double V = s.cell().volume();
  s.run(strain_end / kRate, std::nullopt, 0.02 / kRate, [&] {
    if (s.time() * kRate < strain_from - 1e-12) return;
    const auto parts = s.stress();
    const Mat<D> S = s.body_stresslet(0);
    m.eta_rel += parts.total()(0, 1) / (kEta * kRate);
    m.bodies_rel += parts.bodies(0, 1) / (kEta * kRate);
    m.stresslet += S(0, 1);
    m.asym = std::max(m.asym, std::fabs(S(0, 1) - S(1, 0)) / std::fabs(S(0, 1)));
    m.sum_error = std::max(m.sum_error, (parts.bodies - S / V).norm() / parts.bodies.norm());
    ++n;
  });
  m.eta_rel /= n;
  m.bodies_rel /= n;
  m.stresslet /= n;
  const double shape = D == 3 ? std::numbers::pi / 6 * kD * kD * kD : std::numbers::pi / 4 * kD * kD;
  m.phi = shape / V;
  m.phi_eff = s.body_members(0).size() * std::pow(s.config().dx, D) / V;
  return m;
}
}  // namespace

BOOST_AUTO_TEST_CASE(sphere_stresslet_sign_scale_and_einstein_coefficient) {
  // One sphere, 6 particles across, cell 3 d (phi = 0.019), strain 0.1 .. 0.3.
  auto s = one_body_cell<3>(6, 3.0);
  const Measured m = measure(s, 0.1, 0.3);
  // Einstein's stresslet of a torque-free sphere in simple shear,
  // S_xy = (10/3) pi eta a^3 rate (the 2.5 phi of Einstein's law).
  const double a = 0.5 * kD;
  const double einstein = 10.0 / 3.0 * std::numbers::pi * kEta * a * a * a * kRate;
  const double coefficient = (m.eta_rel - 1.0) / m.phi;
  BOOST_TEST_MESSAGE("sphere 6 across, cell 3 d: S_xy / Einstein = " << m.stresslet / einstein << ", constraint part / phi = "
                     << m.bodies_rel / m.phi << ", eta_rel = "
                     << m.eta_rel << ", (eta_rel - 1) / phi = " << coefficient << " (phi " << m.phi << ", effective "
                     << m.phi_eff << "), asymmetry " << m.asym << ", sum error " << m.sum_error);
  // The cell stress gains exactly sum S / V, and S is symmetric: the
  // constraint forces carry no torque (round-off; measured ~1e-13).
  BOOST_TEST(m.sum_error < 1e-12);
  BOOST_TEST(m.asym < 1e-8);
  // Sign and scale: measured 0.89 of Einstein's stresslet here (0.87 at 8
  // across, cell 3 d): the surface traction is under-resolved at 6-8
  // particles across (reports/batchelor.md). A wrong sign, a missing factor
  // of 2 or a lost constraint term all leave [0.7, 1.1].
  BOOST_TEST(m.stresslet / einstein > 0.7);
  BOOST_TEST(m.stresslet / einstein < 1.1);
  // Dilute coefficient from the total stress: measured 2.35 (nominal phi;
  // Einstein 2.5, the periodic images add a little). Without the constraint
  // term it is ~0.3; [2.0, 2.7] is the band the resolution series of
  // reports/batchelor.md spans at 6 across.
  BOOST_TEST(coefficient > 2.0);
  BOOST_TEST(coefficient < 2.7);
}

BOOST_AUTO_TEST_CASE(disk_dilute_coefficient_2d) {
  // 2D: eta_rel = 1 + 2 phi for dilute disks. One disk, 8 particles across,
  // cell 5 d (phi = 0.031), strain 0.2 .. 0.5. The constraint part alone is
  // checked: the total also carries a pressure-virial oscillation of +-2% of
  // eta rate from the fluid lattice passing the disk (period ~0.5 strain:
  // +-0.6 on the coefficient over a window this short) and, past strain ~1,
  // a slow rise of the fluid's viscous part as the fluid around the disk
  // disorders (+3% of eta rate by strain 3; reports/batchelor.md). The
  // constraint part measured 1.98 here (1.7 .. 2.2 over strain 0 .. 3): 15%.
  auto s = one_body_cell<2>(8, 5.0);
  const Measured m = measure(s, 0.2, 0.5);
  const double coefficient = m.bodies_rel / m.phi;
  BOOST_TEST_MESSAGE("disk 8 across, cell 5 d: constraint part / phi = " << coefficient << ", total (eta_rel - 1) / phi = "
                     << (m.eta_rel - 1.0) / m.phi << " (effective phi " << m.phi_eff << ")");
  BOOST_TEST(m.sum_error < 1e-12);
  BOOST_TEST(std::fabs(coefficient - 2.0) < 0.3);
}

BOOST_AUTO_TEST_CASE(no_bodies_no_constraint_stress) {
  SceneConfig<2> c;
  c.dx = c.h = 0.1;
  c.box = Vec<2>(1.0, 1.0);
  c.shear_rate = 1.0;
  Scene<2> s(c);
  const auto parts = s.stress();
  BOOST_TEST(parts.bodies.norm() == 0.0);
  BOOST_TEST(s.constraint_forces().empty());
  // Nor pair classes: every pair is fluid-fluid.
  BOOST_TEST(parts.fluid_body.norm() == 0.0);
  BOOST_TEST(parts.body_body.norm() == 0.0);
  BOOST_TEST(parts.intra_body.norm() == 0.0);
  BOOST_TEST(parts.viscous.norm() > 0.0);
}

// StressParts' pair classes (fluid-body, body-body, intra-body) against a
// brute-force sum over all pairs: a fluid at rest on the lattice with only a
// background pressure p_b, so every pair's force is -m_j (2 p_b / rho^2) F d
// and its virial is known without the force pass. Two spheres whose surfaces
// are 0.2 dx apart (members of both 1 dx apart, within the support) and a third far away.
BOOST_AUTO_TEST_CASE(pair_virial_classes_against_brute_force) {
  SceneConfig<3> c;
  c.dx = c.h = 0.1;
  c.box = Vec<3>::Constant(2.4);
  c.start = SceneConfig<3>::Start::rest;
  c.fluid.background_pressure = 50.0;
  c.fluid.sound_speed = 1.0;
  Scene<3> s(c);
  const Vec<3> d = Vec<3>::Constant(0.6), up = Vec<3>::Unit(1);
  s.add_body(make_ellipsoid<3>(Vec<3>(0.62, 0.63, 0.61), d, up));
  s.add_body(make_ellipsoid<3>(Vec<3>(1.24, 0.63, 0.61), d, up));  // surfaces 0.02 apart, members 1 dx
  s.add_body(make_ellipsoid<3>(Vec<3>(0.97, 1.83, 1.81), d, up));
  const auto parts = s.stress();
  const CubicSpline<3> kernel(c.h);
  const auto& x = s.positions();
  const auto& m = s.masses();
  const auto& rho = s.densities();
  const auto& body = s.body_of();
  Mat<3> brute[4] = {Mat<3>::Zero(), Mat<3>::Zero(), Mat<3>::Zero(), Mat<3>::Zero()};  // ff, fb, bb, intra
  for (size_t i = 0; i < x.size(); ++i) {
    for (size_t j = 0; j < x.size(); ++j) {
      if (i == j) continue;
      Vec<3> r = x[i] - x[j];
      for (int k = 0; k < 3; ++k) r[k] -= c.box[k] * std::round(r[k] / c.box[k]);
      const double dist = r.norm();
      if (dist >= kernel.support()) continue;
      const double pi = c.fluid.background_pressure / (rho[i] * rho[i]), pj = c.fluid.background_pressure / (rho[j] * rho[j]);
      const Vec<3> f = -m[j] * (pi + pj) * (kernel.dWdr(dist) / dist) * r;
      const int cls = body[i] < 0 && body[j] < 0 ? 0 : (body[i] < 0 || body[j] < 0 ? 1 : (body[i] == body[j] ? 3 : 2));
      brute[cls] -= 0.5 * m[i] * f * r.transpose() / c.box.prod();
    }
  }
  BOOST_TEST_MESSAGE("pressure trace / 3: ff " << brute[0].trace() / 3 << ", fb " << brute[1].trace() / 3 << ", bb "
                     << brute[2].trace() / 3 << ", intra " << brute[3].trace() / 3 << " (p_b 50)");
  const double scale = parts.pressure.norm();
  BOOST_TEST(parts.viscous.norm() == 0.0);
  BOOST_TEST((parts.fluid_body - brute[1]).norm() < 1e-12 * scale);
  BOOST_TEST((parts.body_body - brute[2]).norm() < 1e-12 * scale);
  BOOST_TEST((parts.intra_body - brute[3]).norm() < 1e-12 * scale);
  BOOST_TEST((parts.pressure - brute[0] - brute[1] - brute[2] - brute[3]).norm() < 1e-12 * scale);
  // Each class is there: the near pair's members see each other.
  const double tiny = 1e-6 * std::fabs(brute[0].trace());
  BOOST_TEST(brute[2].trace() < -tiny);
  BOOST_TEST(brute[1].trace() < -tiny);
  BOOST_TEST(brute[3].trace() < -tiny);
}

BOOST_AUTO_TEST_CASE(block_average_of_correlated_series) {
  // AR(1) series x_k = a x_{k-1} + noise: the standard error of the mean is
  // sigma_noise / (1 - a) / sqrt(n) for long series (here 0.2 / sqrt(n) * 5 = ...).
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  const int n = 1 << 16;
  const double a = 0.9;
  std::vector<double> x(n);
  double v = 0;
  for (int k = 0; k < n; ++k) x[k] = v = a * v + noise(rng);
  const auto r = reference::block_average(x);
  const double exact = 1.0 / (1.0 - a) / std::sqrt(double(n));
  BOOST_TEST_MESSAGE("AR(1) a = 0.9: error " << r.error << " (exact " << exact << ", naive " << r.naive_error
                     << "), block " << r.block_size << ", converged " << r.converged);
  BOOST_TEST(r.converged);
  // The estimate's own relative uncertainty at the chosen level is
  // 1/sqrt(2 (blocks - 1)), ~6% for 128 blocks; 25% is ~4 of those.
  BOOST_TEST(std::fabs(r.error / exact - 1.0) < 0.25);
  BOOST_TEST(r.naive_error < 0.5 * exact);  // the correlation is there to be found
  // Independent samples: blocking must not inflate the error.
  for (auto& y : x) y = noise(rng);
  const auto w = reference::block_average(x);
  BOOST_TEST(std::fabs(w.error * std::sqrt(double(n)) - 1.0) < 0.15);
  BOOST_CHECK_THROW(reference::block_average({1.0}), std::invalid_argument);
  BOOST_CHECK_THROW(reference::block_average({1.0, NAN}), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(intrinsic_viscosity_fit) {
  // Exact Batchelor data give k = 2.5; noisy data with known errors give k
  // within its stated error most of the time (here: a fixed sample).
  std::vector<double> phi{0, 0.015, 0.03, 0.045, 0.06, 0.075}, eta, err(phi.size(), 0.002);
  for (double p : phi) eta.push_back(1 + 2.5 * p + 6.2 * p * p);
  auto f = reference::fit_intrinsic_viscosity(phi, eta, err);
  BOOST_TEST(std::fabs(f.k - 2.5) < 1e-12);
  BOOST_TEST(f.n == 5);
  // err 0.002 at phi up to 0.075: sigma_k = 0.002 / sqrt(sum phi^2) = 0.018.
  BOOST_TEST(std::fabs(f.error - 0.002 / std::sqrt(0.015 * 0.015 + 0.03 * 0.03 + 0.045 * 0.045 + 0.06 * 0.06 +
                                                   0.075 * 0.075)) < 1e-12);
  BOOST_CHECK_THROW(reference::fit_intrinsic_viscosity({0.0}, {1.0}, {0.01}), std::invalid_argument);
  BOOST_CHECK_THROW(reference::fit_intrinsic_viscosity({0.1}, {1.0}, {0.0}), std::invalid_argument);
  BOOST_CHECK_THROW(reference::fit_intrinsic_viscosity({0.1, 0.2}, {1.0}, {0.01}), std::invalid_argument);
}
