// The IMEX integrator (issue 7, part 3; core/src/scene_imex.cpp): implicit
// viscosity and linearised pressure, checked against exact flows, the
// explicit step, and the conservation laws, at time steps far beyond the
// explicit viscous limit.
#define BOOST_TEST_MODULE imex
#include <boost/test/unit_test.hpp>

#include <omp.h>

#include <cmath>
#include <numbers>
#include <string>
#include <tuple>

#include "shear_cells.hpp"
#include "slurry/scene.hpp"

using namespace slurry;

namespace {
constexpr double kL = 1e-3, kRate = 10.0, kRho = 1000.0;

SceneConfig<2> fluid_cell(int n, double eta) {
  SceneConfig<2> c;
  c.box = Vec<2>::Constant(kL);
  c.dx = kL / n;
  c.h = c.dx;
  c.fluid.viscosity = eta;
  c.fluid.density = kRho;
  c.shear_rate = kRate;
  c.integrator = Integrator::imex;
  return c;
}

// A periodic cell (no shear) of n^D particles at tolerance 1e-10, without
// particle shifting (the conservation and consistency checks below).
template <int D>
SceneConfig<D> periodic_imex_cell(int n) {
  SceneConfig<D> c;
  c.box = Vec<D>::Constant(kL);
  c.dx = kL / n;
  c.h = c.dx;
  c.fluid.viscosity = 1.0;
  c.fluid.density = kRho;
  c.fluid.sound_speed = 1.0;
  c.integrator = Integrator::imex;
  c.implicit_tolerance = 1e-10;
  c.fluid.shifting = 0;
  return c;
}

// Start-up of shear from rest against the sine series of physics.md section 2
// (as tests/unit/test_fluid.cpp for the explicit step), the error relative to
// the wall speed at t_over_tau slowest-mode decay times, with a fixed dt.
double startup_error(double eta, int n, double t_over_tau, double dt) {
  auto c = fluid_cell(n, eta);
  c.start = SceneConfig<2>::Start::rest;
  Scene<2> s(c);
  const double nu = eta / kRho, Ly = kL;
  const double tau = Ly * Ly / (4 * std::numbers::pi * std::numbers::pi * nu);
  s.run(t_over_tau * tau, dt, 0, nullptr);
  double err = 0;
  for (auto [y, vx] : s.velocity_profile(n)) {
    const double w = testing::startup_deviation(y, s.time(), kRate, Ly, nu);
    err = std::max(err, std::fabs(vx - (kRate * (y - Ly / 2) + w)));
  }
  return err / (kRate * Ly / 2);
}

// A disk (10 particles across, cell 4 d) started at rest in the shear;
// omega / (-rate/2) averaged over strain 0.3 .. `strain`.
struct Spin {
  double omega_ratio;
  long steps;
  double dt_over_viscous;  // the step / the explicit viscous limit
  double applications;     // viscous-operator applications per step
  double fc_force;         // |sum f^c| / sum |f^c|
};

Spin disk_spin(double re_p, double strain, Integrator integrator, double d = 1e-3,
               PressureGradient gradient = PressureGradient::symmetric) {
  auto c = testing::body_shear_cell<2>(d, 10, 4.0, kRate, kRho, re_p);
  c.integrator = integrator;
  c.fluid.pressure_gradient = gradient;
  Scene<2> s(c);
  s.add_body(make_ellipsoid<2>(0.5 * s.cell().L, Vec<2>::Constant(d), Vec<2>(0, 1)));
  s.set_body_velocity(0, Vec<2>::Zero(), 0.0);
  const double T = strain / kRate, t_avg = 0.3 / kRate;
  double sum = 0;
  long count = 0;
  const RunStats stats = s.run(T, std::nullopt, T / 200, [&] {
    if (s.time() > t_avg) {
      sum += s.body(0).angular_velocity();
      ++count;
    }
  });
  Spin out;
  out.omega_ratio = sum / count / (-0.5 * kRate);
  out.steps = stats.steps;
  out.dt_over_viscous = stats.dt_max / s.limits().viscous;
  out.applications = static_cast<double>(stats.operator_applications) / stats.steps;
  Vec<2> F = Vec<2>::Zero();
  double f_abs = 0;
  for (int i : s.body_members(0)) {
    F += s.constraint_forces()[i];
    f_abs += s.constraint_forces()[i].norm();
  }
  out.fc_force = F.norm() / f_abs;
  return out;
}
}  // namespace

