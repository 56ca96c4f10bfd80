// The kernels' vectorised W and F = (dW/dr) / r loops (kernels.hpp), one
// clone per ISA: the neighbour list's refresh spends ~40% of its time here
// (3D, 80 neighbours: the square root and the division), and AVX2 does 4
// pairs a vector where the x86-64 baseline does 2.
#include <algorithm>
#include <cmath>

#include "slurry/isa.hpp"
#include "slurry/kernels.hpp"

namespace slurry {

// Per pair the same operations as CubicSpline::W(r) and dWdr(r) / r, so the
// same values to the bit (beyond the support: W = 0 and F = -0); both pieces
// computed, then selected, so that the loop vectorises.
SLURRY_ISA_CLONES
void cubic_spline_W_F(double sigma, double inv_h, double* w, double* f, int n) {
  for (int k = 0; k < n; ++k) {
    const double r = std::sqrt(w[k]), q = r * inv_h, t = std::max(2.0 - q, 0.0);
    const double w_in = sigma * (1.0 - 1.5 * q * q + 0.75 * q * q * q), w_out = sigma * 0.25 * t * t * t;
    const double f_in = sigma * inv_h * (-3.0 * q + 2.25 * q * q), f_out = -sigma * inv_h * 0.75 * t * t;
    w[k] = q < 1.0 ? w_in : w_out;
    f[k] = (q < 1.0 ? f_in : f_out) / r;
  }
}

SLURRY_ISA_CLONES
void wendland_c2_W_F(double sigma, double inv_h, double* w, double* f, int n) {
  for (int k = 0; k < n; ++k) {
    const double r = std::sqrt(w[k]), q = r * inv_h, t = std::max(1.0 - 0.5 * q, 0.0), t2 = t * t;
    w[k] = sigma * t2 * t2 * (2.0 * q + 1.0);
    f[k] = -5.0 * sigma * inv_h * q * t * t * t / r;
  }
}

}  // namespace slurry
