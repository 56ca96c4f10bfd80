// Viscous operator checks on a lattice and on a jittered lattice, every model
// (issue 3, verification 5):
//  - a rigid rotation gives zero viscous force and zero viscous stress
//    (Morris is expected to fail the stress part: that is why scenes with
//    bodies refuse it, physics.md section 7);
//  - a linear shear gives zero viscous force and the stress eta * rate;
//  - the operator applied to a sine field matches eta lap v.
#define BOOST_TEST_MODULE operators
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <numbers>

#include "slurry/scene.hpp"

using namespace slurry;

namespace {
constexpr ViscosityModel kModels[] = {ViscosityModel::stabilised, ViscosityModel::stress_tensor,
                                      ViscosityModel::central, ViscosityModel::morris};

template <int D>
SceneConfig<D> base_config(ViscosityModel model, double jitter, double h_over_dx = 1.0) {
  SceneConfig<D> c;
  c.box = Vec<D>::Ones();
  c.dx = D == 2 ? 1.0 / 40 : 1.0 / 20;
  c.h = h_over_dx * c.dx;
  c.fluid.viscosity = 1.0;
  c.fluid.density = 1.0;
  // A vanishing sound speed switches the pressure force off, so the
  // accelerations below are the viscous operator alone.
  c.fluid.sound_speed = 1e-9;
  c.fluid.viscosity_model = model;
  c.jitter = jitter;
  c.seed = 42;
  return c;
}

template <int D>
bool interior(const Vec<D>& x, double margin) {
  for (int k = 0; k < D; ++k)
    if (x[k] < margin || x[k] > 1.0 - margin) return false;
  return true;
}

template <int D>
void rigid_rotation(ViscosityModel model, double jitter) {
  auto c = base_config<D>(model, jitter);
  const double omega = 2.0;
  const Vec<D> centre = Vec<D>::Constant(0.5);
  c.start = SceneConfig<D>::Start::function;
  c.initial_velocity = [&](const Vec<D>& x) {
    Vec<D> v = Vec<D>::Zero();
    v[0] = -omega * (x[1] - centre[1]);
    v[1] = omega * (x[0] - centre[0]);
    return v;
  };
  Scene<D> s(c);
  s.stress();  // fills the per-particle virial
  // Scale of a viscous acceleration from a velocity difference omega h over h^2.
  const double scale = c.fluid.viscosity * omega / (c.fluid.density * c.h);
  const double vscale = c.fluid.viscosity * omega * std::pow(c.dx, D);  // eta omega V_i
  const double margin = 3 * 2 * c.h + 2 * c.dx;  // neighbours of neighbours are interior
  double amax = 0, vmax = 0;
  for (size_t i = 0; i < s.size(); ++i) {
    if (!interior<D>(s.positions()[i], margin)) continue;
    amax = std::max(amax, s.accelerations()[i].norm());
    vmax = std::max(vmax, s.particle_viscous_virial()[i].norm());
  }
  BOOST_TEST_MESSAGE(to_string(model) << " D=" << D << " jitter=" << jitter << ": rotation |a|/scale = "
                                      << amax / scale << ", |virial|/scale = " << vmax / vscale);
  // Round-off level for the exact operators (1e-9: sums of O(1e3) terms of size ~scale).
  if (model == ViscosityModel::morris) {
    // Morris: zero force on the lattice only by its symmetry (measured 0.2
    // scale at 5% jitter), and a stress for any arrangement (measured 1.4):
    // eta grad v is not symmetric. The known defect, asserted.
    if (jitter == 0) BOOST_TEST(amax / scale < 1e-9);
    BOOST_TEST(vmax / vscale > 0.1);
  } else {
    BOOST_TEST(amax / scale < 1e-9);
    BOOST_TEST(vmax / vscale < 1e-9);
  }
}

template <int D>
void linear_shear(ViscosityModel model, double jitter, double stress_tol, double force_tol) {
  auto c = base_config<D>(model, jitter);
  const double rate = 3.0;
  c.shear_rate = rate;
  c.start = SceneConfig<D>::Start::shear;
  Scene<D> s(c);
  const auto st = s.stress();
  const double scale = c.fluid.viscosity * rate / (c.fluid.density * c.h);
  double amax = 0;
  for (size_t i = 0; i < s.size(); ++i) amax = std::max(amax, s.accelerations()[i].norm());
  const double eta_apparent = st.viscous(0, 1) / rate;
  BOOST_TEST_MESSAGE(to_string(model) << " D=" << D << " jitter=" << jitter << ": shear |a|/scale = " << amax / scale
                                      << ", eta_xy/eta = " << eta_apparent / c.fluid.viscosity);
  BOOST_TEST(amax / scale < force_tol);
  BOOST_TEST(std::fabs(eta_apparent / c.fluid.viscosity - 1.0) < stress_tol);
}

template <int D>
double sine_laplacian_error(ViscosityModel model, double h_over_dx) {
  auto c = base_config<D>(model, 0.0, h_over_dx);
  const double k = 2 * std::numbers::pi, U = 1.0;
  c.start = SceneConfig<D>::Start::function;
  c.initial_velocity = [&](const Vec<D>& x) {
    Vec<D> v = Vec<D>::Zero();
    v[0] = U * std::sin(k * x[1]);
    return v;
  };
  Scene<D> s(c);
  const double nu = c.fluid.viscosity / c.fluid.density;
  double err = 0;
  for (size_t i = 0; i < s.size(); ++i) {
    Vec<D> exact = Vec<D>::Zero();
    exact[0] = -nu * k * k * U * std::sin(k * s.positions()[i][1]);
    err = std::max(err, (s.accelerations()[i] - exact).norm());
  }
  return err / (nu * k * k * U);
}
}  // namespace