BOOST_AUTO_TEST_CASE(startup_of_shear_beyond_the_viscous_limit) {
  // eta = 1 Pa s, 20 across: the explicit viscous limit is 1.0e-7 s; here
  // dt = tau / 200 = 1.27e-7 s (1.2x it: the test is of accuracy, since a
  // start-up must resolve tau whatever the integrator) and tau / 50 (4.9x).
  // Measured: 0.65% and 0.87% at 1 tau (the explicit step: 0.46%), 2.25% and
  // 3.0% at 0.3 tau (explicit 1.7%): the error is the lattice's (the
  // boundary's corner, as explicit) plus backward Euler's first-order part,
  // which grows with dt / tau. Bounds: the explicit test's at tau / 200,
  // 2x the measured at tau / 50.
  const double eta = 1.0, tau = kL * kL / (4 * std::numbers::pi * std::numbers::pi * eta / kRho);
  const double e03 = startup_error(eta, 20, 0.3, tau / 200), e1 = startup_error(eta, 20, 1.0, tau / 200);
  const double c03 = startup_error(eta, 20, 0.3, tau / 50), c1 = startup_error(eta, 20, 1.0, tau / 50);
  BOOST_TEST_MESSAGE("imex start-up errors, dt = tau/200: " << e03 << " (0.3 tau), " << e1 << " (1 tau); dt = tau/50: "
                                                            << c03 << ", " << c1);
  BOOST_TEST(e03 < 0.025);
  BOOST_TEST(e1 < 0.008);
  BOOST_TEST(c03 < 0.06);
  BOOST_TEST(c1 < 0.018);
}

BOOST_AUTO_TEST_CASE(time_step_does_not_depend_on_the_viscosity) {
  // With a given sound speed the IMEX step of a sheared lattice is the same
  // for viscosities 1000x apart (the explicit one follows 1/eta).
  double dt[2];
  const double etas[2] = {0.01, 10.0};
  for (int k = 0; k < 2; ++k) {
    auto c = fluid_cell(16, etas[k]);
    c.fluid.sound_speed = 2.0;
    Scene<2> s(c);
    dt[k] = s.run(0.005, std::nullopt, 0, nullptr).dt_max;
    BOOST_TEST_MESSAGE("eta " << etas[k] << ": imex dt " << dt[k] << " s, explicit limit "
                              << std::min(s.limits().acoustic, s.limits().viscous) << " s");
  }
  BOOST_TEST(dt[0] == dt[1]);
}

BOOST_AUTO_TEST_CASE(peculiar_advective_limit_follows_the_relative_motion) {
  // In a Lees-Edwards cell the imposed advective limit 0.25 h / v_ref falls
  // as the cell grows (v_ref = rate Ly / 2); the peculiar one sees only the
  // motion relative to the shear flow, max |v - u(y)| + rate 2h, so two cells
  // of heights L and 4 L with the same local flow get the same limit, and a
  // uniform velocity U across the flow adds U to its speed.
  const double U = 0.3 * kRate * kL;
  for (double u_y : {0.0, U}) {
    double peculiar[2], imposed[2];
    for (int k = 0; k < 2; ++k) {
      auto c = fluid_cell(16, 1.0);
      c.box = Vec<2>(kL, (k == 0 ? 1.0 : 4.0) * kL);
      c.fluid.sound_speed = 2.0;
      c.start = SceneConfig<2>::Start::function;
      const double Ly = c.box[1];
      c.initial_velocity = [Ly, u_y](const Vec<2>& x) { return Vec<2>(kRate * (x[1] - 0.5 * Ly), u_y); };
      Scene<2> s_imposed(c);
      imposed[k] = s_imposed.limits().advective;
      c.implicit_advective_speed = AdvectiveSpeed::peculiar;
      peculiar[k] = Scene<2>(c).limits().advective;
      // v_ref: the larger of rate Ly / 2 and the largest speed at the start.
      const double v_ref = std::max(0.5 * kRate * Ly, std::hypot(kRate * (0.5 * Ly - 0.5 * c.dx), u_y));
      BOOST_TEST(s_imposed.reference_speed() == v_ref, boost::test_tools::tolerance(1e-12));
      BOOST_TEST(imposed[k] == 0.25 * c.h / v_ref, boost::test_tools::tolerance(1e-12));
      BOOST_TEST(peculiar[k] == 0.25 * c.h / (u_y + kRate * 2 * c.h), boost::test_tools::tolerance(1e-9));
    }
    BOOST_TEST(peculiar[0] == peculiar[1], boost::test_tools::tolerance(1e-9));
    if (u_y == 0) BOOST_TEST(imposed[1] == 0.25 * imposed[0], boost::test_tools::tolerance(1e-12));
  }
}

BOOST_AUTO_TEST_CASE(force_limit_caps_the_correctors_move) {
  // The imex step's whole acceleration of a fluid particle is (v' - v) / dt,
  // so its corrector moves it by dt^2 a, and the force limit
  // sqrt(k h / a_max) caps that move at k h (k = implicit_force_displacement;
  // at the default 1/16 the explicit step's 0.25 sqrt(h / a_max)). A
  // jittered periodic cell gives every particle an acceleration. Measured:
  // |v' - v - dt a| up to 8e-11 m/s, the residual the solve may leave.
  for (double k : {1.0 / 16.0, 0.25}) {
    auto c = periodic_imex_cell<2>(12);
    c.jitter = 0.05;
    c.implicit_force_displacement = k;
    Scene<2> s(c);
    s.step(c.dt_safety * s.limits().chosen());
    const std::vector<Vec<2>> v0 = s.velocities();
    const double dt = c.dt_safety * s.limits().chosen();
    s.step(dt);
    double a_max = 0, worst = 0;
    for (size_t i = 0; i < s.size(); ++i) {
      const Vec<2>& a = s.accelerations()[i];
      a_max = std::max(a_max, a.norm());
      worst = std::max(worst, (s.velocities()[i] - v0[i] - dt * a).norm());
    }
    BOOST_TEST_REQUIRE(a_max > 0);
    // Up to the solve's residual: its goal is implicit_tolerance * v_ref
    // (1 m/s in a cell at rest, v_ref = 0).
    const double goal = c.implicit_tolerance * (s.reference_speed() > 0 ? s.reference_speed() : 1.0);
    BOOST_TEST(worst <= goal,
               "v' - v - dt a up to " << worst << " m/s, dt a_max " << dt * a_max << " m/s");
    BOOST_TEST(s.limits().force == std::sqrt(k * c.h / a_max), boost::test_tools::tolerance(1e-12));
  }
}

