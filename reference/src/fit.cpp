#include "slurry/reference/fit.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_vector.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "check.hpp"
#include "slurry/reference/jeffery.hpp"

namespace slurry::reference {

namespace {

using detail::bad;
using detail::num;
using detail::require_finite;
using detail::require_positive;
constexpr double kDeg = 180.0 / std::numbers::pi;

// The model's parameters, gdot and r, are fitted as q = ln(value) (positive by
// construction, and r and 1/r are equally far from r = 1). A fit varies gdot,
// r or both; what it does not vary is held at `rate` or `aspect`.
struct Problem {
  const std::vector<double>* t;
  const std::vector<double>* y;
  double rate, aspect, phi0_deg;
  bool fit_rate, fit_aspect;

  size_t p() const { return static_cast<size_t>(fit_rate) + static_cast<size_t>(fit_aspect); }
  // (gdot, r) at q = (ln gdot if fitted, then ln r if fitted); false if q is out of range.
  bool values(const double* q, double& g, double& r) const {
    for (size_t k = 0; k < p(); ++k) {
      if (!std::isfinite(q[k]) || std::fabs(q[k]) > 50.0) return false;
    }
    g = fit_rate ? std::exp(q[0]) : rate;
    r = fit_aspect ? std::exp(q[fit_rate ? 1 : 0]) : aspect;
    return true;
  }
  JefferyAngleGrad model(double tt, double g, double r) const { return jeffery_angle_grad(tt, r, g, phi0_deg); }
};

double sse(const Problem& pb, const double* q) {
  double g, r;
  if (!pb.values(q, g, r)) return INFINITY;
  double s = 0.0;
  for (size_t i = 0; i < pb.t->size(); ++i) {
    const double d = pb.model((*pb.t)[i], g, r).phi_deg - (*pb.y)[i];
    s += d * d;
  }
  return s;
}

int residuals(const gsl_vector* x, void* data, gsl_vector* f) {
  const auto* pb = static_cast<const Problem*>(data);
  double g, r;
  if (!pb->values(gsl_vector_const_ptr(x, 0), g, r)) return GSL_EDOM;
  for (size_t i = 0; i < pb->t->size(); ++i) {
    gsl_vector_set(f, i, pb->model((*pb->t)[i], g, r).phi_deg - (*pb->y)[i]);
  }
  return GSL_SUCCESS;
}

int jacobian(const gsl_vector* x, void* data, gsl_matrix* J) {
  const auto* pb = static_cast<const Problem*>(data);
  double g, r;
  if (!pb->values(gsl_vector_const_ptr(x, 0), g, r)) return GSL_EDOM;
  for (size_t i = 0; i < pb->t->size(); ++i) {
    const auto d = pb->model((*pb->t)[i], g, r);
    size_t k = 0;  // d/dq = v d/dv
    if (pb->fit_rate) gsl_matrix_set(J, i, k++, g * d.dphi_drate_deg);
    if (pb->fit_aspect) gsl_matrix_set(J, i, k, r * d.dphi_daspect_deg);
  }
  return GSL_SUCCESS;
}

// Restores GSL's error handler (which would abort) when leaving the scope.
struct GslQuiet {
  gsl_error_handler_t* old = gsl_set_error_handler_off();
  ~GslQuiet() { gsl_set_error_handler(old); }
};

struct Solution {
  std::vector<double> value, error;  // per fitted parameter, in Problem's order
  double correlation = 0.0;          // of the two fitted ln-parameters (p = 2)
  double rms_residual_deg = 0.0;
  int iterations = 0;
};

// Levenberg-Marquardt from q0 (p = 1 or 2); throws if it does not converge.
Solution solve(const Problem& pb, const std::vector<double>& q0, const std::string& fn) {
  const size_t n = pb.t->size(), p = pb.p();
  GslQuiet quiet;
  gsl_multifit_nlinear_fdf fdf;
  fdf.f = residuals;
  fdf.df = jacobian;
  fdf.fvv = nullptr;
  fdf.n = n;
  fdf.p = p;
  fdf.params = const_cast<Problem*>(&pb);
  gsl_multifit_nlinear_parameters params = gsl_multifit_nlinear_default_parameters();
  gsl_multifit_nlinear_workspace* w =
      gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &params, n, p);
  if (!w) throw std::runtime_error(fn + ": cannot allocate the GSL fit workspace");
  gsl_vector* x = gsl_vector_alloc(p);
  gsl_matrix* covar = gsl_matrix_alloc(p, p);
  for (size_t k = 0; k < p; ++k) gsl_vector_set(x, k, q0[k]);
  int info = 0;
  int status = gsl_multifit_nlinear_init(x, &fdf, w);
  if (status == GSL_SUCCESS) {
    // xtol 1e-10 on ln(parameter): relative accuracy ~1e-10 (convergence is
    // quadratic near the end, so the result is better than the last step).
    status = gsl_multifit_nlinear_driver(200, 1e-10, 1e-14, 0.0, nullptr, nullptr, &info, w);
    if (status == GSL_EMAXITER || status == GSL_ENOPROG) {
      // At a round-off-limited minimum (an exact series: the cost is ~0 and
      // no step can decrease it) GSL's trust region keeps rejecting steps.
      // Accept the point when the Gauss-Newton step from it, (J^T J)^-1 J^T f, is negligible.
      const gsl_matrix* J = gsl_multifit_nlinear_jac(w);
      const gsl_vector* f = gsl_multifit_nlinear_residual(w);
      double a[2][2] = {{0.0, 0.0}, {0.0, 0.0}}, b[2] = {0.0, 0.0};
      for (size_t i = 0; i < n; ++i) {
        for (size_t k = 0; k < p; ++k) {
          b[k] += gsl_matrix_get(J, i, k) * gsl_vector_get(f, i);
          for (size_t l = 0; l < p; ++l) a[k][l] += gsl_matrix_get(J, i, k) * gsl_matrix_get(J, i, l);
        }
      }
      double step[2] = {0.0, 0.0};
      bool solvable = true;
      if (p == 1) {
        solvable = a[0][0] > 0.0;
        if (solvable) step[0] = b[0] / a[0][0];
      } else {
        const double det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
        solvable = det > 0.0;
        if (solvable) {
          step[0] = (a[1][1] * b[0] - a[0][1] * b[1]) / det;
          step[1] = (a[0][0] * b[1] - a[1][0] * b[0]) / det;
        }
      }
      bool small = solvable;
      for (size_t k = 0; k < p; ++k) {
        small = small && std::fabs(step[k]) <= 1e-10 * (1.0 + std::fabs(gsl_vector_get(w->x, k)));
      }
      if (small) status = GSL_SUCCESS;
    }
  }
  Solution r;
  if (status == GSL_SUCCESS) {
    gsl_multifit_nlinear_covar(gsl_multifit_nlinear_jac(w), 0.0, covar);
    const gsl_vector* f = gsl_multifit_nlinear_residual(w);
    double s = 0.0;
    for (size_t i = 0; i < n; ++i) s += gsl_vector_get(f, i) * gsl_vector_get(f, i);
    const double s2 = n > p ? s / static_cast<double>(n - p) : 0.0;
    for (size_t k = 0; k < p; ++k) {
      const double v = std::exp(gsl_vector_get(w->x, k));
      r.value.push_back(v);
      // error of ln(v), propagated to v to first order
      r.error.push_back(v * std::sqrt(s2 * gsl_matrix_get(covar, k, k)));
    }
    if (p == 2) {
      const double c = std::sqrt(gsl_matrix_get(covar, 0, 0) * gsl_matrix_get(covar, 1, 1));
      r.correlation = c > 0.0 ? gsl_matrix_get(covar, 0, 1) / c : 0.0;
    }
    r.rms_residual_deg = std::sqrt(s / static_cast<double>(n));
    r.iterations = static_cast<int>(gsl_multifit_nlinear_niter(w));
  }
  gsl_matrix_free(covar);
  gsl_vector_free(x);
  gsl_multifit_nlinear_free(w);
  if (status != GSL_SUCCESS) {
    throw std::runtime_error(fn + ": the least-squares fit did not converge (" + gsl_strerror(status) + ")");
  }
  return r;
}

// Coarse scan of one ln-parameter over [q_lo, q_hi] for the start (an
// unwrapped series has one global minimum, but a poor start can stall on a
// plateau); `q_of(q)` maps the scanned value to the fit's full start.
template <class Start>
std::vector<double> scan_start(const Problem& pb, double q_lo, double q_hi, Start q_of) {
  const int scan = 200;
  std::vector<double> best_q = q_of(q_lo);
  double best = INFINITY;
  for (int k = 0; k <= scan; ++k) {
    const auto q = q_of(q_lo + (q_hi - q_lo) * k / scan);
    const double s = sse(pb, q.data());
    if (s < best) {
      best = s;
      best_q = q;
    }
  }
  return best_q;
}

FitResult one(const Solution& s) { return FitResult{s.value[0], s.error[0], s.rms_residual_deg, s.iterations}; }

// Mean rotation rate of a series (rad/s), which must be positive.
double mean_rotation_rate(const std::vector<double>& t, const std::vector<double>& phi_deg, const std::string& fn) {
  const double omega = (phi_deg.back() - phi_deg.front()) / kDeg / (t.back() - t.front());
  if (!(omega > 0.0)) {
    bad(fn + ": phi_deg does not grow from its first to its last value (" + num(phi_deg.front()) +
        " to " + num(phi_deg.back()) + " deg): Jeffery's rotation with gdot > 0 needs a growing, unwrapped angle");
  }
  return omega;
}

}  // namespace

