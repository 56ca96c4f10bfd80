// Rigid bodies made of SPH particles (issue 5): the rigid integrator alone
// (torque-free rotation), a torque-free disk in a Lees-Edwards shear cell,
// a body carried by a uniform flow, a body crossing the Lees-Edwards boundary,
// constraint forces, determinism across thread counts and the set-up errors.
#define BOOST_TEST_MODULE bodies
#include <boost/test/unit_test.hpp>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <utility>
#include <vector>

#include "shear_cells.hpp"
#include "slurry/kernels.hpp"
#include "slurry/scene.hpp"

using namespace slurry;

namespace {
// Euler's equations for the body-frame angular momentum, dLb/dt = Lb x (Lb / I).
Vec<3> euler_rhs(const Vec<3>& Lb, const Vec<3>& I) { return Lb.cross(Lb.cwiseQuotient(I)); }

Vec<3> euler_rk4(Vec<3> Lb, const Vec<3>& I, double t, int n) {
  const double h = t / n;
  for (int k = 0; k < n; ++k) {
    const Vec<3> k1 = euler_rhs(Lb, I), k2 = euler_rhs(Lb + 0.5 * h * k1, I);
    const Vec<3> k3 = euler_rhs(Lb + 0.5 * h * k2, I), k4 = euler_rhs(Lb + h * k3, I);
    Lb += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return Lb;
}

// An asymmetric brick of 3 x 5 x 9 unit-mass points, edges along x, y, z:
// principal moments I_z < I_y < I_x, so y is the intermediate axis.
RigidBody<3> brick() {
  std::vector<Vec<3>> x;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 9; ++k) x.emplace_back(i, j, k);
  RigidBody<3> b;
  b.init(x, std::vector<double>(x.size(), 1.0), Vec<3>(0, 0, 1));
  return b;
}

// What f() throws as std::invalid_argument ("" when it throws nothing).
template <class F>
std::string invalid_argument_message(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return std::string(e.what());
  }
  return std::string();
}
}  // namespace

BOOST_AUTO_TEST_CASE(torque_free_rotation) {
  // Spin about the intermediate axis (y) with a 1e-3 perturbation: the
  // tennis-racket instability flips the body-frame L_y. dt = 0.01 / omega.
  RigidBody<3> b = brick();
  const auto I = b.principal_moments();
  BOOST_TEST(I[0] < I[1]);
  BOOST_TEST(I[1] < I[2]);
  b.set_angular_velocity(Vec<3>(1e-3, 1.0, 1e-3));
  const Vec<3> L0 = b.angular_momentum();
  const double E0 = b.rotational_energy();
  const Vec<3> Lb0 = b.body_angular_momentum();
  const double dt = 0.01;
  double min_ly = 1, max_energy_error = 0, max_l_error = 0, max_q_error = 0;
  double max_shape_error = 0;
  const double r0 = b.offset(0).norm();
  for (int s = 1; s <= 20000; ++s) {
    b.drift(dt);
    max_energy_error = std::max(max_energy_error, std::fabs(b.rotational_energy() / E0 - 1));
    max_l_error = std::max(max_l_error, (b.angular_momentum() - L0).norm() / L0.norm());
    max_q_error = std::max(max_q_error, std::fabs(b.quaternion().norm() - 1));
    max_shape_error = std::max(max_shape_error, std::fabs(b.offset(0).norm() / r0 - 1));
    min_ly = std::min(min_ly, b.body_angular_momentum()[1] / L0.norm());
    if (s == 500) {
      // Against RK4 of Euler's equations over t = 5 (before the flip): the
      // splitting is second order, measured 2.6e-5 |L| at dt = 0.01.
      const Vec<3> ref = euler_rk4(Lb0, Vec<3>(I[0], I[1], I[2]), 5.0, 50000);
      const double err = (b.body_angular_momentum() - ref).norm() / L0.norm();
      BOOST_TEST_MESSAGE("free rotor vs RK4 at t = 5: " << err);
      BOOST_TEST(err < 1e-4);
    }
  }
  BOOST_TEST_MESSAGE("free rotor over t = 200: energy error " << max_energy_error << ", |L| error " << max_l_error
                                                              << ", |q| - 1 " << max_q_error << ", min Lb_y/|L| "
                                                              << min_ly);
  // Energy: the splitting's error is bounded, O(dt^2) (measured 1.1e-5).
  BOOST_TEST(max_energy_error < 5e-5);
  // World L: conserved by each exact sub-rotation, round-off only (measured ~1e-15).
  BOOST_TEST(max_l_error < 1e-12);
  BOOST_TEST(max_q_error < 1e-12);
  BOOST_TEST(max_shape_error < 1e-12);
  // The flip: L_y reverses (to -|L| up to the perturbation).
  BOOST_TEST(min_ly < -0.99);

  // Spin about the axes of least and largest inertia is stable.
  for (int axis : {0, 2}) {
    RigidBody<3> c = brick();
    Vec<3> w = Vec<3>::Constant(1e-3);
    w[2 - axis] = 1.0;  // principal axis 0 is z (least inertia), 2 is x
    c.set_angular_velocity(w);
    const double Ln = c.angular_momentum().norm();
    double min_along = 1;
    for (int s = 0; s < 20000; ++s) {
      c.drift(dt);
      min_along = std::min(min_along, std::fabs(c.body_angular_momentum()[axis]) / Ln);
    }
    BOOST_TEST_MESSAGE("stable spin about principal axis " << axis << ": min |Lb_k|/|L| = " << min_along);
    BOOST_TEST(min_along > 0.999);
  }
}