BOOST_AUTO_TEST_CASE(jittered_cell_at_high_viscosity_stays_bounded) {
  // A 5% jittered cell at eta = 10 Pa s (Re ~ 1e-5), dt ~ 2000x the
  // explicit viscous limit: the pressure noise of the jitter is damped, not
  // amplified. Measured: velocity noise 0.44% of the wall speed after 0.2
  // strain, density within 0.998 .. 1.0004 rho0, dt 600x the viscous limit.
  auto c = fluid_cell(16, 10.0);
  c.jitter = 0.05;
  Scene<2> s(c);
  std::vector<std::string> warnings;
  s.run(0.02, std::nullopt, 0, nullptr, &warnings);
  // ~600x the viscous limit: the accuracy warning (beyond 250x) is given.
  bool warned = false;
  for (const auto& w : warnings) warned = warned || w.find("x the explicit viscous limit") != std::string::npos;
  BOOST_TEST(warned);
  const double noise = s.velocity_noise() / (kRate * kL / 2);
  const auto [lo, hi] = s.density_range();
  BOOST_TEST_MESSAGE("jittered, eta 10: noise / wall speed " << noise << ", density " << lo << " .. " << hi << ", "
                                                              << s.steps() << " steps, last dt / viscous limit "
                                                              << s.last_dt() / s.limits().viscous);
  BOOST_TEST(noise < 0.01);
  BOOST_TEST(lo > 0.99);
  BOOST_TEST(hi < 1.01);
}

BOOST_AUTO_TEST_CASE(sound_from_a_jittered_start_is_diagnosed_as_the_start) {
  // studies/stability_imex.lua: at c0 = 100 m/s and eta = 1 Pa s a 5% jittered
  // lattice releases sound of ~0.2 m/s (50 v_ref) that the blow-up detection
  // stops at step 16 although dt is at the acoustic limit: the stop must say
  // that the start, not the step, is the likelier cause.
  auto c = fluid_cell(12, 1.0);
  c.jitter = 0.05;
  c.seed = 7;
  c.fluid.sound_speed = 100.0;
  Scene<2> s(c);
  const double dt = s.limits().acoustic;
  std::string what;
  try {
    s.run(200 * dt, dt, 0, nullptr);
  } catch (const SimulationError& e) {
    what = e.what();
  }
  BOOST_TEST_MESSAGE(what);
  BOOST_TEST(what.find("runaway kinetic energy") != std::string::npos);
  BOOST_TEST(what.find("more likely sound released by the initial state") != std::string::npos);
}

BOOST_AUTO_TEST_CASE(disk_spins_at_half_the_vorticity_at_tiny_reynolds) {
  // Re_p = 1e-2 (the viscosity 100x the explicit test's): a torque-free
  // disk spins at -rate/2. Measured: 1.011 of -rate/2 over strain 0.3 .. 0.6 at dt = 85x the explicit
  // viscous limit, 22.9 operator applications per step (the Laplacian preconditioner,
  // tolerance 1e-8; 29 with the diagonal one at 1e-6) (the explicit step at Re_p = 1: 0.98).
  const Spin s = disk_spin(1e-2, 0.6, Integrator::imex);
  BOOST_TEST_MESSAGE("imex disk, Re_p 1e-2: omega / (-rate/2) = " << s.omega_ratio << ", " << s.steps
                                                                  << " steps, dt / viscous limit " << s.dt_over_viscous
                                                                  << ", " << s.applications << " applications/step");
  BOOST_TEST(std::fabs(s.omega_ratio - 1.0) < 0.03);
  BOOST_TEST(s.dt_over_viscous > 50.0);
  // The constraint forces still carry no net force (round-off).
  BOOST_TEST(s.fc_force < 1e-10);
}

