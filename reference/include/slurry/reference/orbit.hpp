// Jeffery orbits of spheroids in 3D, integrated with SUNDIALS CVODE, and
// ensembles of them (Table 3 of the paper).
//
// Equation (shared/physics.md section 4), u = Gamma x with Gamma_xy = gdot:
//   dp/dt = W p + lambda (E p - (p . E p) p),   lambda = (r^2 - 1)/(r^2 + 1).
//
// Integrator: CVODE's variable-order Adams-Moulton method (orders 1 to 12)
// with fixed-point (functional) iteration. The problem is not stiff: the
// Jacobian's eigenvalues are of size gdot (the orbit is periodic, they lie
// near the imaginary axis), so BDF's stability would buy nothing, while its
// orders are limited to 5 and its higher orders are not stable along the
// imaginary axis; Adams reaches the tight tolerances used here (1e-12) in far
// fewer steps and needs no Jacobian or linear solver.
//
// Unit length: the right-hand side is evaluated as
//   W p + lambda (E p - (p . E p) / (p . p) p),
// identical to Jeffery's on the unit sphere and with |p| an exact invariant of
// the continuous equation, so the numerical drift of |p| is pure integration
// error that is not amplified. The state is not modified between steps (that
// would restart the multistep method); every reported orientation is
// normalised, and the largest drift | |p| - 1 | seen before normalising is
// reported (max_norm_drift) and tested.
//
// Ensembles integrate batches of particles in one CVODE state vector, with
// the error norm replaced by the largest per-particle weighted RMS norm: every
// particle meets rtol/atol on every step, as if integrated alone (it only
// takes smaller steps when a partner needs them), and CVODE's per-step
// overhead is shared (2000 axes over strain 500: ~4 s on one core instead of
// ~12 s one at a time).
#pragma once

#include <string>
#include <vector>

#include "slurry/reference/jeffery.hpp"

namespace slurry::reference {

struct OdeTolerances {
  double rtol;  // CVODE relative tolerance
  double atol;  // CVODE absolute tolerance (on each component of p)
};

// Name of the integrator, recorded with every result.
inline constexpr const char* kOrbitMethod = "CVODE Adams-Moulton, fixed-point iteration";

struct OrbitOptions {
  double aspect = 1.0;
  double shear_rate = 1.0;
  Vec3 p0{0.0, 1.0, 0.0};  // initial axis (normalised; must not be zero)
  double t_end = 1.0;
  int samples = 200;  // output intervals: samples + 1 records at t = k t_end / samples
  // Tight by default: 10 periods of an in-plane orbit then agree with the
  // closed form to ~1e-8 deg (tests/unit/test_reference.cpp).
  OdeTolerances tol{1e-12, 1e-14};
};

struct OrbitSample {
  double t;
  Vec3 p;                 // unit axis
  double phi_deg;         // azimuth atan2(p_x, p_y), unwrapped (continuous), as jeffery_angle
  double projected_deg;   // atan(|p_x|/|p_y|) in [0, 90]
  double theta_deg;       // polar angle from z
  double orbit_constant;  // C (infinite in the flow-gradient plane)
};

struct OrbitResult {
  std::vector<OrbitSample> samples;
  double aspect, shear_rate, rtol, atol;
  std::string method = kOrbitMethod;
  long steps = 0;      // CVODE internal steps
  long rhs_evals = 0;  // right-hand side evaluations
  double max_norm_drift = 0.0;  // max | |p| - 1 | over the outputs, before normalising
};

OrbitResult jeffery_orbit(const OrbitOptions& options);

// n axes uniformly distributed on the unit sphere (GSL mt19937 seeded with
// `seed`, gsl_ran_dir_3d): reproducible, the same on every machine and thread count.
std::vector<Vec3> random_orientations(int n, unsigned long seed);

struct EnsembleOptions {
  double aspect = 1.0;
  int n = 1000;               // ignored when p0 is given (n = p0.size())
  double strain = 100.0;      // total strain gdot t (gdot = 1 internally)
  unsigned long seed = 1;     // for random_orientations
  std::vector<Vec3> p0;       // explicit initial axes (optional)
  int samples = 0;            // output intervals over [0, strain]; 0: 10 per unit strain
  // Table 3's averages change by ~1e-5 deg between rtol 1e-6 and 1e-8
  // (docs/reference.md); 1e-7 keeps a margin at 1.4x the cost of 1e-6.
  OdeTolerances tol{1e-7, 1e-9};
  double window_start = 0.0;  // averaging window in strain; window_end < 0: the whole run
  double window_end = -1.0;
  bool series = false;        // also return the ensemble means as a time series
  // Particles integrated together in one CVODE state vector (amortises
  // CVODE's per-step overhead; every particle still meets the tolerances,
  // but a particle's rounding depends on its batch partners).
  int batch = 64;
};

// Components of a symmetric 3x3 tensor: xx, xy, xz, yy, yz, zz.
using SymTensor = std::array<double, 6>;

struct EnsembleSeriesPoint {
  double strain;
  double angle_deg;  // ensemble mean projected angle
  SymTensor a2;      // ensemble mean <p p>
};

struct EnsembleResult {
  int n = 0;
  double aspect = 0, strain = 0, window_start = 0, window_end = 0;
  int samples = 0;
  unsigned long seed = 0;
  bool explicit_p0 = false;
  double rtol = 0, atol = 0;
  std::string method = kOrbitMethod;
  // Time average over the window for each particle (trapezoidal rule on the
  // output grid, which contains the window's ends), then the ensemble mean.
  double mean_angle_deg = 0;
  // std of the per-particle time averages / sqrt(n): the sampling error of
  // the ensemble at this window. It does not cover the window's bias (the
  // O(1/strain) offset from the long-time value; see docs/reference.md).
  double stderr_deg = 0;
  double std_deg = 0;     // std (n - 1) of the per-particle time averages
  SymTensor a2{};         // time- and ensemble-averaged <p p> over the window
  SymTensor a2_initial{}; // <p p> of the initial axes
  double initial_angle_deg = 0;  // ensemble mean projected angle at strain 0
  double long_time_deg = 0;      // jeffery_mean_projected_angle(aspect)
  int batch = 0;
  long steps = 0;                // CVODE steps, summed over the batches
  double max_norm_drift = 0;
  std::vector<EnsembleSeriesPoint> series;  // when requested: every output time
};

// Integrates every axis over [0, strain] (OpenMP over fixed blocks of
// particles, sums in a fixed order: the result does not depend on the thread count).
EnsembleResult jeffery_ensemble(const EnsembleOptions& options);

}  // namespace slurry::reference
