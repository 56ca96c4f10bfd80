// SPH smoothing kernels with support radius 2h (physics.md section 1).
// Each kernel gives W(r) and dW/dr; grad_i W_ij = (x_i - x_j) / r * dW/dr.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace slurry {

// The kernels' W_F loops, compiled once per ISA (core/src/kernels.cpp,
// isa.hpp): the same values to the bit on any CPU.
void cubic_spline_W_F(double sigma, double inv_h, double* w, double* f, int n);
void wendland_c2_W_F(double sigma, double inv_h, double* w, double* f, int n);

// Monaghan (1992) cubic spline, the paper's kernel.
template <int D>
struct CubicSpline {
  static constexpr const char* name = "cubic_spline";
  double h, inv_h, sigma;
  explicit CubicSpline(double h_)
      : h(h_), inv_h(1.0 / h_),
        sigma(D == 2 ? 10.0 / (7.0 * std::numbers::pi * h_ * h_)
                     : 1.0 / (std::numbers::pi * h_ * h_ * h_)) {}
  double support() const { return 2.0 * h; }
  double W(double r) const {
    const double q = r * inv_h;
    if (q < 1.0) return sigma * (1.0 - 1.5 * q * q + 0.75 * q * q * q);
    if (q < 2.0) {
      const double t = 2.0 - q;
      return sigma * 0.25 * t * t * t;
    }
    return 0.0;
  }
  double dWdr(double r) const {
    const double q = r * inv_h;
    if (q < 1.0) return sigma * inv_h * (-3.0 * q + 2.25 * q * q);
    if (q < 2.0) {
      const double t = 2.0 - q;
      return -sigma * inv_h * 0.75 * t * t;
    }
    return 0.0;
  }
  // W and F = (dW/dr) / r of n pairs from their squared distances (in w on
  // entry): both pieces computed, then selected, so that the loop
  // vectorises (the branches of W and dWdr also mispredicted at random
  // distances); per pair the same operations as W(r) and dWdr(r) / r, so
  // the same values to the bit (beyond the support: W = 0 and F = -0).
  void W_F(double* w, double* f, int n) const { cubic_spline_W_F(sigma, inv_h, w, f, n); }
};

// Wendland (1995) C2, support 2h: W = a_d (1 - q/2)^4 (2q + 1); free of the
// pairing instability at large neighbour counts (Dehnen & Aly 2012).
template <int D>
struct WendlandC2 {
  static constexpr const char* name = "wendland_c2";
  double h, inv_h, sigma;
  explicit WendlandC2(double h_)
      : h(h_), inv_h(1.0 / h_),
        sigma(D == 2 ? 7.0 / (4.0 * std::numbers::pi * h_ * h_)
                     : 21.0 / (16.0 * std::numbers::pi * h_ * h_ * h_)) {}
  double support() const { return 2.0 * h; }
  double W(double r) const {
    const double q = r * inv_h;
    if (q >= 2.0) return 0.0;
    const double t = 1.0 - 0.5 * q;
    const double t2 = t * t;
    return sigma * t2 * t2 * (2.0 * q + 1.0);
  }
  double dWdr(double r) const {
    const double q = r * inv_h;
    if (q >= 2.0) return 0.0;
    const double t = 1.0 - 0.5 * q;
    return -5.0 * sigma * inv_h * q * t * t * t;
  }
  // W and F = (dW/dr) / r of n pairs from their squared distances (in w on
  // entry), vectorisable; the same values as W and dWdr / r to the bit
  // (beyond the support: W = 0, F = -0; see CubicSpline::W_F).
  void W_F(double* w, double* f, int n) const { wendland_c2_W_F(sigma, inv_h, w, f, n); }
};

}  // namespace slurry