BOOST_AUTO_TEST_CASE(imex_agrees_with_explicit_at_moderate_reynolds) {
  // At Re_p = 1 both integrators can run; the spins agree within 1% (measured:
  // 0.981 and 0.980 of -rate/2, 800 and 200 steps).
  const Spin a = disk_spin(1.0, 0.8, Integrator::explicit_kdk), b = disk_spin(1.0, 0.8, Integrator::imex);
  BOOST_TEST_MESSAGE("Re_p 1: explicit " << a.omega_ratio << " (" << a.steps << " steps), imex " << b.omega_ratio << " ("
                                         << b.steps << " steps)");
  BOOST_TEST(std::fabs(b.omega_ratio / a.omega_ratio - 1.0) < 0.01);
  // The same with the renormalised pressure gradient, whose pressure change
  // the imex solve carries in the same form (measured: 0.9698 and 0.9686).
  const Spin ar = disk_spin(1.0, 0.8, Integrator::explicit_kdk, 1e-3, PressureGradient::renormalised),
             br = disk_spin(1.0, 0.8, Integrator::imex, 1e-3, PressureGradient::renormalised);
  BOOST_TEST_MESSAGE("Re_p 1, renormalised p: explicit " << ar.omega_ratio << " (" << ar.steps << " steps), imex "
                                                         << br.omega_ratio << " (" << br.steps << " steps)");
  BOOST_TEST(std::fabs(br.omega_ratio / ar.omega_ratio - 1.0) < 0.01);
}

BOOST_AUTO_TEST_CASE(momentum_is_conserved_with_a_body) {
  // A periodic cell (no shear) with a moving, spinning ellipse: the pair
  // forces are antisymmetric and the bodies' rows sum their members', so the
  // total momentum changes only by the solves' residuals (tolerance 1e-10
  // here; measured drift 4.8e-11 of M U over 16 steps with the incomplete
  // Laplacian factor, 7.6e-16 with the exact one it replaced in 2D, 5.7e-11
  // with the diagonal preconditioner).
  // The renormalised pressure gradient's pair forces are antisymmetric too.
  for (auto gradient : {PressureGradient::symmetric, PressureGradient::renormalised}) {
    SceneConfig<2> c = periodic_imex_cell<2>(16);  // no shifting: it moves particles with the local gradient,
                                                   // which conserves no momentum
    c.fluid.pressure_gradient = gradient;
    c.start = SceneConfig<2>::Start::function;
    c.initial_velocity = [](const Vec<2>& x) {
      return Vec<2>(0.01 * std::sin(2 * std::numbers::pi * x[1] / kL), 0.0);
    };
    Scene<2> s(c);
    s.add_body(make_ellipsoid<2>(Vec<2>(0.5 * kL, 0.5 * kL), Vec<2>(0.5 * kL, 0.3 * kL), Vec<2>(1, 1)));
    s.set_body_velocity(0, Vec<2>(0.005, -0.003), 20.0);
    s.prepare_bodies();
    const Vec<2> p0 = s.total_momentum();
    const double scale = s.particle_mass() * static_cast<double>(s.size()) * 0.01;
    s.run(2e-3, std::nullopt, 0, nullptr);
    const double drift = (s.total_momentum() - p0).norm() / scale;
    BOOST_TEST_MESSAGE((gradient == PressureGradient::symmetric ? "symmetric" : "renormalised")
                       << ": momentum drift / (M U) = " << drift << " over " << s.steps() << " steps");
    BOOST_TEST(drift < 1e-8);
  }
}

namespace {
// One imex step from a periodic cell (no shear) of viscosity eta with a
// moving, spinning body and a divergent initial flow; returns max over the
// fluid particles of |v' - v - dt a| / U, where a is the step's final
// acceleration a_p + L v' + C (v' - v), computed by the scene's own passes
// after the solve, and in *goal the solve's goal over U. The solve applies
// the operator through its precomputed pair coefficients (StabilisedIncrement
// in core/src/scene_imex.cpp): if those differed from the passes, the solve
// would converge to another system's solution and this would be of the order
// of the difference, not of the solve's tolerance.
struct ImplicitEquation {
  double residual, goal, dt_over_viscous;
  int applications;  // the last step's operator applications
};

template <int D>
ImplicitEquation implicit_equation_residual(int n, double eta, double tolerance, double acoustic_factor,
                                            PressureGradient gradient = PressureGradient::symmetric,
                                            ViscosityModel model = ViscosityModel::stabilised) {
  constexpr double U = 0.01;
  SceneConfig<D> c = periodic_imex_cell<D>(n);  // no shifting: it moves v by G dr before the solve, so v' - v
                                                 // would not be the step's
  c.fluid.viscosity = eta;
  c.fluid.pressure_gradient = gradient;
  c.fluid.viscosity_model = model;
  c.implicit_tolerance = tolerance;
  c.implicit_acoustic_factor = acoustic_factor;
  c.start = SceneConfig<D>::Start::function;
  c.initial_velocity = [](const Vec<D>& x) {
    Vec<D> v = Vec<D>::Zero();
    v[0] = U * std::sin(2 * std::numbers::pi * x[1] / kL);
    v[1] = 0.5 * U * std::sin(2 * std::numbers::pi * x[1] / kL + 0.3);  // compresses: the pressure correction acts
    return v;
  };
  Scene<D> s(c);
  Vec<D> axes = Vec<D>::Constant(0.3 * kL), axis = Vec<D>::Zero();
  axes[0] = 0.5 * kL;
  axis[0] = 1;
  axis[1] = 1;
  s.add_body(make_ellipsoid<D>(Vec<D>::Constant(0.5 * kL), axes, axis));
  Angular<D> omega{};
  if constexpr (D == 2) {
    omega = 20.0;
  } else {
    omega = Vec<3>(0, 0, 20.0);
  }
  Vec<D> V = Vec<D>::Zero();
  V[0] = 0.5 * U;
  V[1] = -0.3 * U;
  s.set_body_velocity(0, V, omega);
  s.prepare_bodies();
  const double dt = s.limits().chosen();
  for (int k = 0; k < 3; ++k) s.step(dt);  // the guess draws on the last step
  const std::vector<Vec<D>> v0 = s.velocities();
  s.step(dt);
  double worst = 0;
  for (size_t i = 0; i < v0.size(); ++i) {
    if (s.body_of()[i] >= 0) continue;
    worst = std::max(worst, (s.velocities()[i] - v0[i] - dt * s.accelerations()[i]).norm() / U);
  }
  return {worst, tolerance * s.reference_speed() / U, dt / s.limits().viscous, s.last_operator_applications()};
}
}  // namespace

