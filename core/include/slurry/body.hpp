// Rigid bodies made of SPH particles (physics.md section 3, issue 5).
//
// A body is the set of lattice particles inside a Shape. Its members take part
// in every SPH sum like fluid particles; the scene sums their SPH forces into a
// total force and torque, and RigidBody integrates the rigid motion:
//   2D: centre X, momentum P, angle theta (accumulated, counter-clockwise
//       seen from +z), angular momentum L_z, moment of inertia I.
//   3D: centre X, momentum P, unit quaternion q (body frame -> world), world
//       angular momentum L, body frame = principal axes of the members with
//       moments I_1..I_3. The free rotation over a drift is the symplectic
//       splitting of the free rotor (Dullweber, Reich & Leimkuhler 1997, as in
//       NO_SQUISH): exact rotations about the principal axes 1, 2 by dt/2, 3 by
//       dt, 2, 1 by dt/2. It conserves L exactly, keeps q unit (renormalised
//       each drift) and the energy to O(dt^2) without drift; the gyroscopic
//       term (omega x L) of Euler's equations is in the rotor flow itself.
// Member positions are always rebuilt from the body frame: x_k = X + R r_k with
// r_k the reference offsets in the body frame, never advanced by x += v dt.
#pragma once

#include <cmath>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "vec.hpp"

namespace slurry {

class StateWriter;
class StateReader;
template <int D>
class Scene;

// Angular quantities: a scalar (the z component) in 2D, a vector in 3D.
template <int D>
using Angular = std::conditional_t<D == 2, double, Vec<3>>;

template <int D>
inline Angular<D> cross(const Vec<D>& a, const Vec<D>& b) {
  if constexpr (D == 2) {
    return a[0] * b[1] - a[1] * b[0];
  } else {
    return a.cross(b);
  }
}
// omega x r
template <int D>
inline Vec<D> cross(const Angular<D>& w, const Vec<D>& r) {
  if constexpr (D == 2) {
    return Vec<2>(-w * r[1], w * r[0]);
  } else {
    return w.cross(r);
  }
}

// A body's shape: an inside test in absolute coordinates and a bounding box.
// Analytic shapes also carry their major axis (axes[1]'s direction).
template <int D>
struct Shape {
  std::string kind;
  std::function<bool(const Vec<D>&)> inside;
  Vec<D> lo = Vec<D>::Zero(), hi = Vec<D>::Zero();
  std::optional<Vec<D>> axis;   // unit major axis; empty: the members' principal axis of least inertia
  double smallest_size = 0;     // smallest extent [m] (0: unknown), for the resolution warning
};

// Orthonormal frame e_1 = axis, e_2 from second (orthogonalised; any
// perpendicular when empty), e_3 = e_1 x e_2 in 3D; 2D: e_2 = z x e_1.
template <int D>
Mat<D> shape_frame(Vec<D> axis, std::optional<Vec<D>> second = std::nullopt);

// Ellipse / ellipsoid with FULL axis lengths, axes[0] along `axis`.
template <int D>
Shape<D> make_ellipsoid(const Vec<D>& center, const Vec<D>& axes, const Vec<D>& axis,
                        std::optional<Vec<D>> second_axis = std::nullopt);
// Rectangle / box with edge lengths, size[0] along `axis`.
template <int D>
Shape<D> make_box(const Vec<D>& center, const Vec<D>& size, const Vec<D>& axis,
                  std::optional<Vec<D>> second_axis = std::nullopt);
// inside(x) on the bounding box [lo, hi].
template <int D>
Shape<D> make_implicit(std::function<bool(const Vec<D>&)> inside, const Vec<D>& lo, const Vec<D>& hi);

template <int D>
class RigidBody {
 public:
  using Ang = Angular<D>;

  // Sets the body up from its members' (unwrapped) positions and masses: the
  // centre of mass, the inertia and the reference offsets. `major_axis`: the
  // direction reported by axis() and orientation_angle(); empty: the
  // principal axis of least inertia.
  void init(const std::vector<Vec<D>>& x, const std::vector<double>& m, std::optional<Vec<D>> major_axis);
  // Momenta of the rigid motion closest to member velocities v (least
  // squares: P = sum m v, L = sum r x m v).
  void set_momenta_from(const std::vector<Vec<D>>& v);
  void set_velocity(const Vec<D>& V) { P_ = M_ * V; }
  void set_angular_velocity(const Ang& w);