BOOST_AUTO_TEST_CASE(rigid_body_2d_kinematics) {
  // 2D: rotation by a constant omega, orientation angle continuous (phi from
  // +y towards +x decreases for a counter-clockwise omega), shape rebuilt.
  std::vector<Vec<2>> x = {Vec<2>(0, -1), Vec<2>(0, 1), Vec<2>(0.3, 0)};
  RigidBody<2> b;
  b.init(x, {1, 1, 1}, Vec<2>(0, 1));
  b.set_angular_velocity(2.0);
  for (int s = 0; s < 1000; ++s) b.drift(0.01);
  BOOST_TEST(std::fabs(b.orientation_angle() + 20.0) < 1e-12);
  BOOST_TEST(std::fabs(b.angular_velocity() - 2.0) < 1e-14);
  BOOST_TEST(std::fabs((b.offset(1) - b.offset(0)).norm() - 2.0) < 1e-12);
}

namespace {
constexpr double kD = 1e-3, kRate = 10.0, kRho = 1000.0;

// A Lees-Edwards cell of (box_over_d * d)^2 for a disk of n particles across
// at the centre; eta sets Re_p = rate (d/2)^2 rho / eta.
SceneConfig<2> disk_cell(int n, double box_over_d, double re_p) {
  return testing::body_shear_cell<2>(kD, n, box_over_d, kRate, kRho, re_p);
}

struct Spin {
  double late_ratio = 0;  // <omega> / (-rate/2) over the late window
  double omega_ratio;  // <omega> / (-rate/2)
  double fc_force, fc_torque;  // |sum f^c| / sum |f^c|, |sum r x f^c| / sum |r| |f^c|
  long steps;
};

// Disk started at rest (omega = 0) in the shear; omega averaged over the last
// of `strain` units of strain.
Spin disk_spin(int n, double box_over_d, double re_p, double strain, double average, double shifting = 0,
               double late_from = -1) {
  auto cfg = disk_cell(n, box_over_d, re_p);
  cfg.fluid.shifting = shifting;
  Scene<2> s(cfg);
  const Vec<2> centre = 0.5 * s.cell().L;
  s.add_body(make_ellipsoid<2>(centre, Vec<2>::Constant(kD), Vec<2>(0, 1)));
  s.set_body_velocity(0, Vec<2>::Zero(), 0.0);
  const double T = strain / kRate, t_avg = T - average / kRate;
  double sum = 0, late = 0;
  long count = 0, late_count = 0;
  const double every = T / 400;
  s.run(T, std::nullopt, every, [&] {
    if (s.time() > t_avg) {
      sum += s.body(0).angular_velocity();
      ++count;
    }
    if (late_from >= 0 && s.time() * kRate >= late_from) {
      late += s.body(0).angular_velocity();
      ++late_count;
    }
  });
  Spin out;
  out.omega_ratio = sum / count / (-0.5 * kRate);
  if (late_count > 0) out.late_ratio = late / late_count / (-0.5 * kRate);
  Vec<2> F = Vec<2>::Zero();
  double T_sum = 0, f_abs = 0, t_abs = 0;
  const auto& members = s.body_members(0);
  for (size_t k = 0; k < members.size(); ++k) {
    const Vec<2>& f = s.constraint_forces()[members[k]];
    const Vec<2> r = s.body(0).offset(k);
    F += f;
    T_sum += cross<2>(r, f);
    f_abs += f.norm();
    t_abs += r.norm() * f.norm();
  }
  out.fc_force = F.norm() / f_abs;
  out.fc_torque = std::fabs(T_sum) / t_abs;
  out.steps = s.steps();
  return out;
}
}  // namespace

