// Fluid physics checks against exact shear flows (issue 3, verification 1, 2,
// 4, 6). Linear shear, the start-up of shear and the Taylor-Green vortex are
// exact Navier-Stokes solutions at any Reynolds number, so these checks use
// Re ~ 1 to stay cheap; the low-Re regime of the studies is covered by the
// viscous-operator tests and the studies themselves.
#define BOOST_TEST_MODULE fluid
#include <boost/test/unit_test.hpp>

#include <omp.h>

#include <cmath>
#include <numbers>

#include "shear_cells.hpp"
#include "slurry/scene.hpp"

using namespace slurry;

namespace {
constexpr double kL = 1e-3, kRate = 10.0, kEta = 1e-3, kRho = 1000.0;

template <int D>
SceneConfig<D> shear_config(int n, ViscosityModel model) {
  SceneConfig<D> c;
  c.box = Vec<D>::Constant(kL);
  c.dx = kL / n;
  c.h = c.dx;
  c.fluid.viscosity = kEta;
  c.fluid.density = kRho;
  c.fluid.viscosity_model = model;
  c.shear_rate = kRate;
  return c;
}

// Mean sigma_xy / rate over exactly one strain unit: on a lattice in shear
// adjacent rows realign every unit of strain, which modulates the stress by
// ~3% with that period (measured), so the window must be whole periods.
template <int D>
double mean_viscosity(Scene<D>& s, int samples) {
  double sum = 0;
  const double t0 = s.time(), T = 1.0 / kRate;
  s.run(t0 + T, std::nullopt, T / samples, [&] {
    if (s.time() < t0 + T - 1e-12 * T) sum += s.stress().viscous(0, 1) + s.stress().pressure(0, 1);
  });
  return sum / samples / kRate;
}
}  // namespace

BOOST_AUTO_TEST_CASE(steady_shear_viscosity) {
  // <sigma_xy>/rate = eta within 1% (the target). Measured at 20
  // particles across (2D) and 10 (3D), h = dx: stabilised +0.07% (2D), -0.05%
  // (3D); stress_tensor +0.07%; Morris -1.07% (2D), +0.29% (3D). Morris
  // misses the 1% target in 2D at this resolution: its bound is 1.5%.
  struct Case { ViscosityModel model; int dim; };
  for (auto c : {Case{ViscosityModel::stabilised, 2}, Case{ViscosityModel::stress_tensor, 2},
                 Case{ViscosityModel::morris, 2}, Case{ViscosityModel::stabilised, 3},
                 Case{ViscosityModel::morris, 3}}) {
    double eta;
    if (c.dim == 2) {
      Scene<2> s(shear_config<2>(20, c.model));
      eta = mean_viscosity(s, 40);
    } else {
      Scene<3> s(shear_config<3>(10, c.model));
      eta = mean_viscosity(s, 40);
    }
    BOOST_TEST_MESSAGE(to_string(c.model) << " " << c.dim << "D: eta/eta0 = " << eta / kEta);
    BOOST_TEST(std::fabs(eta / kEta - 1.0) < (c.model == ViscosityModel::morris ? 0.015 : 0.01));
  }
}

// Start-up of shear from rest in the Lees-Edwards cell against the sine
// series of physics.md section 2: w = u - rate (y - Ly/2) starts as the
// sawtooth and decays mode by mode, b_n = rate Ly (-1)^n / (pi n).
template <int D>
double startup_error(ViscosityModel model, int n, double t_over_tau) {
  auto c = shear_config<D>(n, model);
  c.start = SceneConfig<D>::Start::rest;
  Scene<D> s(c);
  const double nu = kEta / kRho, Ly = kL;
  const double tau = Ly * Ly / (4 * std::numbers::pi * std::numbers::pi * nu);
  s.run(t_over_tau * tau, std::nullopt, 0, nullptr);
  double err = 0;
  for (auto [y, vx] : s.velocity_profile(n)) {
    const double w = testing::startup_deviation(y, s.time(), kRate, Ly, nu);
    err = std::max(err, std::fabs(vx - (kRate * (y - Ly / 2) + w)));
  }
  return err / (kRate * Ly / 2);
}

