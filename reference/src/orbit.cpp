#include "slurry/reference/orbit.hpp"

#include <cvode/cvode.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <nvector/nvector_serial.h>
#include <omp.h>
#include <sundials/sundials_context.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>

#include "check.hpp"

namespace slurry::reference {

namespace {

using detail::bad;
using detail::num;
using detail::require_finite;
using detail::require_positive;

struct Flow {
  double gdot;
  double lambda;
};

// Jeffery's equation with the (p . E p) term divided by p . p: the same on the
// unit sphere, and |p| is then an exact invariant (see orbit.hpp). The state
// holds the axes of a block of particles, three components each.
int jeffery_rhs(sunrealtype /*t*/, N_Vector y, N_Vector ydot, void* user_data) {
  const auto* f = static_cast<const Flow*>(user_data);
  const double* p = N_VGetArrayPointer(y);
  double* d = N_VGetArrayPointer(ydot);
  const sunindextype n = N_VGetLength(y);
  const double g = f->gdot, lam = f->lambda;
  for (sunindextype i = 0; i < n; i += 3, p += 3, d += 3) {
    const double pp = p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
    // Gamma_xy = g: W p = g/2 (p_y, -p_x, 0), E p = g/2 (p_y, p_x, 0), p.Ep = g p_x p_y.
    const double pEp = g * p[0] * p[1] / pp;
    d[0] = 0.5 * g * p[1] + lam * (0.5 * g * p[1] - pEp * p[0]);
    d[1] = -0.5 * g * p[0] + lam * (0.5 * g * p[0] - pEp * p[1]);
    d[2] = -lam * pEp * p[2];
  }
  return 0;
}

// The norm CVODE's error and convergence tests use: the largest of the
// particles' own weighted RMS norms (over their three components). A step is
// then accepted only if every particle of the block meets the tolerances, as
// if it were integrated alone; for one particle it is CVODE's usual norm.
sunrealtype particle_max_wrms_norm(N_Vector x, N_Vector w) {
  const double* a = N_VGetArrayPointer(x);
  const double* b = N_VGetArrayPointer(w);
  const sunindextype n = N_VGetLength(x);
  double worst = 0.0;
  for (sunindextype i = 0; i < n; i += 3) {
    const double u = a[i] * b[i], v = a[i + 1] * b[i + 1], z = a[i + 2] * b[i + 2];
    worst = std::max(worst, u * u + v * v + z * z);
  }
  return std::sqrt(worst / 3.0);
}

void error_handler(int /*code*/, const char* /*module*/, const char* /*function*/, char* msg,
                   void* user_data) {
  // Keep CVODE quiet on stderr; the message is reported in the exception.
  *static_cast<std::string*>(user_data) = msg ? msg : "";
}

void check_tolerances(const OdeTolerances& tol, const std::string& fn) {
  require_finite(tol.rtol, fn + ": rtol");
  require_finite(tol.atol, fn + ": atol");
  // Below ~1e-15 CVODE cannot honour the request in double precision.
  if (!(tol.rtol >= 1e-15 && tol.rtol < 1.0)) bad(fn + ": rtol must lie in [1e-15, 1), got " + num(tol.rtol));
  if (!(tol.atol > 0.0 && tol.atol < 1.0)) bad(fn + ": atol must lie in (0, 1), got " + num(tol.atol));
}

// One CVODE integrator of the axes of `count` particles (one state vector).
class Integrator {
 public:
  Integrator(Flow flow, const OdeTolerances& tol, std::string who, int count = 1)
      : flow_(flow), who_(std::move(who)), count_(count) {
    if (SUNContext_Create(nullptr, &ctx_) != 0) throw std::runtime_error(who_ + ": SUNContext_Create failed");
    y_ = N_VNew_Serial(3 * count, ctx_);
    // Every vector CVODE clones from y_ inherits this operation.
    if (y_) y_->ops->nvwrmsnorm = particle_max_wrms_norm;
    mem_ = CVodeCreate(CV_ADAMS, ctx_);
    if (!y_ || !mem_) {
      release();
      throw std::runtime_error(who_ + ": cannot create the CVODE integrator");
    }
    N_VConst(0.0, y_);
    for (int i = 0; i < count; ++i) NV_Ith_S(y_, 3 * i + 1) = 1.0;
    check(CVodeSetErrHandlerFn(mem_, error_handler, &message_), "CVodeSetErrHandlerFn");
    check(CVodeInit(mem_, jeffery_rhs, 0.0, y_), "CVodeInit");
    check(CVodeSetUserData(mem_, &flow_), "CVodeSetUserData");
    check(CVodeSStolerances(mem_, tol.rtol, tol.atol), "CVodeSStolerances");
    nls_ = SUNNonlinSol_FixedPoint(y_, 0, ctx_);
    if (!nls_) {
      release();
      throw std::runtime_error(who_ + ": cannot create the fixed-point solver");
    }
    check(CVodeSetNonlinearSolver(mem_, nls_), "CVodeSetNonlinearSolver");
    // Steps per output interval: intervals may span many periods.
    check(CVodeSetMaxNumSteps(mem_, 10'000'000), "CVodeSetMaxNumSteps");
  }
  ~Integrator() { release(); }
  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;