BOOST_AUTO_TEST_CASE(disk_spins_at_half_the_vorticity) {
  // u = rate (y - Ly/2) e_x has vorticity -rate: a torque-free disk spins at
  // omega_z = -rate/2. 10 particles across, cell 4 d, Re_p = 1, disk started
  // at rest; omega averaged over strain 0.3 .. 1.2 (after the spin-up, which
  // takes ~0.3). Measured: mean 0.995 of -rate/2 here, but omega oscillates
  // +-8% about it (lattice rows passing the body) and later falls: means over
  // strain 1.5 .. 3 of 0.84 (10 across), 0.87 (10 across, jittered lattice),
  // 0.82 (16 across), 0.88 (Re_p = 0.1, c0 lowered to 0.16 m/s); the same with
  // the stress_tensor and central operators and h = 1.3 dx, while the fluid's
  // velocity noise grows from 3% to 8% of the wall speed (the fluid lattice
  // becoming disordered around the body; see docs/bodies.md). The bound is
  // for the early window: 3% (measured 0.5%).
  const Spin s = disk_spin(10, 4.0, 1.0, 1.2, 0.9);
  BOOST_TEST_MESSAGE("disk 10 across: omega / (-rate/2) = " << s.omega_ratio << " (" << s.steps
                                                            << " steps); constraint sums " << s.fc_force << ", "
                                                            << s.fc_torque);
  BOOST_TEST(std::fabs(s.omega_ratio - 1.0) < 0.03);
  // The constraint forces hold the members on the rigid motion without a net
  // force or torque: round-off (measured 2e-17, 9e-18).
  BOOST_TEST(s.fc_force < 1e-10);
  BOOST_TEST(s.fc_torque < 1e-10);
}

BOOST_AUTO_TEST_CASE(disk_spin_with_particle_shifting) {
  // The late-time spin deficit above (0.80 of -rate/2 over strain 1.5 .. 3
  // without shifting, this configuration) is mostly the fluid lattice
  // disordering around the body: with particle shifting A = 0.5 the mean
  // over strain 1.5 .. 3 is 0.973 (measured; A = 2 gave 0.90). Bound: 6%.
  const Spin s = disk_spin(10, 4.0, 1.0, 3.0, 0.1, 0.5, 1.5);
  BOOST_TEST_MESSAGE("disk 10 across, shifting 0.5: late omega / (-rate/2) = " << s.late_ratio << " (" << s.steps
                                                                               << " steps)");
  BOOST_TEST(std::fabs(s.late_ratio - 1.0) < 0.06);
}

BOOST_AUTO_TEST_CASE(shifting_leaves_a_sheared_lattice_alone) {
  // On the perfect lattice in a Lees-Edwards cell the shifting vector
  // vanishes by symmetry: the run is the same as without it to round-off
  // (measured 3e-14 dx after 50 steps at A = 2).
  auto run = [](double A) {
    auto c = disk_cell(10, 2.0, 1.0);
    c.fluid.shifting = A;
    Scene<2> s(c);
    for (int k = 0; k < 50; ++k) s.step(0.9 * s.limits().chosen());
    return s.positions();
  };
  const auto a = run(0.0), b = run(2.0);
  double err = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    int img;
    Cell<2> cell;
    cell.L = Vec<2>::Constant(2e-3);
    err = std::max(err, cell.displacement(a[i], b[i], img).norm());
  }
  BOOST_TEST_MESSAGE("shifting on the sheared lattice: max position difference " << err / 1e-4 << " dx");
  BOOST_TEST(err < 1e-12 * 1e-4);
}