BOOST_AUTO_TEST_CASE(startup_of_shear) {
  // Error relative to the wall speed rate Ly/2 at three times (tau = Ly^2/(4 pi^2 nu),
  // the slowest mode's decay time). The sawtooth's corner at the boundary is a
  // jump the lattice resolves over ~2h, so the error is largest early and
  // falls as the corner diffuses: measured at 20 particles across (2D) 6.4%,
  // 1.7%, 0.46% at 0.1, 0.3, 1 tau; 3D (10 across) 2.0% at 1 tau. Bounds
  // ~1.3-2x the measured values.
  const double e1 = startup_error<2>(ViscosityModel::stabilised, 20, 0.1);
  const double e2 = startup_error<2>(ViscosityModel::stabilised, 20, 0.3);
  const double e3 = startup_error<2>(ViscosityModel::stabilised, 20, 1.0);
  const double e3d = startup_error<3>(ViscosityModel::stabilised, 10, 1.0);
  BOOST_TEST_MESSAGE("start-up errors 2D: " << e1 << " " << e2 << " " << e3 << ", 3D: " << e3d);
  BOOST_TEST(e1 < 0.08);
  BOOST_TEST(e2 < 0.025);
  BOOST_TEST(e3 < 0.008);
  BOOST_TEST(e3d < 0.03);
}

// Taylor-Green vortex (2D): velocity decays as exp(-2 nu k^2 t).
struct TaylorGreen {
  double rate_error;       // measured decay rate / exact - 1
  double momentum_drift;   // |P(t) - P(0)| / (M U)
};

TaylorGreen taylor_green(int n, double background_pressure, ViscosityModel model = ViscosityModel::stabilised,
                         PressureGradient gradient = PressureGradient::symmetric) {
  SceneConfig<2> c;
  c.box = Vec<2>::Constant(kL);
  c.dx = kL / n;
  c.h = c.dx;
  c.fluid.viscosity = kEta;
  c.fluid.density = kRho;
  c.fluid.viscosity_model = model;
  c.fluid.background_pressure = background_pressure;
  c.fluid.pressure_gradient = gradient;
  const double U = 1e-3, k = 2 * std::numbers::pi / kL;
  c.start = SceneConfig<2>::Start::function;
  c.initial_velocity = [&](const Vec<2>& x) {
    return Vec<2>(U * std::sin(k * x[0]) * std::cos(k * x[1]), -U * std::cos(k * x[0]) * std::sin(k * x[1]));
  };
  Scene<2> s(c);
  const double nu = kEta / kRho, t_end = 0.5 / (2 * nu * k * k);
  const double ke0 = s.kinetic_energy();
  const Vec<2> p0 = s.total_momentum();
  s.run(t_end, std::nullopt, 0, nullptr);
  const double rate = -std::log(s.kinetic_energy() / ke0) / (2 * s.time());
  const double mass = s.particle_mass() * static_cast<double>(s.size());
  return {rate / (2 * nu * k * k) - 1, (s.total_momentum() - p0).norm() / (mass * U)};
}

BOOST_AUTO_TEST_CASE(taylor_green_decay_and_momentum) {
  // Decay-rate error at 32 particles per wavelength: measured -0.39%, bound 2%
  // (the convergence study in reports/taylor_green.md shows second order).
  // Momentum in the periodic box is conserved to round-off: every pair force
  // is antisymmetric.
  const auto tg = taylor_green(32, 0.0);
  BOOST_TEST_MESSAGE("Taylor-Green: decay-rate error " << tg.rate_error << ", momentum drift " << tg.momentum_drift);
  BOOST_TEST(std::fabs(tg.rate_error) < 0.02);
  BOOST_TEST(tg.momentum_drift < 1e-12);
}