BOOST_AUTO_TEST_CASE(imex_step_satisfies_its_implicit_equation) {
  // v' = v + dt (a_p + L v' + C (v' - v)) to the solve's goal, in 2D and 3D,
  // and with eta 1e5 Pa s (dt ~4e4x the viscous limit, tolerance 1e-8): the
  // solve stops on the true residual (which it gets with the accelerations
  // at v'), and the goal bounds each component of |r_i| / m_i, so |v' - v -
  // dt a| <= sqrt(D) goal (1% for the rounding of recomputing it).
  const auto e2 = implicit_equation_residual<2>(16, 1.0, 1e-10, 10.0);
  const auto e3 = implicit_equation_residual<3>(8, 1.0, 1e-10, 10.0);
  const auto stiff = implicit_equation_residual<2>(16, 1e5, 1e-8, 1000.0);
  for (const auto& [name, e, d] : {std::tuple{"2D", e2, 2}, std::tuple{"3D", e3, 3}, std::tuple{"2D stiff", stiff, 2}}) {
    BOOST_TEST_MESSAGE(name << ": implicit equation residual / U " << e.residual << ", goal / U " << e.goal << ", dt "
                            << e.dt_over_viscous << " x the viscous limit, " << e.applications << " applications");
    BOOST_TEST(e.residual <= 1.01 * std::sqrt(double(d)) * e.goal);
  }
  BOOST_TEST(e2.dt_over_viscous > 10);
  BOOST_TEST(e3.dt_over_viscous > 10);
  BOOST_TEST(stiff.dt_over_viscous > 1e4);
}

BOOST_AUTO_TEST_CASE(imex_step_satisfies_its_implicit_equation_with_the_renormalised_pressure) {
  // pressure_gradient = renormalised: the pressure change of the solve enters
  // as dp M^-T like the pressure itself, in the stabilised model's own
  // operator (StabilisedIncrement) and in the stress_tensor model's fused
  // pass, so the step satisfies v' = v + dt (a_p + L v' + C (v' - v)) with
  // the scene's renormalised passes to the solve's goal, in as many
  // applications as the symmetric form takes. The residual alone would not
  // show an operator that differs from the passes: the solve restarts from
  // the true residual (max_refinements) until it meets the goal. The count
  // does: with the symmetric form left in the operator (tried), 85 against
  // 50 applications (stabilised, 2D), 79 against 47 (3D), and 179 against 96
  // (stress_tensor, 2D); consistent, the same as the symmetric form's.
  for (auto model : {ViscosityModel::stabilised, ViscosityModel::stress_tensor}) {
    for (int d : {2, 3}) {
      if (d == 3 && model == ViscosityModel::stress_tensor) continue;
      ImplicitEquation e[2];
      for (int k = 0; k < 2; ++k) {
        const auto gradient = k == 0 ? PressureGradient::symmetric : PressureGradient::renormalised;
        e[k] = d == 2 ? implicit_equation_residual<2>(16, 1.0, 1e-10, 10.0, gradient, model)
                      : implicit_equation_residual<3>(8, 1.0, 1e-10, 10.0, gradient, model);
      }
      BOOST_TEST_MESSAGE(d << "D " << to_string(model) << ", renormalised: implicit equation residual / U "
                           << e[1].residual << ", goal / U " << e[1].goal << ", dt " << e[1].dt_over_viscous
                           << " x the viscous limit, " << e[1].applications << " applications (symmetric "
                           << e[0].applications << ")");
      BOOST_TEST(e[1].residual <= 1.01 * std::sqrt(double(d)) * e[1].goal);
      BOOST_TEST(e[1].applications <= 1.2 * e[0].applications);
    }
  }
}

