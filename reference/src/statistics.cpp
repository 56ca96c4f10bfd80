#include "slurry/reference/statistics.hpp"

#include <gsl/gsl_fit.h>

#include <algorithm>
#include <cmath>

#include "check.hpp"

namespace slurry::reference {

using detail::bad;
using detail::num;

BlockAverage block_average(const std::vector<double>& x, int min_blocks) {
  if (min_blocks < 2) bad("block_average: min_blocks must be >= 2, got " + std::to_string(min_blocks));
  if (x.size() < 2) bad("block_average: needs at least 2 samples, got " + std::to_string(x.size()));
  for (size_t k = 0; k < x.size(); ++k) {
    if (!std::isfinite(x[k])) bad("block_average: sample " + std::to_string(k + 1) + " is not finite (" + num(x[k]) + ")");
  }
  BlockAverage r;
  r.n = static_cast<int>(x.size());
  double sum = 0;
  for (double v : x) sum += v;
  r.mean = sum / r.n;
  // Level k: block means of the series at level k-1, pairwise.
  std::vector<double> level = x;
  struct Level {
    int block_size, blocks;
    double error;
  };
  std::vector<Level> levels;
  for (int size = 1; static_cast<int>(level.size()) >= 2; size *= 2) {
    const int nb = static_cast<int>(level.size());
    double m = 0;
    for (double v : level) m += v;
    m /= nb;
    double var = 0;
    for (double v : level) var += (v - m) * (v - m);
    var /= (nb - 1);
    levels.push_back({size, nb, std::sqrt(var / nb)});
    std::vector<double> next(nb / 2);
    for (int k = 0; k < nb / 2; ++k) next[k] = 0.5 * (level[2 * k] + level[2 * k + 1]);
    level = std::move(next);
  }
  r.naive_error = levels[0].error;
  r.block_size = 1;
  r.blocks = levels[0].blocks;
  r.error = levels[0].error;
  const double s0 = levels[0].error;
  double largest = -1;
  for (const auto& lv : levels) {
    if (lv.blocks < min_blocks) break;
    if (lv.error > largest) {
      largest = lv.error;
      if (!r.converged) {
        r.error = lv.error;
        r.block_size = lv.block_size;
        r.blocks = lv.blocks;
      }
    }
    const double ratio = s0 > 0 ? lv.error / s0 : 1.0;
    if (!r.converged && std::pow(lv.block_size, 3) > 2.0 * r.n * std::pow(ratio, 4)) {
      r.converged = true;
      r.error = lv.error;
      r.block_size = lv.block_size;
      r.blocks = lv.blocks;
    }
  }
  // The mean over the samples the chosen blocks cover would differ from the
  // full mean only by the dropped tail; the full mean is kept.
  return r;
}

IntrinsicViscosityFit fit_intrinsic_viscosity(const std::vector<double>& phi, const std::vector<double>& eta_rel,
                                              const std::vector<double>& err, double c2) {
  const char* fn = "fit_intrinsic_viscosity";
  if (phi.size() != eta_rel.size() || phi.size() != err.size()) {
    bad(std::string(fn) + ": phi, eta_rel and err have different lengths (" + std::to_string(phi.size()) + ", " +
        std::to_string(eta_rel.size()) + ", " + std::to_string(err.size()) + ")");
  }
  detail::require_finite(c2, std::string(fn) + ": c2");
  std::vector<double> xs, ys, ws;
  for (size_t k = 0; k < phi.size(); ++k) {
    const std::string at = "[" + std::to_string(k + 1) + "]";
    detail::require_fraction(phi[k], std::string(fn) + ": phi" + at);
    detail::require_finite(eta_rel[k], std::string(fn) + ": eta_rel" + at);
    detail::require_positive(err[k], std::string(fn) + ": err" + at);
    if (phi[k] == 0) continue;
    xs.push_back(phi[k]);
    ys.push_back(eta_rel[k] - 1.0 - c2 * phi[k] * phi[k]);
    ws.push_back(1.0 / (err[k] * err[k]));
  }
  if (xs.empty()) bad(std::string(fn) + ": needs at least one point with phi > 0");
  IntrinsicViscosityFit f;
  f.n = static_cast<int>(xs.size());
  double cov = 0, sumsq = 0;
  gsl_fit_wmul(xs.data(), 1, ws.data(), 1, ys.data(), 1, xs.size(), &f.k, &cov, &sumsq);
  f.error = std::sqrt(cov);
  f.chi2 = sumsq;
  f.dof = f.n - 1;
  const double factor = f.dof > 0 ? std::sqrt(f.chi2 / f.dof) : 1.0;
  f.scaled_error = f.error * std::max(1.0, factor);
  return f;
}

}  // namespace slurry::reference