BOOST_AUTO_TEST_CASE(background_pressure_changes_nothing) {
  // A background pressure p_b = 1% of rho0 c0^2 (c0 = 0.1 m/s here, so
  // 0.1 Pa, 100 times the vortex's dynamic pressure rho U^2). On the lattice a
  // uniform p_b exerts no force, but once the vortex has disordered the
  // particles the kernel's first-moment error turns p_b into spurious forces:
  // measured, the decay-rate error moves from -0.39% to +0.52%. Both stay
  // within the 2% tolerance above, which is what the check asks.
  const auto a = taylor_green(32, 0.0);
  const auto b = taylor_green(32, 0.1);
  BOOST_TEST_MESSAGE("Taylor-Green decay error without p_b " << a.rate_error << ", with " << b.rate_error);
  BOOST_TEST(std::fabs(b.rate_error) < 0.02);
  BOOST_TEST(std::fabs(a.rate_error - b.rate_error) < 0.015);
  BOOST_TEST(b.momentum_drift < 1e-12);
  // Steady shear with and without p_b.
  auto c = shear_config<2>(20, ViscosityModel::stabilised);
  Scene<2> s0(c);
  c.fluid.background_pressure = 0.1;
  Scene<2> s1(c);
  const double e0 = mean_viscosity(s0, 20), e1 = mean_viscosity(s1, 20);
  BOOST_TEST_MESSAGE("steady shear eta without p_b " << e0 / kEta << ", with " << e1 / kEta);
  BOOST_TEST(std::fabs(e0 - e1) / kEta < 1e-3);
}

BOOST_AUTO_TEST_CASE(jittered_lees_edwards_cell_stays_quiet) {
  // Started from a lattice jittered by 5% of dx, 20 strain units at Re 5.
  // Without particle shifting the particles disorder as they shear past each
  // other: RMS velocity relative to the imposed shear 4.4% of the wall speed,
  // closest pair 0.65 dx, and the apparent viscosity drifting up to +38% by
  // strain 20 (the dissipation of that noise; measured). With the default
  // shifting (A = 0.5) the cell re-orders. Bounds are the measured values with
  // headroom: noise (after the first strain unit) below 0.5% of the wall speed
  // (measured 0.14%), no pair closer than 0.9 dx (measured 0.905 at the start,
  // 1.0 after), eta over the last strain unit within 1% (measured -0.31%).
  // Scene::fluid_disorder (RMS h |grad C|): 2e-15 on the perfect lattice,
  // 0.060 jittered, 0.011 after strain 20 (bound: a third of the start).
  auto c = shear_config<2>(20, ViscosityModel::stabilised);
  const double ordered = Scene<2>(c).fluid_disorder();
  c.jitter = 0.05;
  Scene<2> s(c);
  const double jittered = s.fluid_disorder();
  double worst_noise = 0, closest = 1;
  const double T = 1.0 / kRate;
  s.run(19 * T, std::nullopt, T, [&] {
    if (s.time() > 1.5 * T) worst_noise = std::max(worst_noise, s.velocity_noise() / s.reference_speed());
    closest = std::min(closest, s.min_pair_distance());
  });
  const double eta = mean_viscosity(s, 20);
  BOOST_TEST_MESSAGE("jittered LE cell: worst noise " << worst_noise << " of the wall speed, closest pair "
                                                      << closest << " dx, eta/eta0 over strain 19..20 " << eta / kEta);
  BOOST_TEST_MESSAGE("fluid_disorder: perfect lattice " << ordered << ", jittered " << jittered << ", after strain 20 "
                                                         << s.fluid_disorder());
  BOOST_TEST(ordered < 1e-12);
  BOOST_TEST(jittered > 0.01);
  BOOST_TEST(s.fluid_disorder() < jittered / 3);
  BOOST_TEST(worst_noise < 0.005);
  BOOST_TEST(closest > 0.9);
  BOOST_TEST(std::fabs(eta / kEta - 1) < 0.01);
}