FitResult fit_shear_rate(const std::vector<double>& t, const std::vector<double>& phi_deg,
                         double aspect, double phi0_deg) {
  const std::string fn = "fit_shear_rate";
  detail::require_series(t, phi_deg, fn, "t", "phi_deg", 3);
  require_positive(aspect, fn + ": aspect");
  require_finite(phi0_deg, fn + ": phi0");
  // Mean rotation rate of the series: about gdot / (r + 1/r).
  const double g0 = mean_rotation_rate(t, phi_deg, fn) * (aspect + 1.0 / aspect);
  const Problem pb{&t, &phi_deg, 0.0, aspect, phi0_deg, true, false};
  // The start is searched within a factor 3 of the mean-rate estimate.
  const auto q0 = scan_start(pb, std::log(g0 / 3.0), std::log(g0 * 3.0), [](double q) { return std::vector{q}; });
  return one(solve(pb, q0, fn));
}

FitResult fit_aspect(const std::vector<double>& t, const std::vector<double>& phi_deg,
                     double shear_rate, double phi0_deg) {
  const std::string fn = "fit_aspect";
  detail::require_series(t, phi_deg, fn, "t", "phi_deg", 3);
  require_positive(shear_rate, fn + ": shear_rate");
  require_finite(phi0_deg, fn + ": phi0");
  const Problem pb{&t, &phi_deg, shear_rate, 0.0, phi0_deg, false, true};
  // r and 1/r give the same period; the scan over r in [1/20, 20] picks the branch.
  const auto q0 = scan_start(pb, -std::log(20.0), std::log(20.0), [](double q) { return std::vector{q}; });
  return one(solve(pb, q0, fn));
}

