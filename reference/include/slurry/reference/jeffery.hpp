// Jeffery (1922) orbits of a spheroid in simple shear: closed forms.
//
// Conventions (shared/physics.md section 4): simple shear u = gdot * y e_x.
// The angle phi of the body's symmetry axis p is measured from the gradient
// direction y towards the flow direction x: phi = 0 is the axis along y,
// phi = 90 deg the axis along the flow. With gdot > 0, phi increases.
// Aspect ratio r = a/b (symmetry semi-axis over the other one): r > 1 prolate
// (or an ellipse whose major axis is p), r < 1 oblate, r = 1 a sphere.
//
// All angles at this interface are in degrees; times in the units of 1/gdot.
// Bad arguments throw std::invalid_argument with a message naming the argument.
#pragma once

#include <array>

namespace slurry::reference {

using Vec3 = std::array<double, 3>;

// Bretherton's shape parameter lambda = (r^2 - 1) / (r^2 + 1), in (-1, 1).
double bretherton(double aspect);

// Jeffery period T = 2 pi (r + 1/r) / gdot: the time for the axis to turn
// 360 deg (an ellipse looks the same again after T/2). Needs r > 0, gdot > 0.
double jeffery_period(double aspect, double shear_rate);

// The phase psi (radians, unwrapped) of Jeffery's 2D solution at which the
// angle is phi: tan(phi) = r tan(psi), with psi = phi at every multiple of
// 90 deg, so that psi(phi) is continuous and increasing. Inverse of
// jeffery_angle_at_phase.
double jeffery_phase(double phi_deg, double aspect);
// phi (deg, unwrapped) at phase psi (radians): the continuous branch of
// atan(r tan(psi)), equal to psi at every multiple of pi/2.
double jeffery_angle_at_phase(double psi, double aspect);

// Jeffery's closed-form 2D angle (paper eq. 3), in degrees, unwrapped and
// continuous in t:  tan(phi) = r tan(gdot t / (r + 1/r) + psi0),
// psi0 = jeffery_phase(phi0_deg, r), so that phi(0) = phi0_deg (any real
// value, e.g. -30 or 400 deg). Valid for a spheroid whose axis lies in the
// flow-gradient plane (it stays there) or an elliptic cylinder, in Stokes flow.
double jeffery_angle(double t, double aspect, double shear_rate, double phi0_deg = 0.0);

// jeffery_angle and its partial derivatives with respect to the shear rate
// and the aspect ratio (at fixed t and phi0): the Jacobian of the fits.
struct JefferyAngleGrad {
  double phi_deg;
  double dphi_drate_deg;    // d phi / d gdot
  double dphi_daspect_deg;  // d phi / d r
};
JefferyAngleGrad jeffery_angle_grad(double t, double aspect, double shear_rate,
                                    double phi0_deg = 0.0);

// Projected angle of an axis p onto the flow-gradient plane,
// atan(|p_x| / |p_y|) in [0, 90] deg (Table 3's quantity). p need not be a unit
// vector; p_x = p_y = 0 (axis along the vorticity) gives 0.
double projected_angle(const Vec3& p);

// Azimuth atan2(p_x, p_y) in (-180, 180] deg (same convention as phi above).
double azimuth(const Vec3& p);

// Polar angle of p from the vorticity axis z, in [0, 180] deg.
double polar_angle(const Vec3& p);

// Jeffery's orbit constant C = tan(theta) sqrt(r^2 cos^2 phi + sin^2 phi) / r,
// theta the polar angle from z, phi = atan2(p_x, p_y). Conserved along every
// orbit; +infinity for an axis in the flow-gradient plane (theta = 90 deg).
double orbit_constant(const Vec3& p, double aspect);

// Long-time average of the projected angle along a Jeffery orbit, in deg.
// The azimuth obeys d phi/dt = gdot/2 (1 + lambda cos 2 phi) on every orbit
// (independently of the orbit constant), so this is also the time- and
// ensemble-average of any ensemble (apart from axes exactly along z), e.g.
// Table 3's theory column in the limit of infinite strain:
//   <phi> = (2/pi) I(r),  I(r) = int_0^{pi/2} atan(r tan s) ds
//         = pi^2/8 + (1/2) [ -Li2(1 - r) - Li2(-r) - ln(r) ln(1 + r) - pi^2/12 ],
// (from dI/dr = ln(r) / (r^2 - 1)), evaluated with GSL's dilogarithm.
// r = 1: 45 deg exactly; r = 1.25: 49.058 deg; r = 1.5: 52.328 deg.
double jeffery_mean_projected_angle(double aspect);

}  // namespace slurry::reference