BOOST_AUTO_TEST_CASE(shifting_off_reproduces_the_disorder) {
  // The same cell without shifting, 10 strain units: the noise exceeds 1% of
  // the wall speed (measured 3.4% at strain 10), which is why
  // shifting is on by default, and fluid_disorder grows (0.060 to 0.090). Guards against the test above passing for a
  // reason other than the shifting.
  auto c = shear_config<2>(20, ViscosityModel::stabilised);
  c.jitter = 0.05;
  c.fluid.shifting = 0.0;
  Scene<2> s(c);
  const double T = 1.0 / kRate;
  const double jittered = s.fluid_disorder();
  s.run(10 * T, std::nullopt, 0, nullptr);
  BOOST_TEST_MESSAGE("without shifting: noise " << s.velocity_noise() / s.reference_speed() << ", fluid_disorder "
                                                << jittered << " at the start, " << s.fluid_disorder() << " at strain 10");
  BOOST_TEST(s.velocity_noise() / s.reference_speed() > 0.01);
  BOOST_TEST(s.fluid_disorder() > jittered);
}

BOOST_AUTO_TEST_CASE(renormalised_pressure_gradient) {
  // pressure_gradient = renormalised (PressureGradient): the pair virial of the
  // pressure forces is sum_i V_i (-p_i I) up to rho_j / rho_i - 1. On a
  // sheared lattice (a Lees-Edwards cell at strain 0.25, a background pressure
  // 10 times eta rate) every particle is alike, so that is exact: the
  // symmetric form's pressure xy is p_b times the lattice's pair anisotropy,
  // the renormalised one's round-off. Measured: symmetric -8.7e-3 of p_b,
  // renormalised 4e-19.
  // The same with the imex step, whose solve carries the pressure change in
  // the renormalised form too (measured: symmetric -8.7e-3, renormalised
  // 2e-18).
  for (auto integrator : {Integrator::explicit_kdk, Integrator::imex}) {
    for (auto gradient : {PressureGradient::symmetric, PressureGradient::renormalised}) {
      auto c = shear_config<2>(20, ViscosityModel::stabilised);
      c.fluid.background_pressure = 10 * kEta * kRate;
      c.fluid.pressure_gradient = gradient;
      c.integrator = integrator;
      Scene<2> s(c);
      s.run(0.25 / kRate, std::nullopt, 0, nullptr);
      const double xy = s.stress().pressure(0, 1) / c.fluid.background_pressure;
      const double mean = -s.stress().pressure.trace() / 2 / c.fluid.background_pressure;
      BOOST_TEST_MESSAGE((integrator == Integrator::imex ? "imex, " : "explicit, ")
                         << (gradient == PressureGradient::symmetric ? "symmetric" : "renormalised")
                         << ": pressure xy / p_b on the lattice at strain 0.25 " << xy << ", -tr/2 / p_b " << mean);
      if (gradient == PressureGradient::symmetric) {
        BOOST_TEST(std::fabs(xy) > 1e-4);  // guards the test: the lattice is anisotropic there
      } else {
        BOOST_TEST(std::fabs(xy) < 1e-12);
      }
    }
  }
  // Momentum conserved to round-off (each pair's force is antisymmetric) and
  // the Taylor-Green decay rate as accurate as the symmetric form's
  // (measured -0.39% symmetric; bound as taylor_green_decay_and_momentum).
  const auto tg = taylor_green(32, 0.0, ViscosityModel::stabilised, PressureGradient::renormalised);
  BOOST_TEST_MESSAGE("Taylor-Green, renormalised: decay-rate error " << tg.rate_error << ", momentum drift "
                                                                     << tg.momentum_drift);
  BOOST_TEST(std::fabs(tg.rate_error) < 0.02);
  BOOST_TEST(tg.momentum_drift < 1e-12);
  // Refused where M^-1 is not computed.
  for (auto model : {ViscosityModel::morris, ViscosityModel::central}) {
    for (auto integrator : {Integrator::explicit_kdk, Integrator::imex}) {
      auto bad = shear_config<2>(20, model);
      bad.fluid.pressure_gradient = PressureGradient::renormalised;
      bad.integrator = integrator;
      BOOST_CHECK_THROW(Scene<2>{bad}, std::invalid_argument);
    }
  }
}