BOOST_AUTO_TEST_CASE(imex_step_satisfies_its_implicit_equation_at_a_tiny_reynolds_number) {
  // studies/tiny_reynolds.lua's set-up (an ellipse 12.5 x 9 um, 3.6
  // particles across, in a 50 um cell at rate 30/s, eta 3 Pa s, rho0 1000:
  // Re_p 4e-7; dt 1000x the acoustic limit, ~7e5x the viscous one),
  // tolerance 1e-8, no shifting: after 3 steps, the 4th satisfies its
  // implicit equation to the goal as above (particles that crossed the
  // Lees-Edwards boundary left out: their v^n was remapped by the jump).
  // Before session 9 the guess's residual here was ~1e4 m/s against a goal
  // of ~1e-11 m/s, and BiCGSTAB's recursive residual reached the goal while
  // the true one stayed 4-150x above it (the full period failed at step
  // 2272).
  auto c = testing::body_shear_cell<2>(12.5e-6, 5, 4.0, 30.0, 1000.0, 3.9e-7);
  c.integrator = Integrator::imex;
  c.implicit_acoustic_factor = 1000;
  c.implicit_tolerance = 1e-8;
  c.fluid.shifting = 0;
  Scene<2> s(c);
  s.add_body(make_ellipsoid<2>(0.5 * s.cell().L, Vec<2>(12.5e-6, 9e-6), Vec<2>(0, 1)));
  s.prepare_bodies();
  for (int k = 0; k < 3; ++k) s.step(c.dt_safety * s.limits().chosen());
  const std::vector<Vec<2>> v0 = s.velocities();
  const double dt = c.dt_safety * s.limits().chosen();
  s.step(dt);
  const double U = s.reference_speed(), jump = s.cell().velocity_jump();
  double worst = 0;
  for (size_t i = 0; i < v0.size(); ++i) {
    if (s.body_of()[i] >= 0 || (s.velocities()[i] - v0[i]).norm() > 0.5 * jump) continue;
    worst = std::max(worst, (s.velocities()[i] - v0[i] - dt * s.accelerations()[i]).norm() / U);
  }
  BOOST_TEST_MESSAGE("tiny Re: implicit equation residual / U " << worst << ", goal / U " << c.implicit_tolerance
                                                               << ", dt " << dt / s.limits().viscous
                                                               << " x the viscous limit");
  BOOST_TEST(c.fluid.viscosity == 3.0, boost::test_tools::tolerance(0.01));
  BOOST_TEST(dt / s.limits().viscous > 1e5);
  BOOST_TEST(worst <= 1.01 * std::sqrt(2.0) * c.implicit_tolerance);
}

BOOST_AUTO_TEST_CASE(imex_goal_below_rounding_stops_with_a_diagnosis) {
  // A goal no double-precision solve can reach (1e-18 of v_ref): the run
  // stops with a SimulationError that says so and names the setting, not a
  // step that claims a residual it does not have.
  auto c = testing::body_shear_cell<2>(1e-3, 8, 3.0, kRate, kRho, 1e-2);
  c.integrator = Integrator::imex;
  c.implicit_tolerance = 1e-18;
  Scene<2> s(c);
  s.add_body(make_ellipsoid<2>(0.5 * s.cell().L, Vec<2>(1e-3, 0.6e-3), Vec<2>(1, 2)));
  std::string what;
  try {
    for (int k = 0; k < 5; ++k) s.step(c.dt_safety * s.limits().chosen());
  } catch (const SimulationError& e) {
    what = e.what();
  }
  BOOST_TEST_MESSAGE("goal 1e-18 v_ref: " << what);
  BOOST_TEST(what.find("implicit viscous solve did not converge") != std::string::npos);
  BOOST_TEST(what.find("implicit_tolerance") != std::string::npos);
}

BOOST_AUTO_TEST_CASE(imex_deterministic_across_thread_counts) {
  // Fixed-order sums in the solver as in the passes: one and two threads give
  // bit-identical bodies and particles.
  auto run = [](int threads) {
    const int saved = omp_get_max_threads();
    omp_set_num_threads(threads);
    auto c = testing::body_shear_cell<2>(1e-3, 8, 3.0, kRate, kRho, 1e-2);
    c.integrator = Integrator::imex;
    Scene<2> s(c);
    s.add_body(make_ellipsoid<2>(0.5 * s.cell().L, Vec<2>(1e-3, 0.6e-3), Vec<2>(1, 2)));
    for (int k = 0; k < 20; ++k) s.step(c.dt_safety * s.limits().chosen());
    omp_set_num_threads(saved);
    std::vector<double> state;
    for (size_t i = 0; i < s.size(); ++i) {
      state.push_back(s.positions()[i][0]);
      state.push_back(s.velocities()[i][1]);
    }
    state.push_back(s.body(0).angular_velocity());
    return state;
  };
  const auto a = run(1), b = run(2);
  BOOST_TEST(a.size() == b.size());
  bool same = true;
  for (size_t k = 0; k < a.size(); ++k) same = same && a[k] == b[k];
  BOOST_TEST(same);
}