  // P += F dt, L += tau dt (a half kick is kick(F, tau, dt/2)).
  void kick(const Vec<D>& F, const Ang& tau, double dt);
  // X += V dt and the free rotation over dt.
  void drift(double dt);
  // The implicit step's corrector: X += dV dt and a rotation by dw dt, the
  // change of a drift made with V, omega when V + dV, omega + dw were the
  // velocities (first order; momenta unchanged).
  void correct_drift(const Vec<D>& dV, const Ang& dw, double dt);
  void set_momenta(const Vec<D>& P, const Ang& L) {
    P_ = P;
    L_ = L;
  }
  // The centre's new value after a wrap into the cell (Lees-Edwards remap of V).
  void set_centre(const Vec<D>& X, const Vec<D>& V) {
    X_ = X;
    P_ = M_ * V;
  }

  size_t size() const { return ref_.size(); }
  double mass() const { return M_; }
  const Vec<D>& centre() const { return X_; }
  Vec<D> velocity() const { return P_ / M_; }
  const Vec<D>& momentum() const { return P_; }
  const Ang& angular_momentum() const { return L_; }
  Ang angular_velocity() const { return angular_velocity_for(L_); }
  // omega for a given world angular momentum at the current orientation.
  Ang angular_velocity_for(const Ang& L) const;
  // The world angular momentum I omega at the current orientation.
  Ang angular_momentum_for(const Ang& w) const;
  // Mean moment of inertia (2D: I; 3D: the trace / 3).
  double mean_inertia() const;
  // Current offset R r_k of member k from the centre.
  Vec<D> offset(size_t k) const;
  // Velocity V + omega x R r_k (for given V, omega).
  Vec<D> member_velocity(size_t k, const Vec<D>& V, const Ang& w) const { return V + cross<D>(w, offset(k)); }
  double member_mass(size_t k) const { return m_[k]; }
  // Rigid-body acceleration of member k for total force F and torque tau:
  // A + alpha x r + omega x (omega x r), alpha = I^-1 (tau - omega x L).
  Vec<D> rigid_acceleration(size_t k, const Vec<D>& F, const Ang& tau) const;
  // Rotation kinetic energy 1/2 L . omega.
  double rotational_energy() const;
  // Orientation: the rotation from the initial configuration, as a unit
  // quaternion (w, x, y, z); 2D: about z by theta.
  Eigen::Quaterniond quaternion() const;
  // World direction of the major axis.
  Vec<D> axis() const;
  // Angle of the major axis projected on the x-y plane, measured from +y
  // towards +x [rad], continuous in time (physics.md section 4).
  double orientation_angle() const;
  // 2D: accumulated rotation angle (counter-clockwise) [rad].
  double angle() const { return theta_; }
  // Principal moments (3D), or {I} (2D).
  std::vector<double> principal_moments() const;
  // 3D: angular momentum in the body (principal) frame.
  Vec<3> body_angular_momentum() const;

  // Checkpoints (checkpoint.hpp): every member, bit for bit.
  void save_state(StateWriter& w) const;
  void load_state(StateReader& r);

 private:
  double M_ = 0;
  Vec<D> X_ = Vec<D>::Zero(), P_ = Vec<D>::Zero();
  Ang L_{};
  std::vector<Vec<D>> ref_;  // reference offsets in the body frame
  std::vector<double> m_;
  // 2D
  double I_ = 0, theta_ = 0;
  // 3D
  Vec<3> Ib_ = Vec<3>::Zero();                     // principal moments
  Eigen::Quaterniond q_ = Eigen::Quaterniond::Identity();   // body -> world
  Eigen::Quaterniond q0_ = Eigen::Quaterniond::Identity();  // initial q
  Vec<D> axis_body_ = Vec<D>::Zero();              // major axis in the body frame
  double phi_ = 0;                                 // tracked projected angle (3D)

  Mat<D> rotation() const;
  void track_angle();
  template <class Archive>
  void transfer_state(Archive& ar);  // checkpoint.cpp
  friend class Scene<D>;             // its checkpoint includes its bodies'
};

}  // namespace slurry
