// Statistics of measured series: the mean of a correlated time series with
// its standard error, and the intrinsic-viscosity fit of a viscosity sweep.
// Bad input throws std::invalid_argument naming the function and the argument.
#pragma once

#include <vector>

namespace slurry::reference {

// Mean of a correlated, stationary series with its standard error by
// blocking (Flyvbjerg & Petersen 1989): the series is halved into blocks of
// 2, 4, 8, ... samples; at each level the standard error of the mean is
// s_k = sqrt(var(block means) / (n_k - 1)). Correlated samples make s_k grow
// with the block size until the blocks are longer than the correlation time;
// the chosen level is the smallest block size B = 2^k with
// B^3 > 2 n (s_k / s_0)^4 (Lee, Kroes, Bhattacharya & Needs 2011, the
// criterion of pyblock), where the blocks are independent. converged = false
// when no level with at least `min_blocks` blocks meets it: then `error` is the
// largest s_k over those levels, a lower bound on the true error.
struct BlockAverage {
  double mean = 0;
  double error = 0;         // standard error of the mean
  double naive_error = 0;   // s_0: what independent samples would give
  int block_size = 1;       // samples per block at the chosen level
  int blocks = 0;           // blocks at the chosen level
  bool converged = false;
  int n = 0;                // samples used (the first 2^k * blocks; the tail is dropped)
};
BlockAverage block_average(const std::vector<double>& x, int min_blocks = 4);

// Weighted least squares of eta_rel - 1 - c2 phi^2 = k phi (through the
// origin, weights 1/err^2, GSL gsl_fit_wmul): the intrinsic viscosity k with
// c2 fixed (6.2: Batchelor's pair term). error: the formal standard error;
// scaled_error: multiplied by sqrt(chi^2 / dof) when that exceeds 1 (the
// scatter says the stated errors are too small). Points with phi = 0 carry no
// information about k and are skipped. At least one point with phi > 0.
struct IntrinsicViscosityFit {
  double k = 0;
  double error = 0;
  double scaled_error = 0;
  double chi2 = 0;
  int dof = 0;
  int n = 0;
};
IntrinsicViscosityFit fit_intrinsic_viscosity(const std::vector<double>& phi, const std::vector<double>& eta_rel,
                                              const std::vector<double>& err, double c2 = 6.2);

}  // namespace slurry::reference