BOOST_AUTO_TEST_CASE(renormalised_pressure_keeps_a_disordering_cell_viscous) {
  // The jittered Lees-Edwards cell without shifting (as above), strain 19..20:
  // with the symmetric pressure gradient its apparent viscosity drifts to
  // +30% (measured 1.334 at strain 18-19, 1.297 at 19-20; README: +38%),
  // the pressure forces' virial over the disordering particles; with the
  // renormalised one it measured 0.964 (the disordered viscous operator's own
  // deficit). Bound 6%, against the symmetric form's 30%.
  auto c = shear_config<2>(20, ViscosityModel::stabilised);
  c.jitter = 0.05;
  c.fluid.shifting = 0.0;
  c.fluid.pressure_gradient = PressureGradient::renormalised;
  Scene<2> s(c);
  s.run(19 / kRate, std::nullopt, 0, nullptr);
  const double eta = mean_viscosity(s, 20);
  BOOST_TEST_MESSAGE("jittered cell without shifting, renormalised pressure: eta/eta0 over strain 19..20 " << eta / kEta);
  BOOST_TEST(std::fabs(eta / kEta - 1) < 0.06);
}

namespace {
// Positions in the order the particles were built (the numbering changes).
template <int D>
std::vector<Vec<D>> positions_as_built(const Scene<D>& s) {
  std::vector<Vec<D>> x(s.size());
  for (size_t i = 0; i < s.size(); ++i) x[s.particle_ids()[i]] = s.positions()[i];
  return x;
}

// Half pair lists (SceneConfig::half_lists) against full ones, on a jittered
// Lees-Edwards cell with Morris viscosity and shifting (the passes that take
// half lists): they differ in the order of the pair sums only, so the
// positions after `steps` steps agree to round-off amplified by the steps
// (bound 1e-9 dx; measured below 1e-13 dx) and so does the stress. And the
// half lists' two-phase passes sum in one order for any thread count: one
// and two threads give the same bits (the cells are cut into 8 and 4
// chunks, so the two threads run chunks side by side).
template <int D>
void half_lists_match_full(int n, int steps) {
  auto c = shear_config<D>(n, ViscosityModel::morris);
  c.jitter = 0.05;
  c.h = 1.3 * c.dx;
  Scene<D> half(c);
  c.half_lists = false;
  Scene<D> full(c);
  const double dt = 0.9 * full.limits().chosen();
  c.half_lists = true;
  Scene<D> half_two(c);
  const int threads = omp_get_max_threads();
  for (int k = 0; k < steps; ++k) {
    omp_set_num_threads(1);
    full.step(dt);
    half.step(dt);
    omp_set_num_threads(2);
    half_two.step(dt);
  }
  omp_set_num_threads(threads);
  BOOST_TEST(full.mean_neighbours() == half.mean_neighbours());
  const auto xf = positions_as_built(full), xh = positions_as_built(half), x2 = positions_as_built(half_two);
  double diff = 0;
  size_t differing_bits = 0;
  for (size_t i = 0; i < xf.size(); ++i) {
    Vec<D> d = xh[i] - xf[i];
    for (int k = 0; k < D; ++k) d[k] -= c.box[k] * std::round(d[k] / c.box[k]);  // across the cell
    diff = std::max(diff, d.norm());
    differing_bits += xh[i] != x2[i];
  }
  BOOST_TEST_MESSAGE(D << "D half lists against full: positions differ by up to " << diff / c.dx << " dx after "
                       << steps << " steps");
  BOOST_TEST(diff / c.dx < 1e-9);
  BOOST_TEST(differing_bits == 0u, differing_bits << " particles differ between one and two threads");
  BOOST_TEST(std::fabs(half.fluid_disorder() - full.fluid_disorder()) < 1e-9 * full.fluid_disorder());
  const double sxy = full.stress().total()(0, 1);
  BOOST_TEST(std::fabs(half.stress().total()(0, 1) - sxy) < 1e-9 * std::fabs(sxy));
  BOOST_TEST(std::fabs(half.stress().pressure(1, 1) - full.stress().pressure(1, 1)) <
             1e-9 * std::fabs(full.stress().pressure(1, 1)) + 1e-12 * std::fabs(sxy));
}
}  // namespace

BOOST_AUTO_TEST_CASE(half_lists_match_full_lists_2d) { half_lists_match_full<2>(24, 60); }

BOOST_AUTO_TEST_CASE(half_lists_match_full_lists_3d) { half_lists_match_full<3>(14, 30); }
