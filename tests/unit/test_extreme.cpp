// Extreme cases (issue 7, part 2): each either runs with bounded error or
// stops with a diagnosis naming the violated condition. Here: a body sitting
// on the Lees-Edwards boundary (and the wrap round-off bug it exposed), heavy
// and light bodies, a crowded cell, Mach number checks. The tiny-Reynolds
// refusal is tests/lua/tiny_reynolds.lua; the long and r = 10 runs are
// studies/extreme.lua (reports/stability.md).
#define BOOST_TEST_MODULE extreme
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <numbers>
#include <string>

#include "slurry/placement.hpp"
#include "slurry/scene.hpp"

using namespace slurry;

namespace {
constexpr double kD = 1e-3, kRate = 10.0, kRho = 1000.0;

// A Lees-Edwards cell of (box_over_d * d)^2, n particles per d, Re_p = rate (d/2)^2 rho / eta.
SceneConfig<2> shear_cell(int n, double box_over_d, double re_p) {
  SceneConfig<2> c;
  c.dx = kD / n;
  c.h = c.dx;
  c.box = Vec<2>::Constant(std::round(box_over_d * n) * c.dx);
  c.fluid.density = kRho;
  c.fluid.viscosity = kRate * 0.25 * kD * kD * kRho / re_p;
  c.shear_rate = kRate;
  return c;
}

// Peculiar momentum in the Lees-Edwards frame: fluid sum m (v - u(y)) plus
// each body's P - M u(Y) (members carry the body's momentum, not their own).
Vec<2> peculiar_momentum(const Scene<2>& s) {
  Vec<2> p = Vec<2>::Zero();
  const auto& x = s.positions();
  const auto& v = s.velocities();
  for (size_t i = 0; i < x.size(); ++i) {
    if (!s.body_of().empty() && s.body_of()[i] >= 0) continue;
    Vec<2> u = v[i];
    u[0] -= s.cell().shear_velocity(x[i][1]);
    p += s.particle_mass() * u;
  }
  for (size_t b = 0; b < s.body_count(); ++b) {
    Vec<2> P = s.body(b).momentum();
    P[0] -= s.body(b).mass() * s.cell().shear_velocity(s.body(b).centre()[1]);
    p += P;
  }
  return p;
}
}  // namespace

BOOST_AUTO_TEST_CASE(wrap_just_below_the_lees_edwards_boundary) {
  // Regression: y = -1e-20 plus Ly rounds to Ly, which the final fold put at
  // y = 0 after shifting x by the offset and remapping v_x by the jump, as if
  // the point had crossed. It is at y = 0 and must keep x and v.
  Cell<2> cell;
  cell.L = Vec<2>(4e-3, 4e-3);
  cell.shear_rate = kRate;
  cell.set_time(0.0123);
  Vec<2> x(1e-3, -1e-20), v(-0.02, 0.0);
  cell.wrap(x, v);
  BOOST_TEST(x[1] >= 0.0);
  BOOST_TEST(x[1] < cell.L[1]);
  BOOST_TEST(x[0] == 1e-3);
  BOOST_TEST(v[0] == -0.02);
  // A real crossing is still remapped.
  Vec<2> y(1e-3, -1e-6), w(-0.02, 0.0);
  cell.wrap(y, w);
  BOOST_TEST(std::fabs(w[0] - (-0.02 + cell.velocity_jump())) < 1e-15);
}

BOOST_AUTO_TEST_CASE(body_on_the_lees_edwards_boundary) {
  // An ellipse (d x 0.6 d, 10 across d, cell 4 d, Re_p = 1) centred on the
  // boundary y = 0 for the whole run against the same ellipse at the cell
  // centre. Centred at y = 0 the body moves with the boundary's velocity
  // -rate Ly/2 and keeps straddling; the flow is the centred one shifted by
  // Ly/2 (a Galilean boost), on the same lattice, so the orientations agree
  // to round-off. Before the wrap fix this run blew up at step 86 (density
  // 2.0 rho0): the centre, at y ~ -1e-17, was wrapped onto y = 0 with v_x
  // remapped by the jump. Measured: orientation difference 6e-14 rad after
  // strain 2; member pair distances to 1e-14 dx.
  std::vector<double> phi[2];
  double shape_error = 0, y_drift = 0, vx_error = 0, momentum = 0;
  for (int k = 0; k < 2; ++k) {
    Scene<2> s(shear_cell(10, 4.0, 1.0));
    const double Ly = s.cell().L[1];
    const Vec<2> centre(0.5 * s.cell().L[0], k == 0 ? 0.5 * Ly : 0.0);
    s.add_body(make_ellipsoid<2>(centre, Vec<2>(kD, 0.6 * kD), Vec<2>(0, 1)));
    s.prepare_bodies();
    const auto& members = s.body_members(0);
    std::vector<Vec<2>> ref;
    for (size_t m = 0; m < members.size(); ++m) ref.push_back(s.body(0).offset(m));
    const double p_ref = s.body(0).mass() * kRate * Ly;  // the body's momentum scale (its speed jump)
    s.run(2.0 / kRate, std::nullopt, 0.1 / kRate, [&] {
      phi[k].push_back(s.body(0).orientation_angle());
      if (k == 1) {
        const double Y = s.body(0).centre()[1];
        y_drift = std::max(y_drift, std::min(Y, Ly - Y) / s.config().dx);
        vx_error = std::max(vx_error, std::fabs(s.body(0).velocity()[0] - s.cell().shear_velocity(0.0)) /
                                          (kRate * Ly));
        momentum = std::max(momentum, peculiar_momentum(s).norm() / p_ref);
        for (size_t a = 0; a < members.size(); a += 3) {
          for (size_t b = a + 1; b < members.size(); ++b) {
            int img;
            const double d = s.cell().displacement(s.positions()[members[a]], s.positions()[members[b]], img).norm();
            shape_error = std::max(shape_error, std::fabs(d - (ref[a] - ref[b]).norm()) / s.config().dx);
          }
        }
      }
    });
  }
  double dphi = 0;
  for (size_t i = 0; i < phi[0].size(); ++i) dphi = std::max(dphi, std::fabs(phi[1][i] - phi[0][i]));
  BOOST_TEST_MESSAGE("body on the LE boundary: max |phi - phi_centred| " << dphi << " rad (phi end "
                     << phi[0].back() << "), centre within " << y_drift << " dx of y = 0, |V_x - u(0)| "
                     << vx_error << " rate Ly, shape " << shape_error << " dx, peculiar momentum " << momentum
                     << " M rate Ly");
  BOOST_TEST(phi[0].size() == phi[1].size());
  BOOST_TEST(phi[0].back() > 0.5);  // it did turn (1.07 rad by strain 2)
  BOOST_TEST(dphi < 1e-9);
  BOOST_TEST(y_drift < 1e-6);        // still straddling
  // Moves with the boundary's velocity u(0) = -rate Ly/2 (measured 3e-14 rate Ly).
  BOOST_TEST(vx_error < 1e-10);
  BOOST_TEST(shape_error < 1e-9);
  // Fluid + body peculiar momentum: conserved to round-off (measured 5e-15).
  BOOST_TEST(momentum < 1e-10);
}