namespace {
// `steps` imex steps of a body (an ellipse / a spheroid of axes d x 0.6-0.7 d)
// in a sheared cell at Re_p 1e-2 with preconditioner pc at tolerance 1e-10:
// the final particle velocities, the applications per step and v_ref.
template <int D>
struct PreconditionedSteps {
  std::vector<Vec<D>> v;
  double applications;
  double v_ref;
};

template <int D>
PreconditionedSteps<D> preconditioned_steps(ImplicitPreconditioner pc, int across, double cell, int steps,
                                            double acoustic_factor = 0, int blocks = 0, int* blocks_used = nullptr) {
  auto c = testing::body_shear_cell<D>(1e-3, across, cell, kRate, kRho, 1e-2);
  c.integrator = Integrator::imex;
  c.implicit_tolerance = 1e-10;
  c.implicit_preconditioner = pc;
  if (blocks > 0) c.implicit_preconditioner_blocks = blocks;
  if (acoustic_factor > 0) c.implicit_acoustic_factor = acoustic_factor;
  Scene<D> s(c);
  Vec<D> axes = Vec<D>::Constant(D == 2 ? 0.6e-3 : 0.7e-3), axis = Vec<D>::Zero();
  axes[0] = 1e-3;
  axis[0] = 1;
  axis[1] = 2;
  s.add_body(make_ellipsoid<D>(0.5 * s.cell().L, axes, axis));
  long applications = 0;
  for (int k = 0; k < steps; ++k) {
    s.step(c.dt_safety * s.limits().chosen());
    applications += s.last_operator_applications();
  }
  if (blocks_used) *blocks_used = s.last_preconditioner_blocks();
  return {s.velocities(), static_cast<double>(applications) / steps, kRate * s.cell().L[1] / 2};
}

template <int D>
double max_difference(const std::vector<Vec<D>>& a, const std::vector<Vec<D>>& b) {
  double diff = 0;
  for (size_t i = 0; i < a.size(); ++i) diff = std::max(diff, (a[i] - b[i]).norm());
  return diff;
}
}  // namespace

BOOST_AUTO_TEST_CASE(laplacian_preconditioner_gives_the_same_steps_in_fewer_applications) {
  // The preconditioner changes how the solve gets there, not where: with the
  // diagonal and with the nearest-neighbour Laplacian (the default), 20
  // steps of an ellipse in shear at Re_p 1e-2 (dt ~100x the explicit viscous
  // limit) end at the same state to the solve's tolerance (1e-10 v_ref here;
  // each step's velocity error is of that order, and 20 of them stay far
  // below the bound 1e-7 v_ref). Measured: difference 2.5e-10 v_ref; 81.7
  // against 32.4 operator applications per step (35.8 with the Laplacian of
  // eta alone, before it carried the pressure's bulk term). The count is deterministic
  // (not a timing): the bound asks for at least a third fewer.
  const auto a = preconditioned_steps<2>(ImplicitPreconditioner::diagonal, 10, 3.0, 20);
  const auto b = preconditioned_steps<2>(ImplicitPreconditioner::nearest_laplacian, 10, 3.0, 20);
  const double diff = max_difference<2>(a.v, b.v);
  BOOST_TEST_MESSAGE("diagonal " << a.applications << ", laplacian " << b.applications
                                 << " applications/step; max velocity difference " << diff / a.v_ref << " v_ref");
  BOOST_TEST(diff / a.v_ref < 1e-7);
  BOOST_TEST(b.applications < 0.67 * a.applications);
}

BOOST_AUTO_TEST_CASE(laplacian_preconditioner_3d_gives_the_same_steps) {
  // 3D (the incomplete factor): a spheroid in shear at Re_p 1e-2, 10 steps
  // with each preconditioner end within 1e-7 v_ref of each other. Measured:
  // 5.8e-11 v_ref; 50.1 against 33.7 applications per step (48.1 with the
  // Laplacian of eta alone; dt ~3x the pressure's relaxation time; a small, coarse
  // cell: 13^3 particles; the gain grows with the cell and with dt over the
  // viscous limit, reports/jeffery.md). The count is deterministic.
  const auto a = preconditioned_steps<3>(ImplicitPreconditioner::diagonal, 5, 2.6, 10);
  const auto b = preconditioned_steps<3>(ImplicitPreconditioner::nearest_laplacian, 5, 2.6, 10);
  const double diff = max_difference<3>(a.v, b.v);
  BOOST_TEST_MESSAGE("3D: diagonal " << a.applications << ", laplacian " << b.applications
                                     << " applications/step; max velocity difference " << diff / a.v_ref << " v_ref");
  BOOST_TEST(diff / a.v_ref < 1e-7);
  BOOST_TEST(b.applications < a.applications);
}

BOOST_AUTO_TEST_CASE(laplacian_preconditioner_3d_where_the_pressure_dominates) {
  // At 30x the acoustic limit the step is ~10x the pressure's viscous
  // relaxation time eta / (rho0 c0^2): the pressure correction's grad-div
  // (a bulk viscosity dt rho0 c0^2 ~ 10 eta) outweighs the viscous operator,
  // and a preconditioner that models the viscosity alone did worse than the
  // diagonal one (the full anisotropy configuration: 59.1 against 44.1
  // applications per step). The Laplacian's viscosity includes that bulk
  // term (scene_imex.cpp, NearestLaplacian). Measured: diagonal 77.4,
  // Laplacian with eta alone 75.4 (this check fails), with eta + dt rho0 c0^2
  // 56.8 applications per step; states within 1.0e-10 v_ref. Deterministic
  // counts.
  const auto a = preconditioned_steps<3>(ImplicitPreconditioner::diagonal, 5, 2.6, 10, 30);
  const auto b = preconditioned_steps<3>(ImplicitPreconditioner::nearest_laplacian, 5, 2.6, 10, 30);
  const double diff = max_difference<3>(a.v, b.v);
  BOOST_TEST_MESSAGE("3D, factor 30: diagonal " << a.applications << ", laplacian " << b.applications
                                                << " applications/step; max velocity difference " << diff / a.v_ref
                                                << " v_ref");
  BOOST_TEST(diff / a.v_ref < 1e-7);
  BOOST_TEST(b.applications < 0.8 * a.applications);
}