  // Starts again at t = 0 from the axes p0[0 .. count).
  void reset(const Vec3* p0) {
    for (int i = 0; i < count_; ++i) {
      for (int k = 0; k < 3; ++k) NV_Ith_S(y_, 3 * i + k) = p0[i][k];
    }
    check(CVodeReInit(mem_, 0.0, y_), "CVodeReInit");
    t_ = 0.0;
  }

  // The axes at time t (>= the previous one), interpolated by CVODE: 3 count numbers.
  const double* advance(double t) {
    if (t > t_) {
      sunrealtype tret = t_;
      int flag = CVode(mem_, t, y_, &tret, CV_NORMAL);
      if (flag < 0) {
        throw std::runtime_error(who_ + ": CVODE failed near t = " + num(tret) + " (" +
                                 CVodeGetReturnFlagName(flag) + "): " + message_);
      }
      t_ = t;
    }
    return N_VGetArrayPointer(y_);
  }

  long steps() const {
    long n = 0;
    CVodeGetNumSteps(mem_, &n);
    return n;
  }
  long rhs_evals() const {
    long n = 0;
    CVodeGetNumRhsEvals(mem_, &n);
    return n;
  }

 private:
  void check(int flag, const char* what) {
    if (flag != CV_SUCCESS) {
      release();
      throw std::runtime_error(who_ + ": " + what + " failed (" + CVodeGetReturnFlagName(flag) + ")");
    }
  }
  void release() {
    if (mem_) CVodeFree(&mem_);
    if (nls_) SUNNonlinSolFree(nls_);
    if (y_) N_VDestroy(y_);
    if (ctx_) SUNContext_Free(&ctx_);
    mem_ = nullptr;
    nls_ = nullptr;
    y_ = nullptr;
    ctx_ = nullptr;
  }

  Flow flow_;
  std::string who_;
  int count_;
  std::string message_;
  SUNContext ctx_ = nullptr;
  N_Vector y_ = nullptr;
  void* mem_ = nullptr;
  SUNNonlinearSolver nls_ = nullptr;
  double t_ = 0.0;
};

double norm(const Vec3& p) { return std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]); }

Vec3 normalised(const Vec3& p, double n) { return {p[0] / n, p[1] / n, p[2] / n}; }

Vec3 check_axis(const Vec3& p, const std::string& name) {
  for (int k = 0; k < 3; ++k) require_finite(p[k], name);
  const double n = norm(p);
  if (!(n > 0.0)) bad(name + " must not be the zero vector");
  return normalised(p, n);
}

SymTensor outer(const Vec3& p) {
  return {p[0] * p[0], p[0] * p[1], p[0] * p[2], p[1] * p[1], p[1] * p[2], p[2] * p[2]};
}

}  // namespace

OrbitResult jeffery_orbit(const OrbitOptions& o) {
  const std::string fn = "jeffery_orbit";
  require_positive(o.aspect, fn + ": aspect");
  require_positive(o.shear_rate, fn + ": shear_rate");
  require_positive(o.t_end, fn + ": t_end");
  if (o.samples < 1 || o.samples > 10'000'000) bad(fn + ": samples must lie in [1, 1e7], got " + std::to_string(o.samples));
  check_tolerances(o.tol, fn);
  const Vec3 p0 = check_axis(o.p0, fn + ": p0");

  OrbitResult res;
  res.aspect = o.aspect;
  res.shear_rate = o.shear_rate;
  res.rtol = o.tol.rtol;
  res.atol = o.tol.atol;
  Integrator ode({o.shear_rate, bretherton(o.aspect)}, o.tol, fn);
  ode.reset(&p0);

  // Unwrapping the azimuth needs outputs less than half a turn apart; the
  // integrator is also stopped every T/16 between the requested outputs.
  const double max_gap = jeffery_period(o.aspect, o.shear_rate) / 16.0;
  double phi_prev = azimuth(p0);
  double t_prev = 0.0;
  res.samples.reserve(o.samples + 1);
  for (int k = 0; k <= o.samples; ++k) {
    const double t = (k == o.samples) ? o.t_end : o.t_end * k / o.samples;
    const int sub = std::max(1, static_cast<int>(std::ceil((t - t_prev) / max_gap)));
    Vec3 p{};
    double phi = phi_prev;
    for (int j = 1; j <= sub; ++j) {
      const double tj = (j == sub) ? t : t_prev + (t - t_prev) * j / sub;
      const double* y = ode.advance(tj);
      p = {y[0], y[1], y[2]};
      const double a = azimuth(p);
      phi += std::remainder(a - phi, 360.0);  // continuous: step within (-180, 180]
    }
    const double n = norm(p);
    res.max_norm_drift = std::max(res.max_norm_drift, std::fabs(n - 1.0));
    p = normalised(p, n);
    res.samples.push_back({t, p, phi, projected_angle(p), polar_angle(p), orbit_constant(p, o.aspect)});
    phi_prev = phi;
    t_prev = t;
  }
  res.steps = ode.steps();
  res.rhs_evals = ode.rhs_evals();
  return res;
}