// One step of a jittered cell (5% of dx) around a disk 10 across, at rest:
// the shift of every particle in each of the given shifting modes (A = 1),
// read off the difference from the A = 0 step (the drift and the pair data it
// reads are the same, so the difference is the shift alone), and for each
// fluid particle whether a member lies within its support and the surface
// normal n_i = sum_{j in body} V_j grad_i W_ij, both from the start's state.
struct ShiftModes {
  using Near = FluidConfig::NearBodies;
  using Away = FluidConfig::AwayFromBodies;
  std::vector<std::vector<Vec<2>>> shift;  // per mode, per particle
  std::vector<int> body_of;
  std::vector<char> near;
  std::vector<Vec<2>> normal;
  explicit ShiftModes(const std::vector<std::pair<Near, Away>>& modes) {
    auto run = [](double A, Near near_mode, Away away_mode) {
      auto c = disk_cell(10, 2.0, 1.0);
      c.jitter = 0.05;
      c.seed = 3;
      c.fluid.shifting = A;
      c.fluid.shifting_near_bodies = near_mode;
      c.fluid.shifting_away_from_bodies = away_mode;
      auto s = std::make_unique<Scene<2>>(c);
      s->add_body(make_ellipsoid<2>(0.5 * s->cell().L, Vec<2>::Constant(kD), Vec<2>(0, 1)));
      s->set_body_velocity(0, Vec<2>::Zero(), 0.0);
      return s;
    };
    auto ref = run(0.0, Near::full, Away::full);
    const std::vector<Vec<2>> x0 = ref->positions();
    const std::vector<double> rho0 = ref->densities(), m = ref->masses();
    body_of = ref->body_of();
    const double dt = 0.9 * ref->limits().chosen();
    ref->step(dt);
    const Cell<2>& cell = ref->cell();
    for (const auto& [near_mode, away_mode] : modes) {
      auto s = run(1.0, near_mode, away_mode);
      s->step(dt);
      auto& d = shift.emplace_back();
      for (size_t i = 0; i < x0.size(); ++i) {
        int img;
        d.push_back(cell.displacement(s->positions()[i], ref->positions()[i], img));
      }
    }
    const CubicSpline<2> kernel(disk_cell(10, 2.0, 1.0).h);
    Cell<2> start = cell;
    start.set_time(0);
    near.assign(x0.size(), 0);
    normal.assign(x0.size(), Vec<2>::Zero());
    for (size_t i = 0; i < x0.size(); ++i) {
      if (body_of[i] >= 0) continue;
      for (size_t j = 0; j < x0.size(); ++j) {
        if (body_of[j] < 0) continue;
        int img;
        const Vec<2> d = start.displacement(x0[i], x0[j], img);
        const double r = d.norm();
        if (r >= kernel.support() || r == 0) continue;
        near[i] = 1;
        normal[i] += (m[j] / rho0[j]) * kernel.dWdr(r) / r * d;
      }
    }
  }
};

BOOST_AUTO_TEST_CASE(tangential_shifting_moves_no_fluid_towards_a_body) {
  // FluidConfig::shifting_near_bodies = tangential: a fluid particle within a
  // member's support shifts only across the body's surface normal. Measured:
  // normal part of the shift 2.1e-10 of its length (tangential; the test's n
  // is summed in another order from the start's state, the pass's from the
  // list's pair data), up to 0.999998 of it (full), 54 particles; away from
  // the body both modes shift the same, bit for bit.
  using Near = ShiftModes::Near;
  using Away = ShiftModes::Away;
  const ShiftModes r({{Near::tangential, Away::full}, {Near::full, Away::full}});
  double worst_tangential = 0, worst_full = 0, away = 0;
  int near = 0;
  for (size_t i = 0; i < r.body_of.size(); ++i) {
    if (r.body_of[i] >= 0) continue;
    if (!r.near[i]) {
      away = std::max(away, (r.shift[0][i] - r.shift[1][i]).norm());
      continue;
    }
    ++near;
    const Vec<2> nh = r.normal[i].normalized();
    const Vec<2>&tangential = r.shift[0][i], &full = r.shift[1][i];
    if (tangential.norm() > 0) worst_tangential = std::max(worst_tangential, std::fabs(tangential.dot(nh)) / tangential.norm());
    if (full.norm() > 0) worst_full = std::max(worst_full, std::fabs(full.dot(nh)) / full.norm());
  }
  BOOST_TEST_MESSAGE("tangential shifting: " << near << " fluid particles next to the body; normal part of the shift "
                                             << worst_tangential << " (tangential), " << worst_full
                                             << " (full) of its length; away from it the modes differ by " << away / 1e-4
                                             << " dx");
  BOOST_TEST(near > 20);
  BOOST_TEST(worst_tangential < 1e-9);
  BOOST_TEST(worst_full > 0.5);
  BOOST_TEST(away == 0.0);
}

