// Fits of measured orientation series to Jeffery's 2D solution, and a period
// measured without assuming Jeffery's shape.
//
// Series: times t (strictly increasing, finite) and the angle phi in degrees,
// unwrapped (continuous, growing past 90, 180, ...) in the convention of
// jeffery.hpp (from the gradient axis y towards the flow x). Bad input throws
// std::invalid_argument naming the function and the argument.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace slurry::reference {

struct FitResult {
  double value;             // the fitted parameter (shear rate or aspect ratio)
  double error;             // its formal standard error: sqrt(s^2 (J^T J)^-1),
                            // s^2 = SSE / (n - 1); assumes independent residuals
  double rms_residual_deg;  // sqrt(SSE / n)
  int iterations;
};

// Least-squares fit of gdot in phi(t) = jeffery_angle(t, aspect, gdot, phi0_deg)
// (GSL multifit_nlinear, Levenberg-Marquardt with the analytic Jacobian),
// started from the mean rotation rate of the series. phi0_deg is the angle at
// t = 0 of the model (not fitted). At least 3 points.
FitResult fit_shear_rate(const std::vector<double>& t, const std::vector<double>& phi_deg,
                         double aspect, double phi0_deg = 0.0);

// Least-squares fit of the aspect ratio r at a fixed shear rate (fitted as
// ln r; started from both roots r and 1/r of the mean rotation rate, the
// better fit is kept).
FitResult fit_aspect(const std::vector<double>& t, const std::vector<double>& phi_deg,
                     double shear_rate, double phi0_deg = 0.0);

// Joint least-squares fit of gdot and r (both as logarithms) in
// phi(t) = jeffery_angle(t, r, gdot, phi0_deg): the mean rotation rate fixes
// gdot / (r + 1/r), how unevenly the body turns fixes r, so a uniform slow-down
// (rate) is told apart from a body that turns like a rounder or longer one
// (aspect) -- which a one-parameter fit at the nominal value of the other
// cannot do. Started from a scan of r along the series' mean rotation rate.
// Errors as in FitResult (independent residuals assumed: for a simulated
// series, whose residuals are smooth and correlated, they are a lower bound);
// `correlation` is that of the two estimates. At least 4 points; a series of
// much less than half a turn leaves the two nearly degenerate (|correlation|
// near 1, large errors).
struct OrbitFit {
  double rate, rate_error;
  double aspect, aspect_error;
  double correlation;
  double rms_residual_deg;
  int iterations;
};
OrbitFit fit_orbit(const std::vector<double>& t, const std::vector<double>& phi_deg, double phi0_deg = 0.0);

// Period from the first upward crossings of phi_ref + 90, 180, 270 and
// 360 deg (linear interpolation between the bracketing samples); the
// reference time t0 is where the series reaches phi_ref (its first time if it
// starts there; an error if it starts above phi_ref). period = t360 - t0; if
// 360 is not reached but 180 is, period = 2 (t180 - t0) (the body looks the
// same after half a turn), `from` says which. Crossing times are absolute.
struct PeriodResult {
  double t0;
  std::optional<double> t90, t180, t270, t360, period;
  std::string from;  // "t360", "t180" or "none"
};
PeriodResult fit_period(const std::vector<double>& t, const std::vector<double>& phi_deg,
                        double phi_ref_deg = 0.0);

}  // namespace slurry::reference