BOOST_AUTO_TEST_CASE(rigid_rotation_2d) {
  for (auto m : kModels) {
    rigid_rotation<2>(m, 0.0);
    rigid_rotation<2>(m, 0.05);
  }
}

BOOST_AUTO_TEST_CASE(rigid_rotation_3d) {
  for (auto m : kModels) rigid_rotation<3>(m, 0.05);
}

BOOST_AUTO_TEST_CASE(linear_shear_lattice) {
  // On the perfect lattice the force vanishes by symmetry (round-off). The
  // stress models' virial is T itself up to the lattice's kernel-sum error
  // sum V_j W_ij - 1 = 8.6e-4 (2D) at h = dx: tolerance 0.2%. Morris: 0.5%
  // (measured 0.30%). Central at h = dx reproduces only 66% of eta (the
  // shear stress passes only through the 4 diagonal neighbours); its
  // tolerance states that measured defect, it is not a target.
  linear_shear<2>(ViscosityModel::stabilised, 0.0, 2e-3, 1e-9);
  linear_shear<2>(ViscosityModel::stress_tensor, 0.0, 2e-3, 1e-9);
  linear_shear<2>(ViscosityModel::morris, 0.0, 5e-3, 1e-9);
  linear_shear<2>(ViscosityModel::central, 0.0, 0.36, 1e-9);
  linear_shear<3>(ViscosityModel::stabilised, 0.0, 2e-3, 1e-9);
  linear_shear<3>(ViscosityModel::morris, 0.0, 2e-2, 1e-9);  // measured 1.28% (lattice sums)
}

BOOST_AUTO_TEST_CASE(linear_shear_jittered) {
  // 5% jitter: the renormalised stress forms keep eta to 1% (measured 0.20%
  // in 2D, 0.15% in 3D). The force is no longer zero by symmetry: the kernel's
  // first moment sum_j V_j grad W_ij is no longer zero on a disordered
  // arrangement (test_kernels: up to 0.1/dx), and the uniform stress then
  // pushes particles back towards order; measured 0.27 (2D) and 0.28 (3D)
  // of the scale eta rate/(rho h), bound 0.4.
  linear_shear<2>(ViscosityModel::stabilised, 0.05, 1e-2, 0.4);
  linear_shear<2>(ViscosityModel::stress_tensor, 0.05, 1e-2, 0.4);
  linear_shear<3>(ViscosityModel::stabilised, 0.05, 1e-2, 0.4);
}

BOOST_AUTO_TEST_CASE(sine_laplacian) {
  // eta lap v for v_x = sin(2 pi y), 40 particles per wavelength (2D).
  // Measured maximum errors (h = dx, 1.3 dx): stabilised 0.41%, 0.55%;
  // stress_tensor 0.82%, 1.3%; Morris 0.18%, 0.35%; central 34%, 14% (its
  // shear coefficient at small neighbour counts, as in linear_shear_lattice).
  // Bound 5% for the consistent operators; the central bound records its defect.
  for (auto m : kModels) {
    const double e2 = sine_laplacian_error<2>(m, 1.0);
    const double e13 = sine_laplacian_error<2>(m, 1.3);
    BOOST_TEST_MESSAGE(to_string(m) << " sine lap error 2D h=dx " << e2 << ", h=1.3dx " << e13);
    const double bound = m == ViscosityModel::central ? 0.5 : 0.05;
    BOOST_TEST(e2 < bound);
    BOOST_TEST(e13 < bound);
  }
}