BOOST_AUTO_TEST_CASE(block_triangular_solves_give_the_same_steps) {
  // The preconditioner's triangular solves sweep slabs of the cell side by
  // side, their unknowns numbered slab by slab with separators after them
  // (implicit_preconditioner_blocks): another order of the same K, so
  // another incomplete factor, the same steps to the solve's tolerance
  // (1e-10 v_ref; 1e-7 v_ref bounds 10-20 steps' errors), and at most a few
  // more applications. The cells are large enough for the blocks asked
  // (the slabs at least 8 separators thick), which the test checks, so the
  // block sweeps do run. Measured: 2D 33.15 (2 blocks) and 32.65 (3)
  // against 32.35 applications per step, 3D at factor 30 61.6 against 59.7;
  // states within 4e-11 to 9e-11 v_ref. Deterministic counts.
  for (int blocks : {2, 3}) {
    int used1 = -1, used = -1;
    const auto a = preconditioned_steps<2>(ImplicitPreconditioner::nearest_laplacian, 10, 3.0, 20, 0, 1, &used1);
    const auto b = preconditioned_steps<2>(ImplicitPreconditioner::nearest_laplacian, 10, 3.0, 20, 0, blocks, &used);
    const double diff = max_difference<2>(a.v, b.v);
    BOOST_TEST_MESSAGE("2D, " << blocks << " blocks: " << b.applications << " applications/step against "
                              << a.applications << " in one sequence; max velocity difference " << diff / a.v_ref
                              << " v_ref");
    BOOST_TEST(used1 == 1);
    BOOST_TEST(used == blocks);
    BOOST_TEST(diff / a.v_ref < 1e-7);
    BOOST_TEST(b.applications < 1.1 * a.applications);
  }
  int used1 = -1, used = -1;
  const auto a = preconditioned_steps<3>(ImplicitPreconditioner::nearest_laplacian, 8, 3.0, 10, 30, 1, &used1);
  const auto b = preconditioned_steps<3>(ImplicitPreconditioner::nearest_laplacian, 8, 3.0, 10, 30, 2, &used);
  const double diff = max_difference<3>(a.v, b.v);
  BOOST_TEST_MESSAGE("3D, factor 30, 2 blocks: " << b.applications << " applications/step against " << a.applications
                                                 << " in one sequence; max velocity difference " << diff / a.v_ref
                                                 << " v_ref");
  BOOST_TEST(used1 == 1);
  BOOST_TEST(used == 2);
  BOOST_TEST(diff / a.v_ref < 1e-7);
  BOOST_TEST(b.applications < 1.1 * a.applications);
  // Too thin a cell for the blocks asked: fewer, never a wrong sweep.
  int thin = -1;
  preconditioned_steps<3>(ImplicitPreconditioner::nearest_laplacian, 5, 2.6, 1, 30, 4, &thin);
  BOOST_TEST(thin == 1);
}

BOOST_AUTO_TEST_CASE(imex_3d_sphere_spins) {
  // 3D: a sphere (5 across, cell 2.6 d) at Re_p = 1e-2 spins about z at
  // -rate/2; omega_x, omega_y stay zero. Measured: 1.0024 of -rate/2 over strain 0.3 .. 0.5 (200 steps,
  // 27.7 operator applications per step), |omega_x|, |omega_y| ~ 1e-9 of rate/2 (the solve's
  // tolerance: the incomplete factor is not mirror-symmetric; ~1e-15 with the diagonal one). Bound 5%.
  auto c = testing::body_shear_cell<3>(1e-3, 5, 2.6, kRate, kRho, 1e-2);
  c.integrator = Integrator::imex;
  Scene<3> s(c);
  s.add_body(make_ellipsoid<3>(0.5 * s.cell().L, Vec<3>::Constant(1e-3), Vec<3>(0, 1, 0)));
  s.set_body_velocity(0, Vec<3>::Zero(), Vec<3>::Zero());
  const double T = 0.5 / kRate;
  Vec<3> sum = Vec<3>::Zero();
  long count = 0;
  const RunStats stats = s.run(T, std::nullopt, T / 50, [&] {
    if (s.time() > 0.3 / kRate) {
      sum += s.body(0).angular_velocity();
      ++count;
    }
  });
  const Vec<3> w = sum / count / (-0.5 * kRate);
  BOOST_TEST_MESSAGE("imex sphere: omega / (-rate/2) = " << w.transpose() << " (" << s.steps() << " steps, "
                                                          << static_cast<double>(stats.operator_applications) / stats.steps
                                                          << " applications/step)");
  BOOST_TEST(std::fabs(w[2] - 1.0) < 0.05);
  BOOST_TEST(std::fabs(w[0]) < 0.01);
  BOOST_TEST(std::fabs(w[1]) < 0.01);
}