BOOST_AUTO_TEST_CASE(shifting_regions_split_the_fluid_at_a_members_support) {
  // shifting_near_bodies = none shifts only the fluid with no member within
  // its support, shifting_away_from_bodies = none only the fluid with one;
  // where a region shifts, it shifts bit for bit as with the full shift.
  // Both none: nothing moves, and members never shift. Measured: 54 fluid
  // particles next to the body, 266 away, the full shift up to 0.005 dx.
  using Near = ShiftModes::Near;
  using Away = ShiftModes::Away;
  const ShiftModes r({{Near::full, Away::full}, {Near::none, Away::full}, {Near::full, Away::none}, {Near::none, Away::none}});
  int near = 0, away = 0;
  double largest = 0, off = 0, differs = 0;
  for (size_t i = 0; i < r.body_of.size(); ++i) {
    if (r.body_of[i] >= 0) {
      for (const auto& s : r.shift) off = std::max(off, s[i].norm());
      continue;
    }
    (r.near[i] ? near : away) += 1;
    const Vec<2>& full = r.shift[0][i];
    const Vec<2>& kept = r.near[i] ? r.shift[2][i] : r.shift[1][i];     // the region that shifts
    const Vec<2>& dropped = r.near[i] ? r.shift[1][i] : r.shift[2][i];  // the region that does not
    largest = std::max(largest, full.norm());
    differs = std::max(differs, (kept - full).norm());
    off = std::max({off, dropped.norm(), r.shift[3][i].norm()});
  }
  BOOST_TEST_MESSAGE("shifting regions: " << near << " fluid particles next to the body, " << away
                                          << " away; largest full shift " << largest / 1e-4 << " dx; a shifting region"
                                          << " differs from the full shift by " << differs / 1e-4
                                          << " dx, a region without shift moves " << off / 1e-4 << " dx");
  BOOST_TEST(near > 20);
  BOOST_TEST(away > 100);
  BOOST_TEST(largest > 1e-3 * 1e-4);
  BOOST_TEST(differs == 0.0);
  BOOST_TEST(off == 0.0);
}

BOOST_AUTO_TEST_CASE(body_moves_with_a_uniform_flow) {
  // Periodic box, fluid in uniform motion: a neutrally buoyant ellipse and a
  // heavier disk (density 3 rho0) move with it and do not turn. A uniform
  // translation of the lattice gives no SPH force at all, so the errors are
  // round-off (measured |V - U| / |U| ~ 1e-16, omega ~ 1e-14 1/s).
  SceneConfig<2> c;
  c.dx = 1e-4;
  c.h = c.dx;
  c.box = Vec<2>(2e-3, 2e-3);
  c.fluid.viscosity = 0.01;
  c.fluid.density = kRho;
  const Vec<2> U(0.01, 0.004);
  c.start = SceneConfig<2>::Start::function;
  c.initial_velocity = [&](const Vec<2>&) { return U; };
  Scene<2> s(c);
  s.add_body(make_ellipsoid<2>(Vec<2>(1e-3, 1e-3), Vec<2>(0.9e-3, 0.5e-3), Vec<2>(1, 1)));
  s.add_body(make_ellipsoid<2>(Vec<2>(0.4e-3, 1.7e-3), Vec<2>(0.4e-3, 0.4e-3), Vec<2>(0, 1)), 3.0 * kRho);
  const Vec<2> X0 = s.body(0).centre();
  s.run(0.05, std::nullopt, 0, nullptr);
  for (size_t b = 0; b < 2; ++b) {
    const double ev = (s.body(b).velocity() - U).norm() / U.norm();
    const double w = std::fabs(s.body(b).angular_velocity());
    BOOST_TEST_MESSAGE("uniform flow, body " << b << ": |V - U|/|U| = " << ev << ", |omega| = " << w << " 1/s");
    BOOST_TEST(ev < 1e-10);
    BOOST_TEST(w < 1e-8);
  }
  // The centre travelled U t (wrapped: 0.05 s * 0.01 m/s = 0.5 mm, inside the cell).
  BOOST_TEST((s.body(0).centre() - (X0 + s.time() * U)).norm() < 1e-12);
}

