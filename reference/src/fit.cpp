#include "slurry/reference/fit.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_vector.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <stdexcept>

#include "check.hpp"
#include "slurry/reference/jeffery.hpp"

namespace slurry::reference {

namespace {

using detail::bad;
using detail::num;
using detail::require_finite;
using detail::require_positive;
constexpr double kDeg = 180.0 / std::numbers::pi;

// phi(t_i; q) and d phi / d q for the fitted log-parameter q.
using Model = std::function<JefferyAngleGrad(double t, double q)>;

struct Problem {
  const std::vector<double>* t;
  const std::vector<double>* y;
  Model model;
  bool rate;  // q = ln(gdot) (true) or q = ln(r)
};

double sse(const Problem& pb, double q) {
  double s = 0.0;
  for (size_t i = 0; i < pb.t->size(); ++i) {
    const double d = pb.model((*pb.t)[i], q).phi_deg - (*pb.y)[i];
    s += d * d;
  }
  return s;
}

int residuals(const gsl_vector* x, void* data, gsl_vector* f) {
  const auto* pb = static_cast<const Problem*>(data);
  const double q = gsl_vector_get(x, 0);
  if (!std::isfinite(q) || std::fabs(q) > 50.0) return GSL_EDOM;
  for (size_t i = 0; i < pb->t->size(); ++i) {
    gsl_vector_set(f, i, pb->model((*pb->t)[i], q).phi_deg - (*pb->y)[i]);
  }
  return GSL_SUCCESS;
}

int jacobian(const gsl_vector* x, void* data, gsl_matrix* J) {
  const auto* pb = static_cast<const Problem*>(data);
  const double q = gsl_vector_get(x, 0);
  if (!std::isfinite(q) || std::fabs(q) > 50.0) return GSL_EDOM;
  const double v = std::exp(q);  // d/dq = v d/dv
  for (size_t i = 0; i < pb->t->size(); ++i) {
    const auto g = pb->model((*pb->t)[i], q);
    gsl_matrix_set(J, i, 0, v * (pb->rate ? g.dphi_drate_deg : g.dphi_daspect_deg));
  }
  return GSL_SUCCESS;
}

// Restores GSL's error handler (which would abort) when leaving the scope.
struct GslQuiet {
  gsl_error_handler_t* old = gsl_set_error_handler_off();
  ~GslQuiet() { gsl_set_error_handler(old); }
};

FitResult solve(const Problem& pb, double q_lo, double q_hi, const std::string& fn) {
  // Coarse scan of ln(parameter) first: a start close to the global minimum
  // (an unwrapped series has one, but a poor start can stall on a plateau).
  const int scan = 200;
  double q0 = q_lo, best = INFINITY;
  for (int k = 0; k <= scan; ++k) {
    const double q = q_lo + (q_hi - q_lo) * k / scan;
    const double s = sse(pb, q);
    if (s < best) {
      best = s;
      q0 = q;
    }
  }
  const size_t n = pb.t->size();
  GslQuiet quiet;
  gsl_multifit_nlinear_fdf fdf;
  fdf.f = residuals;
  fdf.df = jacobian;
  fdf.fvv = nullptr;
  fdf.n = n;
  fdf.p = 1;
  fdf.params = const_cast<Problem*>(&pb);
  gsl_multifit_nlinear_parameters params = gsl_multifit_nlinear_default_parameters();
  gsl_multifit_nlinear_workspace* w =
      gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &params, n, 1);
  if (!w) throw std::runtime_error(fn + ": cannot allocate the GSL fit workspace");
  gsl_vector* x = gsl_vector_alloc(1);
  gsl_matrix* covar = gsl_matrix_alloc(1, 1);
  gsl_vector_set(x, 0, q0);
  int info = 0;
  int status = gsl_multifit_nlinear_init(x, &fdf, w);
  if (status == GSL_SUCCESS) {
    // xtol 1e-10 on ln(parameter): relative accuracy ~1e-10 (convergence is
    // quadratic near the end, so the result is better than the last step).
    status = gsl_multifit_nlinear_driver(100, 1e-10, 1e-14, 0.0, nullptr, nullptr, &info, w);
    if (status == GSL_EMAXITER || status == GSL_ENOPROG) {
      // At a round-off-limited minimum (an exact series: the cost is ~0 and
      // no step can decrease it) GSL's trust region keeps rejecting steps.
      // Accept the point when the Gauss-Newton step from it is negligible.
      const gsl_matrix* J = gsl_multifit_nlinear_jac(w);
      const gsl_vector* f = gsl_multifit_nlinear_residual(w);
      double jtf = 0.0, jtj = 0.0;
      for (size_t i = 0; i < n; ++i) {
        jtf += gsl_matrix_get(J, i, 0) * gsl_vector_get(f, i);
        jtj += gsl_matrix_get(J, i, 0) * gsl_matrix_get(J, i, 0);
      }
      const double q = gsl_vector_get(w->x, 0);
      if (jtj > 0.0 && std::fabs(jtf / jtj) <= 1e-10 * (1.0 + std::fabs(q))) status = GSL_SUCCESS;
    }
  }
  FitResult r{};
  if (status == GSL_SUCCESS) {
    const double q = gsl_vector_get(w->x, 0);
    gsl_multifit_nlinear_covar(gsl_multifit_nlinear_jac(w), 0.0, covar);
    const gsl_vector* f = gsl_multifit_nlinear_residual(w);
    double s = 0.0;
    for (size_t i = 0; i < n; ++i) s += gsl_vector_get(f, i) * gsl_vector_get(f, i);
    r.value = std::exp(q);
    // error of ln(v), propagated to v to first order
    r.error = r.value * std::sqrt(s / static_cast<double>(n - 1) * gsl_matrix_get(covar, 0, 0));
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

}  // namespace

FitResult fit_shear_rate(const std::vector<double>& t, const std::vector<double>& phi_deg,
                         double aspect, double phi0_deg) {
  const std::string fn = "fit_shear_rate";
  detail::require_series(t, phi_deg, fn, "t", "phi_deg", 3);
  require_positive(aspect, fn + ": aspect");
  require_finite(phi0_deg, fn + ": phi0");
  // Mean rotation rate of the series: about gdot / (r + 1/r).
  const double omega = (phi_deg.back() - phi_deg.front()) / kDeg / (t.back() - t.front());
  if (!(omega > 0.0)) {
    bad(fn + ": phi_deg does not grow from its first to its last value (" + num(phi_deg.front()) +
        " to " + num(phi_deg.back()) + " deg): Jeffery's rotation with gdot > 0 needs a growing, unwrapped angle");
  }
  const double g0 = omega * (aspect + 1.0 / aspect);
  Problem pb{&t, &phi_deg,
             [=](double tt, double q) { return jeffery_angle_grad(tt, aspect, std::exp(q), phi0_deg); },
             true};
  // The start is searched within a factor 3 of the mean-rate estimate.
  return solve(pb, std::log(g0 / 3.0), std::log(g0 * 3.0), fn);
}

FitResult fit_aspect(const std::vector<double>& t, const std::vector<double>& phi_deg,
                     double shear_rate, double phi0_deg) {
  const std::string fn = "fit_aspect";
  detail::require_series(t, phi_deg, fn, "t", "phi_deg", 3);
  require_positive(shear_rate, fn + ": shear_rate");
  require_finite(phi0_deg, fn + ": phi0");
  Problem pb{&t, &phi_deg,
             [=](double tt, double q) { return jeffery_angle_grad(tt, std::exp(q), shear_rate, phi0_deg); },
             false};
  // r and 1/r give the same period; the scan over r in [1/20, 20] picks the branch.
  return solve(pb, -std::log(20.0), std::log(20.0), fn);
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
