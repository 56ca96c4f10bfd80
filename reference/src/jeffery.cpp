#include "slurry/reference/jeffery.hpp"

#include <gsl/gsl_sf_dilog.h>

#include <cmath>
#include <numbers>

#include "check.hpp"

namespace slurry::reference {

namespace {
using detail::require_finite;
using detail::require_positive;
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = 180.0 / kPi;
}  // namespace

double bretherton(double aspect) {
  require_positive(aspect, "bretherton: aspect");
  const double r2 = aspect * aspect;
  return (r2 - 1.0) / (r2 + 1.0);
}

double jeffery_period(double aspect, double shear_rate) {
  require_positive(aspect, "jeffery_period: aspect");
  require_positive(shear_rate, "jeffery_period: shear_rate");
  return 2.0 * kPi * (aspect + 1.0 / aspect) / shear_rate;
}

double jeffery_phase(double phi_deg, double aspect) {
  require_finite(phi_deg, "jeffery_phase: phi");
  require_positive(aspect, "jeffery_phase: aspect");
  const double phi = phi_deg / kDeg;
  const double k = std::round(phi / kPi);
  const double x = phi - k * kPi;  // in [-pi/2, pi/2]: cos(x) >= 0
  return k * kPi + std::atan2(std::sin(x), aspect * std::cos(x));
}

double jeffery_angle_at_phase(double psi, double aspect) {
  require_finite(psi, "jeffery_angle_at_phase: psi");
  require_positive(aspect, "jeffery_angle_at_phase: aspect");
  const double k = std::round(psi / kPi);
  const double x = psi - k * kPi;
  return (k * kPi + std::atan2(aspect * std::sin(x), std::cos(x))) * kDeg;
}

double jeffery_angle(double t, double aspect, double shear_rate, double phi0_deg) {
  require_finite(t, "jeffery_angle: t");
  require_positive(aspect, "jeffery_angle: aspect");
  require_positive(shear_rate, "jeffery_angle: shear_rate");
  require_finite(phi0_deg, "jeffery_angle: phi0");
  // (the same expression as in jeffery_angle_grad: identical rounding)
  const double psi = shear_rate * t * (aspect / (aspect * aspect + 1.0)) + jeffery_phase(phi0_deg, aspect);
  return jeffery_angle_at_phase(psi, aspect);
}

JefferyAngleGrad jeffery_angle_grad(double t, double aspect, double shear_rate, double phi0_deg) {
  require_finite(t, "jeffery_angle: t");
  require_positive(aspect, "jeffery_angle: aspect");
  require_positive(shear_rate, "jeffery_angle: shear_rate");
  require_finite(phi0_deg, "jeffery_angle: phi0");
  const double r = aspect, r2 = r * r;
  const double c = r / (r2 + 1.0);                         // 1 / (r + 1/r)
  const double dc = (1.0 - r2) / ((r2 + 1.0) * (r2 + 1.0));  // dc/dr
  // Phase of phi0 and its dependence on r.
  const double phi0 = phi0_deg / kDeg;
  const double x0 = phi0 - std::round(phi0 / kPi) * kPi;
  const double s0 = std::sin(x0), c0 = std::cos(x0);
  const double dpsi0_dr = -s0 * c0 / (s0 * s0 + r2 * c0 * c0);
  const double psi = shear_rate * t * c + jeffery_phase(phi0_deg, r);
  // phi = k pi + atan2(r sin x, cos x) near psi.
  const double x = psi - std::round(psi / kPi) * kPi;
  const double sx = std::sin(x), cx = std::cos(x);
  const double den = cx * cx + r2 * sx * sx;
  const double dphi_dpsi = r / den;
  const double dphi_dr_fixed_psi = sx * cx / den;
  JefferyAngleGrad g;
  g.phi_deg = jeffery_angle_at_phase(psi, r);
  g.dphi_drate_deg = dphi_dpsi * t * c * kDeg;
  g.dphi_daspect_deg = (dphi_dr_fixed_psi + dphi_dpsi * (shear_rate * t * dc + dpsi0_dr)) * kDeg;
  return g;
}

double projected_angle(const Vec3& p) {
  return std::atan2(std::fabs(p[0]), std::fabs(p[1])) * kDeg;
}

double azimuth(const Vec3& p) { return std::atan2(p[0], p[1]) * kDeg; }

double polar_angle(const Vec3& p) {
  return std::atan2(std::hypot(p[0], p[1]), p[2]) * kDeg;
}

double orbit_constant(const Vec3& p, double aspect) {
  require_positive(aspect, "orbit_constant: aspect");
  const double rho = std::hypot(p[0], p[1]);  // |p| sin(theta)
  if (p[2] == 0.0) return rho > 0.0 ? INFINITY : 0.0;
  // tan(theta) sqrt(r^2 cos^2 phi + sin^2 phi) = sqrt(r^2 p_y^2 + p_x^2) / |p_z|
  // (sign of p_z dropped: the orbit constant is defined up to that sign).
  return std::hypot(aspect * p[1], p[0]) / std::fabs(p[2]) / aspect;
}

double jeffery_mean_projected_angle(double aspect) {
  require_positive(aspect, "jeffery_mean_projected_angle: aspect");
  const double r = aspect;
  const double I = kPi * kPi / 8.0 + 0.5 * (-gsl_sf_dilog(1.0 - r) - gsl_sf_dilog(-r) -
                                      std::log(r) * std::log1p(r) - kPi * kPi / 12.0);
  return 2.0 / kPi * I * kDeg;
}

}  // namespace slurry::reference