namespace {
// Lees-Edwards cell with a fluid moving up through the y boundary:
// u = rate (y - Ly/2 - U t) e_x + U e_y is an exact solution (the shear
// profile carried upwards; the x momentum lost through the boundary is the
// uniform -rate U t). The ellipse starts just below y = Ly.
struct Crossing {
  double shape_error = 0;     // max | |x_k - x_l| - |r_k - r_l| | / dx over member pairs
  double member_velocity_error = 0;  // wrapped member velocities against the rigid motion, / (rate Ly)
  double peculiar_jump = 0;   // max step change of V_x - u(Y), / (rate Ly)
  double peculiar_error = 0;  // |V_x - u(Y) + rate U t| / (rate Ly), max
  double vy_error = 0;        // |V_y - U| / U, max
  double crossed_y = 0;       // final centre y / Ly (wrapped)
  double fc_force = 0;
  std::vector<double> state;  // final body state, for the determinism check
};

Crossing le_crossing(int threads, double t_end) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(threads);
  SceneConfig<2> c;
  const int n = 10;
  c.dx = kD / n;
  c.h = c.dx;
  c.box = Vec<2>::Constant(4 * kD);
  c.fluid.density = kRho;
  c.fluid.viscosity = kRate * 0.25 * kD * kD * kRho / 1.0;  // Re_p = 1
  c.shear_rate = kRate;
  const double U = 0.02, Ly = c.box[1];
  c.start = SceneConfig<2>::Start::function;
  c.initial_velocity = [&](const Vec<2>& x) { return Vec<2>(kRate * (x[1] - Ly / 2), U); };
  Scene<2> s(c);
  s.add_body(make_ellipsoid<2>(Vec<2>(1.3 * kD, Ly - 0.15 * kD), Vec<2>(kD, 0.6 * kD), Vec<2>(1, 1)));
  s.prepare_bodies();
  const auto& members = s.body_members(0);
  std::vector<Vec<2>> ref;
  for (size_t k = 0; k < members.size(); ++k) ref.push_back(s.body(0).offset(k));
  const double jump = kRate * Ly;
  Crossing out;
  double last = std::nan("");
  auto check = [&] {
    const auto& b = s.body(0);
    const auto& x = s.positions();
    const auto& v = s.velocities();
    for (size_t k = 0; k < members.size(); ++k) {
      for (size_t l = k + 1; l < members.size(); ++l) {
        int img;
        const double dist = s.cell().displacement(x[members[k]], x[members[l]], img).norm();
        out.shape_error = std::max(out.shape_error, std::fabs(dist - (ref[k] - ref[l]).norm()) / c.dx);
      }
      // v_k - u(y_k) = V - u(Y) + omega x r_k - rate r_y e_x, whatever image k is in.
      const Vec<2> r = b.offset(k);
      Vec<2> expect = b.velocity() + cross<2>(b.angular_velocity(), r);
      expect[0] += -s.cell().shear_velocity(b.centre()[1]) - kRate * r[1];
      Vec<2> got = v[members[k]];
      got[0] -= s.cell().shear_velocity(x[members[k]][1]);
      out.member_velocity_error = std::max(out.member_velocity_error, (got - expect).norm() / jump);
    }
    const double pec = b.velocity()[0] - s.cell().shear_velocity(b.centre()[1]);
    if (!std::isnan(last)) out.peculiar_jump = std::max(out.peculiar_jump, std::fabs(pec - last) / jump);
    last = pec;
    out.peculiar_error = std::max(out.peculiar_error, std::fabs(pec + kRate * U * s.time()) / jump);
    out.vy_error = std::max(out.vy_error, std::fabs(b.velocity()[1] - U) / U);
  };
  s.run(t_end, std::nullopt, t_end / 200, check);
  out.crossed_y = s.body(0).centre()[1] / Ly;
  Vec<2> F = Vec<2>::Zero();
  double fa = 0;
  for (int i : members) {
    F += s.constraint_forces()[i];
    fa += s.constraint_forces()[i].norm();
  }
  out.fc_force = F.norm() / fa;
  const auto& b = s.body(0);
  out.state = {b.centre()[0], b.centre()[1], b.velocity()[0], b.velocity()[1], b.angle(), b.angular_velocity()};
  omp_set_num_threads(saved);
  return out;
}
}  // namespace