OrbitFit fit_orbit(const std::vector<double>& t, const std::vector<double>& phi_deg, double phi0_deg) {
  const std::string fn = "fit_orbit";
  detail::require_series(t, phi_deg, fn, "t", "phi_deg", 4);
  require_finite(phi0_deg, fn + ": phi0");
  const double omega = mean_rotation_rate(t, phi_deg, fn);
  const Problem pb{&t, &phi_deg, 0.0, 0.0, phi0_deg, true, true};
  // Start on the curve of the series' mean rotation rate, gdot = omega (r + 1/r),
  // scanning r in [1/20, 20] (which also picks the branch r or 1/r).
  const auto q0 = scan_start(pb, -std::log(20.0), std::log(20.0), [omega](double q) {
    const double r = std::exp(q);
    return std::vector{std::log(omega * (r + 1.0 / r)), q};
  });
  const auto s = solve(pb, q0, fn);
  return OrbitFit{s.value[0], s.error[0], s.value[1], s.error[1], s.correlation, s.rms_residual_deg, s.iterations};
}

PeriodResult fit_period(const std::vector<double>& t, const std::vector<double>& phi_deg,
                        double phi_ref_deg) {
  const std::string fn = "fit_period";
  detail::require_series(t, phi_deg, fn, "t", "phi_deg", 2);
  require_finite(phi_ref_deg, fn + ": phi_ref");
  // Starting within 1e-9 deg above the reference counts as starting on it.
  if (phi_deg.front() > phi_ref_deg + 1e-9) {
    bad(fn + ": phi_deg starts at " + num(phi_deg.front()) + " deg, above phi_ref = " + num(phi_ref_deg) +
        " deg: the series must start at or below the reference angle");
  }
  auto crossing = [&](double level) -> std::optional<double> {
    if (phi_deg.front() >= level) return t.front();
    for (size_t k = 0; k + 1 < t.size(); ++k) {
      if (phi_deg[k] < level && phi_deg[k + 1] >= level) {
        return t[k] + (level - phi_deg[k]) / (phi_deg[k + 1] - phi_deg[k]) * (t[k + 1] - t[k]);
      }
    }
    return std::nullopt;
  };
  PeriodResult r;
  auto t0 = crossing(phi_ref_deg);
  if (!t0) bad(fn + ": phi_deg never reaches phi_ref = " + num(phi_ref_deg) + " deg");
  r.t0 = *t0;
  r.t90 = crossing(phi_ref_deg + 90.0);
  r.t180 = crossing(phi_ref_deg + 180.0);
  r.t270 = crossing(phi_ref_deg + 270.0);
  r.t360 = crossing(phi_ref_deg + 360.0);
  if (r.t360) {
    r.period = *r.t360 - r.t0;
    r.from = "t360";
  } else if (r.t180) {
    r.period = 2.0 * (*r.t180 - r.t0);
    r.from = "t180";
  } else {
    r.from = "none";
  }
  return r;
}

}  // namespace slurry::reference
