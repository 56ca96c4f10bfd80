#include "slurry/body.hpp"

#include <algorithm>
#include <numbers>

namespace slurry {

template <int D>
Mat<D> shape_frame(Vec<D> axis, std::optional<Vec<D>> second) {
  const double n = axis.norm();
  if (!(n > 0) || !std::isfinite(n)) throw std::invalid_argument("shape axis must be a non-zero direction");
  axis /= n;
  Mat<D> E;
  E.col(0) = axis;
  if constexpr (D == 2) {
    E.col(1) = Vec<2>(-axis[1], axis[0]);
  } else {
    Vec<3> s;
    if (second) {
      s = *second - second->dot(axis) * axis;
      if (!(s.norm() > 1e-9 * second->norm())) {
        throw std::invalid_argument("shape second_axis must not be parallel to axis");
      }
    } else {
      // Any perpendicular: the coordinate axis least aligned with `axis`.
      int k = 0;
      axis.cwiseAbs().minCoeff(&k);
      Vec<3> e = Vec<3>::Zero();
      e[k] = 1;
      s = e - e.dot(axis) * axis;
    }
    E.col(1) = s.normalized();
    E.col(2) = axis.cross(E.col(1));
  }
  return E;
}

namespace {
template <int D>
void check_finite(const Vec<D>& v, const char* what) {
  for (int k = 0; k < D; ++k)
    if (!std::isfinite(v[k])) throw std::invalid_argument(std::string("shape ") + what + " must be finite");
}
}  // namespace

template <int D>
Shape<D> make_ellipsoid(const Vec<D>& center, const Vec<D>& axes, const Vec<D>& axis,
                        std::optional<Vec<D>> second_axis) {
  check_finite<D>(center, "center");
  for (int k = 0; k < D; ++k)
    if (!(axes[k] > 0) || !std::isfinite(axes[k])) throw std::invalid_argument("shape axes must be > 0");
  const Mat<D> E = shape_frame<D>(axis, second_axis);
  const Vec<D> half = 0.5 * axes;
  Shape<D> s;
  s.kind = D == 2 ? "ellipse" : "ellipsoid";
  s.inside = [center, E, half](const Vec<D>& p) {
    const Vec<D> u = E.transpose() * (p - center);
    return u.cwiseQuotient(half).squaredNorm() <= 1.0 + 1e-12;
  };
  for (int j = 0; j < D; ++j) {
    double e = 0;
    for (int k = 0; k < D; ++k) e += std::pow(half[k] * E(j, k), 2);
    e = std::sqrt(e);
    s.lo[j] = center[j] - e;
    s.hi[j] = center[j] + e;
  }
  s.axis = E.col(0);
  s.smallest_size = axes.minCoeff();
  return s;
}

template <int D>
Shape<D> make_box(const Vec<D>& center, const Vec<D>& size, const Vec<D>& axis, std::optional<Vec<D>> second_axis) {
  check_finite<D>(center, "center");
  for (int k = 0; k < D; ++k)
    if (!(size[k] > 0) || !std::isfinite(size[k])) throw std::invalid_argument("shape size must be > 0");
  const Mat<D> E = shape_frame<D>(axis, second_axis);
  const Vec<D> half = 0.5 * size;
  Shape<D> s;
  s.kind = D == 2 ? "rectangle" : "box";
  s.inside = [center, E, half](const Vec<D>& p) {
    const Vec<D> u = E.transpose() * (p - center);
    for (int k = 0; k < D; ++k)
      if (std::fabs(u[k]) > half[k] * (1 + 1e-12)) return false;
    return true;
  };
  for (int j = 0; j < D; ++j) {
    double e = 0;
    for (int k = 0; k < D; ++k) e += half[k] * std::fabs(E(j, k));
    s.lo[j] = center[j] - e;
    s.hi[j] = center[j] + e;
  }
  s.axis = E.col(0);
  s.smallest_size = size.minCoeff();
  return s;
}

template <int D>
Shape<D> make_implicit(std::function<bool(const Vec<D>&)> inside, const Vec<D>& lo, const Vec<D>& hi) {
  for (int k = 0; k < D; ++k) {
    if (!std::isfinite(lo[k]) || !std::isfinite(hi[k]) || !(hi[k] > lo[k])) {
      throw std::invalid_argument("implicit shape bounds must be finite with max > min in every direction");
    }
  }
  Shape<D> s;
  s.kind = "implicit";
  s.inside = std::move(inside);
  s.lo = lo;
  s.hi = hi;
  return s;
}

template <int D>
void RigidBody<D>::init(const std::vector<Vec<D>>& x, const std::vector<double>& m, std::optional<Vec<D>> major) {
  if (x.size() < 2 || x.size() != m.size()) throw std::invalid_argument("a body needs at least two particles");
  M_ = 0;
  X_ = Vec<D>::Zero();
  for (size_t k = 0; k < x.size(); ++k) {
    M_ += m[k];
    X_ += m[k] * x[k];
  }
  X_ /= M_;
  m_ = m;
  ref_.resize(x.size());
  // Inertia tensor about the centre (3D), second moment (for the axis).
  Mat<D> S = Mat<D>::Zero();
  for (size_t k = 0; k < x.size(); ++k) {
    const Vec<D> r = x[k] - X_;
    S.noalias() += m[k] * r * r.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Mat<D>> eig(S);
  // Principal axis of least inertia = largest second moment.
  const Vec<D> longest = eig.eigenvectors().col(D - 1);
  Vec<D> ax = major ? major->normalized() : longest;
  if constexpr (D == 2) {
    I_ = S.trace();
    if (!(I_ > 0)) throw std::invalid_argument("a body's moment of inertia is zero");
    for (size_t k = 0; k < x.size(); ++k) ref_[k] = x[k] - X_;
    axis_body_ = ax;
    theta_ = 0;
    L_ = 0;
  } else {
    const Mat<3> I = S.trace() * Mat<3>::Identity() - S;
    Eigen::SelfAdjointEigenSolver<Mat<3>> ie(I);
    Ib_ = ie.eigenvalues();
    if (!(Ib_.minCoeff() > 1e-9 * Ib_.maxCoeff())) {
      throw std::invalid_argument("a body's members lie on a line: its inertia tensor is singular");
    }
    Mat<3> R0 = ie.eigenvectors();
    if (R0.determinant() < 0) R0.col(2) = -R0.col(2);
    q0_ = Eigen::Quaterniond(R0);
    q0_.normalize();
    q_ = q0_;
    const Mat<3> R = q_.toRotationMatrix();
    for (size_t k = 0; k < x.size(); ++k) ref_[k] = R.transpose() * (x[k] - X_);
    axis_body_ = R.transpose() * ax;
    L_ = Vec<3>::Zero();
    phi_ = std::atan2(ax[0], ax[1]);
  }
  P_ = Vec<D>::Zero();
}

template <int D>
void RigidBody<D>::set_momenta_from(const std::vector<Vec<D>>& v) {
  P_ = Vec<D>::Zero();
  Ang L{};
  if constexpr (D == 3) L = Vec<3>::Zero();
  for (size_t k = 0; k < ref_.size(); ++k) {
    P_ += m_[k] * v[k];
    L += m_[k] * cross<D>(offset(k), v[k]);
  }
  L_ = L;
}

template <int D>
void RigidBody<D>::set_angular_velocity(const Ang& w) {
  L_ = angular_momentum_for(w);
}

template <int D>
typename RigidBody<D>::Ang RigidBody<D>::angular_momentum_for(const Ang& w) const {
  if constexpr (D == 2) {
    return I_ * w;
  } else {
    const Mat<3> R = q_.toRotationMatrix();
    return R * Ib_.cwiseProduct(R.transpose() * w);
  }
}

template <int D>
double RigidBody<D>::mean_inertia() const {
  if constexpr (D == 2) {
    return I_;
  } else {
    return Ib_.sum() / 3.0;
  }
}

template <int D>
Mat<D> RigidBody<D>::rotation() const {
  if constexpr (D == 2) {
    const double c = std::cos(theta_), s = std::sin(theta_);
    Mat<2> R;
    R << c, -s, s, c;
    return R;
  } else {
    return q_.toRotationMatrix();
  }
}

template <int D>
Vec<D> RigidBody<D>::offset(size_t k) const {
  if constexpr (D == 2) {
    const double c = std::cos(theta_), s = std::sin(theta_);
    const Vec<2>& r = ref_[k];
    return Vec<2>(c * r[0] - s * r[1], s * r[0] + c * r[1]);
  } else {
    return q_ * ref_[k];
  }
}

template <int D>
typename RigidBody<D>::Ang RigidBody<D>::angular_velocity_for(const Ang& L) const {
  if constexpr (D == 2) {
    return L / I_;
  } else {
    const Mat<3> R = q_.toRotationMatrix();
    return R * (R.transpose() * L).cwiseQuotient(Ib_);
  }
}

template <int D>
void RigidBody<D>::kick(const Vec<D>& F, const Ang& tau, double dt) {
  P_ += dt * F;
  L_ += dt * tau;
}

template <int D>
void RigidBody<D>::drift(double dt) {
  X_ += (dt / M_) * P_;
  if constexpr (D == 2) {
    theta_ += dt * L_ / I_;
  } else {
    // Free rotor splitting in the body frame: rotating the body by phi about
    // principal axis k turns the body-frame angular momentum by -phi.
    Vec<3> Lb = q_.conjugate() * L_;
    auto rotate = [&](int k, double h) {
      const double phi = h * Lb[k] / Ib_[k];
      const Eigen::AngleAxisd r(phi, Vec<3>::Unit(k));
      Lb = r.inverse() * Lb;
      q_ = q_ * Eigen::Quaterniond(r);
    };
    rotate(0, 0.5 * dt);
    rotate(1, 0.5 * dt);
    rotate(2, dt);
    rotate(1, 0.5 * dt);
    rotate(0, 0.5 * dt);
    q_.normalize();
    track_angle();
  }
}

template <int D>
void RigidBody<D>::correct_drift(const Vec<D>& dV, const Ang& dw, double dt) {
  X_ += dt * dV;
  if constexpr (D == 2) {
    theta_ += dt * dw;
  } else {
    const double angle = dt * dw.norm();
    if (angle > 0) {
      q_ = Eigen::Quaterniond(Eigen::AngleAxisd(angle, dw.normalized())) * q_;
      q_.normalize();
      track_angle();
    }
  }
}

template <int D>
void RigidBody<D>::track_angle() {
  if constexpr (D == 3) {
    const Vec<3> p = q_ * axis_body_;
    if (std::hypot(p[0], p[1]) < 1e-12) return;  // along z: the projection has no direction
    const double a = std::atan2(p[0], p[1]);
    const double two_pi = 2 * std::numbers::pi;
    phi_ = a + two_pi * std::round((phi_ - a) / two_pi);
  }
}

template <int D>
Vec<D> RigidBody<D>::rigid_acceleration(size_t k, const Vec<D>& F, const Ang& tau) const {
  const Vec<D> r = offset(k);
  const Ang w = angular_velocity();
  Ang alpha;
  if constexpr (D == 2) {
    alpha = tau / I_;
  } else {
    alpha = angular_velocity_for(tau - w.cross(L_));
  }
  return F / M_ + cross<D>(alpha, r) + cross<D>(w, cross<D>(w, r));
}

template <int D>
double RigidBody<D>::rotational_energy() const {
  if constexpr (D == 2) {
    return 0.5 * L_ * L_ / I_;
  } else {
    const Vec<3> Lb = q_.conjugate() * L_;
    return 0.5 * Lb.dot(Lb.cwiseQuotient(Ib_));
  }
}

template <int D>
Eigen::Quaterniond RigidBody<D>::quaternion() const {
  if constexpr (D == 2) {
    return Eigen::Quaterniond(Eigen::AngleAxisd(theta_, Vec<3>::UnitZ()));
  } else {
    return q_ * q0_.conjugate();
  }
}

template <int D>
Vec<D> RigidBody<D>::axis() const {
  return rotation() * axis_body_;
}

template <int D>
double RigidBody<D>::orientation_angle() const {
  if constexpr (D == 2) {
    // A counter-clockwise rotation turns the axis from +y towards -x.
    return std::atan2(axis_body_[0], axis_body_[1]) - theta_;
  } else {
    return phi_;
  }
}

template <int D>
std::vector<double> RigidBody<D>::principal_moments() const {
  if constexpr (D == 2) {
    return {I_};
  } else {
    return {Ib_[0], Ib_[1], Ib_[2]};
  }
}

template <int D>
Vec<3> RigidBody<D>::body_angular_momentum() const {
  if constexpr (D == 2) {
    return Vec<3>(0, 0, L_);
  } else {
    return q_.conjugate() * L_;
  }
}

template Mat<2> shape_frame<2>(Vec<2>, std::optional<Vec<2>>);
template Mat<3> shape_frame<3>(Vec<3>, std::optional<Vec<3>>);
template Shape<2> make_ellipsoid<2>(const Vec<2>&, const Vec<2>&, const Vec<2>&, std::optional<Vec<2>>);
template Shape<3> make_ellipsoid<3>(const Vec<3>&, const Vec<3>&, const Vec<3>&, std::optional<Vec<3>>);
template Shape<2> make_box<2>(const Vec<2>&, const Vec<2>&, const Vec<2>&, std::optional<Vec<2>>);
template Shape<3> make_box<3>(const Vec<3>&, const Vec<3>&, const Vec<3>&, std::optional<Vec<3>>);
template Shape<2> make_implicit<2>(std::function<bool(const Vec<2>&)>, const Vec<2>&, const Vec<2>&);
template Shape<3> make_implicit<3>(std::function<bool(const Vec<3>&)>, const Vec<3>&, const Vec<3>&);
template class RigidBody<2>;
template class RigidBody<3>;

}  // namespace slurry