BOOST_AUTO_TEST_CASE(body_crosses_the_lees_edwards_boundary) {
  // The centre starts 0.15 d below y = Ly and moves up at U = 0.02 m/s; by
  // t = 0.015 s it has crossed (0.3 d) and re-entered at the bottom; the
  // ellipse (d x 0.6 d) straddles the boundary throughout.
  const Crossing r = le_crossing(omp_get_max_threads(), 0.015);
  BOOST_TEST_MESSAGE("LE crossing: final y/Ly = " << r.crossed_y << ", shape " << r.shape_error << " dx, member v "
                                                  << r.member_velocity_error << ", peculiar jump "
                                                  << r.peculiar_jump << ", peculiar error " << r.peculiar_error
                                                  << ", V_y error " << r.vy_error);
  BOOST_TEST(r.crossed_y < 0.5);  // re-entered at the bottom
  // Shape: members rebuilt from the body frame, so pair distances hold to round-off.
  BOOST_TEST(r.shape_error < 1e-9);
  // Member velocities across the boundary: the remap is exact (round-off).
  BOOST_TEST(r.member_velocity_error < 1e-12);
  // Momentum: the peculiar velocity does not jump by rate Ly at the crossing
  // (a missing remap would give 1); between samples it changes by the exact
  // solution's rate U dt_sample / (rate Ly) = 3.75e-4 (measured 3.75e-4).
  BOOST_TEST(r.peculiar_jump < 1e-3);
  // The flow is linear, so the SPH forces vanish and the body follows the
  // exact -rate U t and V_y = U to round-off (measured 1e-14, 1e-13).
  BOOST_TEST(r.peculiar_error < 1e-10);
  BOOST_TEST(r.vy_error < 1e-10);
  BOOST_TEST(r.fc_force < 1e-10);
}

BOOST_AUTO_TEST_CASE(bodies_deterministic_across_thread_counts) {
  // Fixed-order sums: one and two threads give bit-identical bodies.
  const Crossing a = le_crossing(1, 2e-3), b = le_crossing(2, 2e-3);
  for (size_t k = 0; k < a.state.size(); ++k) BOOST_TEST(a.state[k] == b.state[k]);
}

BOOST_AUTO_TEST_CASE(body_setup_errors) {
  auto cfg = [](ViscosityModel m) {
    SceneConfig<2> c;
    c.dx = 1e-4;
    c.h = c.dx;
    c.box = Vec<2>(2e-3, 2e-3);
    c.fluid.viscosity = 1;
    c.fluid.viscosity_model = m;
    c.shear_rate = 10;
    return c;
  };
  const auto disk = make_ellipsoid<2>(Vec<2>(1e-3, 1e-3), Vec<2>(6e-4, 6e-4), Vec<2>(0, 1));
  {
    Scene<2> s(cfg(ViscosityModel::morris));
    BOOST_TEST(invalid_argument_message([&] { s.add_body(disk); }).find("\"morris\" cannot be used with rigid bodies") !=
               std::string::npos);
  }
  {
    Scene<2> s(cfg(ViscosityModel::stabilised));
    BOOST_TEST(s.constraint_forces().empty());  // no body arrays without bodies
    BOOST_TEST(s.body_of().empty());
    s.add_body(disk);
    const auto other = make_ellipsoid<2>(Vec<2>(1.4e-3, 1e-3), Vec<2>(8e-4, 4e-4), Vec<2>(1, 0));
    BOOST_TEST(invalid_argument_message([&] { s.add_body(other); }).find("bodies overlap at set-up") != std::string::npos);
    BOOST_TEST(s.body_count() == 1u);
    std::vector<std::string> warnings;
    s.add_body(make_ellipsoid<2>(Vec<2>(0.3e-3, 0.3e-3), Vec<2>(2.5e-4, 2.5e-4), Vec<2>(0, 1)), std::nullopt,
               &warnings);
    BOOST_TEST(warnings.size() == 1u);
    // 0.3e-3 / 1e-4 is 2.9999999999999996: exactly 3 across, no warning.
    s.add_body(make_ellipsoid<2>(Vec<2>(1.6e-3, 0.3e-3), Vec<2>(6e-4, 0.3e-3), Vec<2>(1, 0)), std::nullopt, &warnings);
    BOOST_TEST(warnings.size() == 1u);
    s.step(1e-7);
    BOOST_TEST(invalid_argument_message([&] { s.add_body(make_ellipsoid<2>(Vec<2>(1.6e-3, 1.6e-3), Vec<2>(3e-4, 3e-4), Vec<2>(0, 1))); })
                   .find("before the first step") != std::string::npos);
  }
}