namespace {
// The stabilised operator's dissipation of a shear wave v = e sin(k . x)
// (e normal to k, one wavelength across the unit cell along an axis or a
// lattice diagonal, N particles per edge, h = dx, the lattice) over the exact
// nu |k|^2 <|v|^2> per mass: sum_i m_i v_i . a_i / (-nu |k|^2 <|v|^2> sum_i m_i).
template <int D>
double shear_wave_dissipation(double alpha, int N, bool diagonal) {
  auto c = base_config<D>(ViscosityModel::stabilised, 0.0);
  c.dx = 1.0 / N;
  c.h = c.dx;
  c.fluid.stabilisation = alpha;
  const double k = 2 * std::numbers::pi;
  auto field = [&](const Vec<D>& x) {
    Vec<D> v = Vec<D>::Zero();
    if (diagonal) {
      v[0] = std::sin(k * (x[0] + x[1])) / std::sqrt(2.0);
      v[1] = -v[0];
    } else {
      v[0] = std::sin(k * x[1]);
    }
    return v;
  };
  c.start = SceneConfig<D>::Start::function;
  c.initial_velocity = field;
  Scene<D> s(c);
  // Per unit mass (the masses carry the lattice's kernel-sum error, which the
  // renormalised accelerations do not see).
  double power = 0, mass = 0;
  for (size_t i = 0; i < s.size(); ++i) {
    power += s.masses()[i] * field(s.positions()[i]).dot(s.accelerations()[i]);
    mass += s.masses()[i];
  }
  const double k2 = (diagonal ? 2 : 1) * k * k;
  return power / (-c.fluid.viscosity / c.fluid.density * k2 * 0.5 * mass);
}

template <int D>
void short_wave_dissipation(int N, double axis_lo, double axis_hi, double diag_lo, double diag_hi) {
  double r[2][3];
  for (int diag = 0; diag < 2; ++diag)
    for (int a = 0; a < 3; ++a) r[diag][a] = shear_wave_dissipation<D>(a, N, diag == 1);
  // alpha = 0 is the plain stress form, two passes of the renormalised
  // gradient; at h = dx only neighbours one spacing away in y differ in
  // sin(k y), so each pass is the central difference sin(k dx) / dx whatever
  // the kernel's weights: the dissipation is exactly sinc^2(k dx) of the exact.
  const double kdx = 2 * std::numbers::pi / N, sinc2 = std::pow(std::sin(kdx) / kdx, 2);
  BOOST_TEST(std::fabs(r[0][0] - sinc2) < 1e-6);
  // The damping enters linearly: R(alpha) = R(0) + alpha (R(1) - R(0)).
  for (int diag = 0; diag < 2; ++diag) BOOST_TEST(std::fabs(r[diag][2] - 2 * r[diag][1] + r[diag][0]) < 1e-9);
  const double axis = (1 - r[0][0]) / (r[0][1] - r[0][0]), diag = (1 - r[1][0]) / (r[1][1] - r[1][0]);
  BOOST_TEST_MESSAGE("D=" << D << " N=" << N << ": dissipation / exact along an axis " << r[0][0] << ", " << r[0][1]
                          << ", " << r[0][2] << " and along the diagonal " << r[1][0] << ", " << r[1][1] << ", "
                          << r[1][2] << " at stabilisation 0, 1, 2; exact at " << axis << " and " << diag);
  BOOST_TEST(axis > axis_lo);
  BOOST_TEST(axis < axis_hi);
  BOOST_TEST(diag > diag_lo);
  BOOST_TEST(diag < diag_hi);
}
}  // namespace

BOOST_AUTO_TEST_CASE(stabilisation_sets_the_short_wave_dissipation) {
  // What the stabilised model's damping strength does to a resolved flow:
  // the stress form alone under-dissipates a shear wave by the two passes'
  // sinc^2(k dx) (-3.2% at 20 per wavelength in 2D); the damping adds
  // dissipation in proportion to its strength, and the strength that makes
  // the wave's dissipation exact depends on the wave's direction on the
  // lattice. Measured (h = dx, cubic spline): 2D, 20 per wavelength: 2.03
  // along an axis, 1.18 along the diagonal; 3D, 16 per wavelength: 1.89 and
  // 1.07 (Wendland C2: 2.49 along an axis in 2D; h = 1.3 dx: 1.68 and 1.35;
  // h = 1.5 dx, nearly isotropic: 1.57 and 1.45, at 40 per wavelength). No one
  // strength cancels the leading dispersion error in every direction, so a
  // result at a finite resolution moves with it (reports/batchelor.md,
  // reports/jeffery.md: the stabilisation sweeps), an O(dx^2 k^2) error of
  // the resolved flow. The bands (+-0.15 around the measured values) hold the
  // finding: the default 1 is the diagonal's value, about half the axis's.
  short_wave_dissipation<2>(20, 1.88, 2.18, 1.03, 1.33);
  short_wave_dissipation<3>(16, 1.74, 2.04, 0.92, 1.22);
}