std::vector<Vec3> random_orientations(int n, unsigned long seed) {
  if (n < 1) bad("random_orientations: n must be >= 1, got " + std::to_string(n));
  std::unique_ptr<gsl_rng, void (*)(gsl_rng*)> rng(gsl_rng_alloc(gsl_rng_mt19937), gsl_rng_free);
  if (!rng) throw std::runtime_error("random_orientations: cannot allocate the GSL generator");
  gsl_rng_set(rng.get(), seed);
  std::vector<Vec3> out(n);
  for (auto& p : out) gsl_ran_dir_3d(rng.get(), &p[0], &p[1], &p[2]);
  return out;
}

EnsembleResult jeffery_ensemble(const EnsembleOptions& o) {
  const std::string fn = "jeffery_ensemble";
  require_positive(o.aspect, fn + ": aspect");
  require_positive(o.strain, fn + ": strain");
  check_tolerances(o.tol, fn);

  EnsembleResult res;
  res.aspect = o.aspect;
  res.strain = o.strain;
  res.seed = o.seed;
  res.rtol = o.tol.rtol;
  res.atol = o.tol.atol;
  res.explicit_p0 = !o.p0.empty();

  std::vector<Vec3> p0;
  if (res.explicit_p0) {
    p0.reserve(o.p0.size());
    for (size_t i = 0; i < o.p0.size(); ++i) p0.push_back(check_axis(o.p0[i], fn + ": p0[" + std::to_string(i + 1) + "]"));
  } else {
    if (o.n < 2) bad(fn + ": n must be >= 2 (a standard error needs two particles), got " + std::to_string(o.n));
    // Normalised like explicit axes, so that passing random_orientations(n, seed)
    // as p0 reproduces this run bit for bit.
    for (const auto& p : random_orientations(o.n, o.seed)) p0.push_back(check_axis(p, fn + ": p0"));
  }
  const int n = static_cast<int>(p0.size());
  if (n < 2) bad(fn + ": p0 must hold at least 2 axes (a standard error needs two), got " + std::to_string(n));
  res.n = n;

  // Output grid: uniform, plus the window's ends.
  if (o.samples < 0) bad(fn + ": samples must be >= 1 (or 0 for the default), got " + std::to_string(o.samples));
  const double samples_d = o.samples > 0 ? o.samples : std::ceil(10.0 * o.strain);
  if (!(samples_d >= 1 && samples_d <= 1e7)) bad(fn + ": samples must lie in [1, 1e7], got " + num(samples_d));
  const int samples = static_cast<int>(samples_d);
  res.samples = samples;
  const double w0 = o.window_start;
  const double w1 = o.window_end < 0.0 ? o.strain : o.window_end;
  require_finite(w0, fn + ": window start");
  require_finite(w1, fn + ": window end");
  if (!(w0 >= 0.0 && w0 < w1 && w1 <= o.strain)) {
    bad(fn + ": window {" + num(w0) + ", " + num(w1) + "} must satisfy 0 <= start < end <= strain = " + num(o.strain));
  }
  res.window_start = w0;
  res.window_end = w1;
  std::vector<double> grid;
  grid.reserve(samples + 3);
  for (int k = 0; k <= samples; ++k) grid.push_back(k == samples ? o.strain : o.strain * k / samples);
  const double snap = 1e-12 * o.strain;
  for (double w : {w0, w1}) {
    auto it = std::lower_bound(grid.begin(), grid.end(), w);
    if (it != grid.end() && std::fabs(*it - w) <= snap) {
      *it = w;
    } else if (it != grid.begin() && std::fabs(*(it - 1) - w) <= snap) {
      *(it - 1) = w;
    } else {
      grid.insert(it, w);
    }
  }
  const size_t m = grid.size();
  // Trapezoidal weights of the window average.
  std::vector<double> weight(m, 0.0);
  for (size_t k = 0; k + 1 < m; ++k) {
    if (grid[k] >= w0 && grid[k + 1] <= w1) {
      const double h = 0.5 * (grid[k + 1] - grid[k]) / (w1 - w0);
      weight[k] += h;
      weight[k + 1] += h;
    }
  }

  // Fixed blocks of particles (independent of the thread count); each block
  // sums its particles in index order, blocks are combined in block order.
  if (o.batch < 1 || o.batch > 4096) bad(fn + ": batch must lie in [1, 4096], got " + std::to_string(o.batch));
  const int batch = o.batch;
  res.batch = batch;
  const int nblocks = std::min(n, 32);
  const int per_block = (n + nblocks - 1) / nblocks;
  std::vector<double> avg_angle(n);
  std::vector<SymTensor> avg_a2(n);
  std::vector<long> steps(nblocks, 0);
  std::vector<double> drift(nblocks, 0.0);
  std::vector<std::vector<double>> block_series(o.series ? nblocks : 0);
  std::vector<std::string> errors(nblocks);
  const Flow flow{1.0, bretherton(o.aspect)};

#pragma omp parallel for schedule(dynamic, 1)
  for (int b = 0; b < nblocks; ++b) {
    try {
      const int i0 = b * per_block, i1 = std::min(n, i0 + per_block);
      if (i0 >= i1) continue;
      std::vector<double>* ser = nullptr;
      if (o.series) {
        block_series[b].assign(7 * m, 0.0);
        ser = &block_series[b];
      }
      // Batches of `batch` particles share one CVODE state vector (its norm
      // keeps every particle within the tolerances, see particle_max_wrms_norm).
      for (int j0 = i0; j0 < i1; j0 += batch) {
        const int count = std::min(batch, i1 - j0);
        Integrator ode(flow, o.tol, fn, count);
        ode.reset(&p0[j0]);
        std::vector<double> sum_angle(count, 0.0);
        std::vector<SymTensor> sum_a2(count, SymTensor{});
        for (size_t k = 0; k < m; ++k) {
          const double* y = ode.advance(grid[k]);
          for (int c = 0; c < count; ++c) {  // particles in index order
            Vec3 p{y[3 * c], y[3 * c + 1], y[3 * c + 2]};
            const double nn = norm(p);
            drift[b] = std::max(drift[b], std::fabs(nn - 1.0));
            p = normalised(p, nn);
            const double ang = projected_angle(p);
            const SymTensor a2 = outer(p);
            if (weight[k] != 0.0) {
              sum_angle[c] += weight[k] * ang;
              for (int q = 0; q < 6; ++q) sum_a2[c][q] += weight[k] * a2[q];
            }
            if (ser) {
              (*ser)[7 * k] += ang;
              for (int q = 0; q < 6; ++q) (*ser)[7 * k + 1 + q] += a2[q];
            }
          }
        }
        for (int c = 0; c < count; ++c) {
          avg_angle[j0 + c] = sum_angle[c];
          avg_a2[j0 + c] = sum_a2[c];
        }
        steps[b] += ode.steps();
      }
    } catch (const std::exception& e) {
      errors[b] = e.what();
    }
  }
  for (const auto& e : errors) {
    if (!e.empty()) throw std::runtime_error(e);
  }

  // Reductions in particle order.
  double sum = 0.0;
  SymTensor a2{}, a2i{};
  double ang0 = 0.0;
  for (int i = 0; i < n; ++i) {
    sum += avg_angle[i];
    for (int c = 0; c < 6; ++c) a2[c] += avg_a2[i][c];
    const SymTensor q = outer(p0[i]);
    for (int c = 0; c < 6; ++c) a2i[c] += q[c];
    ang0 += projected_angle(p0[i]);
  }
  res.mean_angle_deg = sum / n;
  double var = 0.0;
  for (int i = 0; i < n; ++i) var += (avg_angle[i] - res.mean_angle_deg) * (avg_angle[i] - res.mean_angle_deg);
  res.std_deg = std::sqrt(var / (n - 1));
  res.stderr_deg = res.std_deg / std::sqrt(static_cast<double>(n));
  for (int c = 0; c < 6; ++c) {
    res.a2[c] = a2[c] / n;
    res.a2_initial[c] = a2i[c] / n;
  }
  res.initial_angle_deg = ang0 / n;
  res.long_time_deg = jeffery_mean_projected_angle(o.aspect);
  for (double d : drift) res.max_norm_drift = std::max(res.max_norm_drift, d);
  for (long s : steps) res.steps += s;

  if (o.series) {
    res.series.resize(m);
    for (size_t k = 0; k < m; ++k) {
      double s[7] = {0, 0, 0, 0, 0, 0, 0};
      for (int b = 0; b < nblocks; ++b) {
        if (block_series[b].empty()) continue;
        for (int c = 0; c < 7; ++c) s[c] += block_series[b][7 * k + c];
      }
      res.series[k].strain = grid[k];
      res.series[k].angle_deg = s[0] / n;
      for (int c = 0; c < 6; ++c) res.series[k].a2[c] = s[1 + c] / n;
    }
  }
  return res;
}

}  // namespace slurry::reference