// The contact repulsion (SceneConfig::contact_range) between two disks at a
// gap of ~0.4 range (the lattice members' centres of mass), one of them across the periodic x boundary, their line of
// centres oblique: with the SPH forces of the same scene without it taken
// away, each feels contact_force (1 - gap / range) along the line of
// centres, equal and opposite; a third disk out of range feels nothing; the
// virial is -F (x) r / V and the constraint stresslets are unchanged (the
// contact force spreads over the members by mass: no first moment); the time
// step sees the spring before any pair is in range. Then the refusals.
BOOST_AUTO_TEST_CASE(contact_repulsion_between_disks) {
  auto cfg = [](double range, double force) {
    SceneConfig<2> c;
    c.dx = 1e-4;
    c.h = c.dx;
    c.box = Vec<2>(2e-3, 2e-3);
    c.fluid.viscosity = 1;
    c.shear_rate = 10;
    c.contact_range = range;
    c.contact_force = force;
    return c;
  };
  const double d = 6e-4, range = 0.5e-4, F0 = 1e-3, gap = 0.4 * range, theta = 0.3;
  const Vec<2> dir(std::cos(theta), std::sin(theta));
  const Vec<2> A(0.25e-3, 0.9e-3), B = A - (d + gap) * dir;  // B.x < 0: wrapped
  auto disk = [&](Vec<2> centre) {
    for (int k = 0; k < 2; ++k) centre[k] -= std::floor(centre[k] / 2e-3) * 2e-3;
    auto s = make_ellipsoid<2>(centre, Vec<2>::Constant(d), Vec<2>(0, 1));
    s.kind = "disk";
    return s;
  };
  Scene<2> with(cfg(range, F0)), without(cfg(0, 0));
  for (auto* s : {&with, &without}) {
    s->add_body(disk(A));
    s->add_body(disk(B));
    s->add_body(disk(Vec<2>(1.2e-3, 1.6e-3)));  // gap to the others > 0.1 mm
  }
  const auto sw = with.stress(), so = without.stress();
  // The centres are the members' centres of mass, not quite the shapes'.
  int image = 0;
  const Vec<2> r = with.cell().displacement(with.body(0).centre(), with.body(1).centre(), image);
  const double s_ab = r.norm() - d;
  BOOST_TEST(std::fabs(s_ab - gap) < 0.2 * 1e-4);
  const Vec<2> F = F0 * (1 - s_ab / range) * r / r.norm();  // on A, away from B
  const Vec<2> dA = with.body_force(0) - without.body_force(0), dB = with.body_force(1) - without.body_force(1);
  BOOST_TEST((dA - F).norm() / F0 < 1e-9);
  BOOST_TEST((dB + F).norm() / F0 < 1e-9);
  BOOST_TEST((with.body_force(2) - without.body_force(2)).norm() == 0.0);
  const Mat<2> virial = -F * r.transpose() / (4e-6);
  BOOST_TEST((sw.contacts - virial).norm() / virial.norm() < 1e-9);
  BOOST_TEST(so.contacts.norm() == 0.0);
  BOOST_TEST((sw.bodies - so.bodies).norm() / so.bodies.norm() < 1e-9);
  BOOST_TEST((sw.total() - sw.contacts - so.total()).norm() / so.total().norm() < 1e-9);
  const double m = std::min({with.body(0).mass(), with.body(1).mass(), with.body(2).mass()});
  BOOST_TEST(with.limits().force <= 0.2 * std::sqrt(0.5 * m * range / F0) * (1 + 1e-12));

  {
    Scene<2> s(cfg(range, F0));
    const auto ellipse = make_ellipsoid<2>(Vec<2>(1e-3, 1e-3), Vec<2>(6e-4, 3e-4), Vec<2>(0, 1));
    BOOST_TEST(invalid_argument_message([&] { s.add_body(ellipse); }).find("between disks and spheres only") != std::string::npos);
  }
  auto imex = cfg(range, F0);
  imex.integrator = Integrator::imex;
  BOOST_TEST(invalid_argument_message([&] { Scene<2> s(imex); }).find("not available with integrator = \"imex\"") != std::string::npos);
  BOOST_TEST(invalid_argument_message([&] { Scene<2> s(cfg(0, F0)); }).find("contact_force needs contact_range > 0") != std::string::npos);
  BOOST_TEST(invalid_argument_message([&] { Scene<2> s(cfg(range, 0)); }).find("contact_force must be > 0") != std::string::npos);
  BOOST_TEST(invalid_argument_message([&] { Scene<2> s(cfg(-1, F0)); }).find("contact_range must be >= 0") != std::string::npos);
}
