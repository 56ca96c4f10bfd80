#include "format.hpp"
#include "slurry/scene.hpp"
#include "slurry/isa.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <numeric>
#include <sstream>

#include <unistd.h>

namespace slurry {

const char* to_string(KernelType k) {
  return k == KernelType::cubic_spline ? "cubic_spline" : "wendland_c2";
}
const char* to_string(ViscosityModel m) {
  switch (m) {
    case ViscosityModel::stabilised: return "stabilised";
    case ViscosityModel::stress_tensor: return "stress_tensor";
    case ViscosityModel::morris: return "morris";
    case ViscosityModel::central: return "central";
  }
  return "?";
}
const char* to_string(EquationOfState e) { return e == EquationOfState::linear ? "linear" : "tait"; }

const char* to_string(Integrator i) { return i == Integrator::imex ? "imex" : "explicit"; }
const char* to_string(AdvectiveSpeed a) { return a == AdvectiveSpeed::peculiar ? "peculiar" : "imposed"; }

double TimeStepLimits::chosen() const {
  return implicit ? std::min({acoustic_factor * acoustic, advective, force}) : std::min({acoustic, viscous, force});
}

const char* TimeStepLimits::binding() const {
  const double dt = chosen();
  if (force == dt) return "force";
  if (implicit) return advective == dt ? "advective" : "acoustic x factor";
  return viscous == dt ? "viscous" : "acoustic";
}

namespace {
using detail::fmt;
// The viscous compressibility criterion eta rate / (rho0 c0^2) of physics.md
// section 1: the automatic c0 meets it with equality, a given c0 above it
// draws a warning.
constexpr double kViscousCompression = 1e-3;
// A given c0 whose K = rho0 c0^2 / (eta rate) exceeds the automatic c0's 1000
// by this factor draws a warning in a scene with rigid bodies (Scene::run).
constexpr double kBodyStiffnessWarning = 2.0;

// x^g for the Tait equation: an integer exponent (the usual 7) by repeated
// squaring, five products instead of std::pow, which was 5% of the 2D
// benchmark's time; within a few ulp of pow.
inline double tait_power(double x, double g) {
  int k = static_cast<int>(g);
  if (k != g || k < 0 || k > 16) return std::pow(x, g);
  double result = 1.0;
  for (;;) {
    if (k & 1) result *= x;
    k >>= 1;
    if (k == 0) return result;
    x *= x;
  }
}
}  // namespace

template <int D>
Scene<D>::Scene(SceneConfig<D> config)
    : config_(std::move(config)),
      kernel_(CubicSpline<D>(1.0)) {
  const auto& f = config_.fluid;
  if (!(config_.dx > 0)) throw std::invalid_argument("dx must be > 0");
  if (!(config_.h > 0)) throw std::invalid_argument("h must be > 0");
  if (!(f.viscosity >= 0)) throw std::invalid_argument("fluid.viscosity must be >= 0");
  if (!(f.shifting >= 0)) throw std::invalid_argument("fluid.shifting must be >= 0");
  if (f.pressure_gradient == PressureGradient::renormalised) {
    if (f.viscosity_model != ViscosityModel::stabilised && f.viscosity_model != ViscosityModel::stress_tensor) {
      throw std::invalid_argument(
          "pressure_gradient = \"renormalised\" needs viscosity_model \"stabilised\" or \"stress_tensor\" "
          "(they compute the renormalisation matrix it uses)");
    }
  }
  if (!(config_.contact_range >= 0) || !std::isfinite(config_.contact_range)) {
    throw std::invalid_argument("contact_range must be >= 0 and finite");
  }
  if (config_.contact_range > 0) {
    if (!(config_.contact_force > 0) || !std::isfinite(config_.contact_force)) {
      throw std::invalid_argument("contact_force must be > 0 and finite where contact_range > 0");
    }
    if (config_.integrator == Integrator::imex) {
      throw std::invalid_argument("the contact repulsion (contact_range > 0) is not available with integrator = \"imex\"");
    }
  } else if (config_.contact_force != 0) {
    throw std::invalid_argument("contact_force needs contact_range > 0 (the gap below which the repulsion acts)");
  }
  if (!(f.density > 0)) throw std::invalid_argument("fluid.density must be > 0");
  for (int k = 0; k < D; ++k) {
    if (!(config_.box[k] > 0)) throw std::invalid_argument("box edges must be > 0");
  }
  if (config_.kernel == KernelType::cubic_spline) {
    kernel_ = CubicSpline<D>(config_.h);
  } else {
    kernel_ = WendlandC2<D>(config_.h);
  }
  cell_.L = config_.box;
  cell_.shear_rate = config_.shear_rate;
  if (!(config_.neighbour_skin >= 0)) throw std::invalid_argument("neighbour_skin must be >= 0");
  if (config_.integrator == Integrator::explicit_kdk && config_.neighbour_skin > 0) {
    // Each edge must exceed 2 (support + skin): the candidates then hold
    // each neighbour once, whatever the images.
    const double support = std::visit([](const auto& k) { return k.support(); }, kernel_);
    skin_ = std::min(config_.neighbour_skin * support, 0.999 * (0.5 * cell_.L.minCoeff() - support));
    if (!(skin_ > 1e-3 * support)) skin_ = 0;
  }
  place_lattice();
  set_masses();
  choose_sound_speed();
  if (config_.integrator == Integrator::imex) {
    if (!(config_.implicit_tolerance > 0)) throw std::invalid_argument("implicit_tolerance must be > 0");
    if (config_.implicit_max_iterations < 1) throw std::invalid_argument("implicit_max_iterations must be >= 1");
    if (config_.implicit_preconditioner_blocks < 1) throw std::invalid_argument("implicit_preconditioner_blocks must be >= 1");
    if (!(config_.implicit_acoustic_factor > 0)) throw std::invalid_argument("implicit_acoustic_factor must be > 0");
    a_p_.assign(x_.size(), Vec<D>::Zero());
  }
  evaluate(false);
}

// A scene too large for the machine is refused before it is allocated (a
// std::bad_alloc half-way through, or the kernel's OOM killer, names nothing).
// The estimate is a lower bound: the neighbour list's entries (index, image,
// d, W, F: 21 + 8 D bytes each, and with a skin the candidate's index, 4
// more, for the lattice sites within the support, plus the skin) and the
// particles' own x, v, v_est, a, rho, p, m; the passes' other arrays (and
// the imex solve's) come on top.
template <int D>
void Scene<D>::check_memory(size_t particles) const {
  const double q = (std::visit([](const auto& k) { return k.support(); }, kernel_) + skin_) / config_.dx;
  const int reach = static_cast<int>(std::ceil(q));
  double neighbours = 0;  // lattice sites at 0 < r < support: the list of a particle of the start
  for (int i = -reach; i <= reach; ++i) {
    for (int j = -reach; j <= reach; ++j) {
      for (int k = (D == 3 ? -reach : 0); k <= (D == 3 ? reach : 0); ++k) {
        const double r2 = static_cast<double>(i * i + j * j + k * k);
        if (r2 > 0 && r2 < q * q) neighbours += 1;
      }
    }
  }
  const double bytes = static_cast<double>(particles) * (neighbours * (21 + 8 * D + (skin_ > 0 ? 4 : 0)) + (4 * D + 3) * 8);
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page <= 0) return;
  const double memory = static_cast<double>(pages) * static_cast<double>(page);
  if (bytes > memory) {
    constexpr double GiB = 1024.0 * 1024.0 * 1024.0;
    throw std::invalid_argument("the lattice would hold " + std::to_string(particles) + " particles with ~" +
                                fmt(std::round(neighbours)) + " neighbours each, which need at least " +
                                fmt(bytes / GiB) + " GiB, more than this machine's " + fmt(memory / GiB) +
                                " GiB: raise dx or shrink the box");
  }
}

template <int D>
void Scene<D>::place_lattice() {
  std::array<int, D> n;
  size_t total = 1;
  for (int k = 0; k < D; ++k) {
    n[k] = static_cast<int>(std::lround(config_.box[k] / config_.dx));
    if (n[k] < 1) throw std::invalid_argument("box edge smaller than dx");
    const double spacing = config_.box[k] / n[k];
    if (std::fabs(spacing - config_.dx) > 1e-6 * config_.dx) {
      throw std::invalid_argument("box edge " + fmt(config_.box[k]) + " m is not a whole multiple of dx = " +
                                  fmt(config_.dx) + " m (" + fmt(config_.box[k] / config_.dx) +
                                  " spacings); choose dx = " + fmt(spacing) + " or another box");
    }
    total *= static_cast<size_t>(n[k]);
  }
  if (total > 200'000'000) throw std::invalid_argument("the lattice would hold " + std::to_string(total) + " particles, more than 200000000");
  check_memory(total);
  x_.resize(total);
  v_.assign(total, Vec<D>::Zero());
  id_.resize(total);
  std::iota(id_.begin(), id_.end(), 0);
  size_t idx = 0;
  if constexpr (D == 2) {
    for (int iy = 0; iy < n[1]; ++iy)
      for (int ix = 0; ix < n[0]; ++ix) x_[idx++] = Vec<D>((ix + 0.5) * config_.dx, (iy + 0.5) * config_.dx);
  } else {
    for (int iz = 0; iz < n[2]; ++iz)
      for (int iy = 0; iy < n[1]; ++iy)
        for (int ix = 0; ix < n[0]; ++ix)
          x_[idx++] = Vec<D>((ix + 0.5) * config_.dx, (iy + 0.5) * config_.dx, (iz + 0.5) * config_.dx);
  }
  if (config_.jitter > 0) {
    std::mt19937_64 rng(config_.seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (auto& p : x_) {
      for (int k = 0; k < D; ++k) p[k] += config_.jitter * config_.dx * u(rng);
      Vec<D> dummy = Vec<D>::Zero();
      cell_.wrap(p, dummy);
    }
  }
  using Start = typename SceneConfig<D>::Start;
  for (size_t i = 0; i < total; ++i) {
    if (config_.start == Start::shear) {
      v_[i][0] = cell_.shear_velocity(x_[i][1]);
    } else if (config_.start == Start::function) {
      v_[i] = config_.initial_velocity(x_[i]);
      for (int k = 0; k < D; ++k) {
        if (!std::isfinite(v_[i][k])) throw std::invalid_argument("initial_velocity returned a non-finite value");
      }
    }
  }
  v_est_ = v_;
  a_.assign(total, Vec<D>::Zero());
  rho_.assign(total, config_.fluid.density);
  p_.assign(total, 0.0);
  if (config_.fluid.viscosity_model == ViscosityModel::central) viscous_pressure_.assign(total, 0.0);
  const auto model = config_.fluid.viscosity_model;
  if (model == ViscosityModel::stress_tensor || model == ViscosityModel::stabilised) S_.assign(total, Mat<D>::Zero());
  if (model == ViscosityModel::stabilised) G_.assign(total, Mat<D>::Zero());
}

namespace {
// sum over the sites of a lattice of spacing dx around the origin (the origin
// included) of f(r), r the site's distance, out to the kernel's support.
template <int D, class K, class F>
double lattice_sum(const K& k, double dx, F&& f) {
  const int n = static_cast<int>(std::ceil(k.support() / dx)) + 1;
  const int nz = D == 3 ? n : 0;
  double s = 0;
  for (int a = -n; a <= n; ++a)
    for (int b = -n; b <= n; ++b)
      for (int c = -nz; c <= nz; ++c) s += f(std::sqrt(static_cast<double>(a * a + b * b + c * c)) * dx);
  return s;
}
}  // namespace

// Masses such that density summation on the unperturbed lattice gives rho0
// exactly (the kernel sum on a lattice is not exactly 1/dx^D): the lattice
// sum around a site, independent of any jitter applied to the positions.
template <int D>
void Scene<D>::set_masses() {
  const double dx = config_.dx;
  const double sum =
      std::visit([&](const auto& k) { return lattice_sum<D>(k, dx, [&](double r) { return k.W(r); }); }, kernel_);
  m_.assign(x_.size(), config_.fluid.density / sum);
  // The explicit diffusion limit scales with the diagonal of the discrete
  // viscous operator, ~ nu sum_j V_j |dW/dr| / r on the lattice. Relative to
  // the cubic spline at h = dx (where the textbook 0.125 h^2 rho/eta was
  // derived) it is larger for wider kernels and h > dx: the stability map
  // (reports/stability.md) found Wendland C2 at h = 1.3 dx stable only below
  // half the limit that holds for the cubic spline at h = dx.
  auto stiffness = [&](const auto& k) {
    return k.h * k.h * lattice_sum<D>(k, dx, [&](double r) {
             return r > 0 ? std::pow(dx, D) * std::fabs(k.dWdr(r)) / r : 0.0;
           });
  };
  viscous_stiffness_ = std::visit(stiffness, kernel_) / stiffness(CubicSpline<D>(dx));
}

// c0: the larger of 10 v_ref (density variations ~1%) and the viscous
// criterion eta gdot / (rho0 c0^2) <= 1e-3 (physics.md section 1).
template <int D>
void Scene<D>::choose_sound_speed() {
  double vmax = 0;
  for (const auto& v : v_) vmax = std::max(vmax, v.norm());
  if (cell_.sheared()) vmax = std::max(vmax, std::fabs(config_.shear_rate) * 0.5 * cell_.L[1]);
  v_ref_ = vmax;
  if (config_.fluid.sound_speed) {
    c0_ = *config_.fluid.sound_speed;
    if (!(c0_ > 0)) throw std::invalid_argument("fluid.sound_speed must be > 0");
    return;
  }
  if (vmax == 0) {
    throw std::invalid_argument(
        "the sound speed cannot be chosen automatically for a fluid at rest without shear: "
        "give fluid.sound_speed");
  }
  c0_ = automatic_sound_speed(config_.fluid.density);
}

template <int D>
double Scene<D>::automatic_sound_speed(double rho0) const {
  const double vmax = v_ref_;
  double rate = cell_.sheared() ? std::fabs(config_.shear_rate) : 2 * std::numbers::pi * vmax / cell_.L.minCoeff();
  return std::max(10.0 * vmax, std::sqrt((1.0 / kViscousCompression) * config_.fluid.viscosity * rate / rho0));
}

template <int D>
TimeStepLimits Scene<D>::limits_at_density(double rho0) const {
  const double c0 = config_.fluid.sound_speed ? c0_ : automatic_sound_speed(rho0);
  return limits_for(rho0, c0);
}

template <int D>
double Scene<D>::body_reynolds() const {
  if (config_.fluid.viscosity == 0) return std::numeric_limits<double>::infinity();
  double a = 0;
  for (const auto& b : bodies_) {
    for (size_t k = 0; k < b.rigid.size(); ++k) a = std::max(a, b.rigid.offset(k).norm() + 0.5 * config_.dx);
  }
  return std::fabs(config_.shear_rate) * a * a * config_.fluid.density / config_.fluid.viscosity;
}

template <int D>
TimeStepLimits Scene<D>::limits() const {
  return limits_for(config_.fluid.density, c0_);
}

template <int D>
TimeStepLimits Scene<D>::limits_for(double rho0, double c0) const {
  const double h = config_.h;
  TimeStepLimits l;
  l.acoustic = 0.25 * h / c0;
  l.viscous = viscous_limit(rho0);
  // The force limit sqrt(k h / a_max) caps a step's move under the largest
  // acceleration, dt^2 a_max, at k h: k = 1/16 is the explicit step's classic
  // 0.25 sqrt(h / a_max); the imex step lets it be set (its corrector moves a
  // fluid particle by exactly dt^2 a, docs/integrators.md).
  const bool imex = config_.integrator == Integrator::imex;
  const double k = imex ? config_.implicit_force_displacement : 1.0 / 16.0;
  l.force = a_max_ > 0 ? std::sqrt(k * h / a_max_) : std::numeric_limits<double>::infinity();
  // The contact spring: a pair of reduced mass m/2 oscillates at
  // omega = sqrt(2 k / m); 0.2 / omega keeps the leapfrog well inside its
  // stability bound (2 / omega) even before the pair is in range, where the
  // acceleration bound above sees nothing yet.
  if (config_.contact_range > 0 && std::isfinite(contact_mass_min_)) {
    const double stiffness = config_.contact_force / config_.contact_range;
    l.force = std::min(l.force, 0.2 * std::sqrt(0.5 * contact_mass_min_ / stiffness));
  }
  if (imex) {
    l.implicit = true;
    l.acoustic_factor = config_.implicit_acoustic_factor;
    double v_adv = v_ref_;
    if (config_.implicit_advective_speed == AdvectiveSpeed::peculiar) {
      // Relative to the imposed flow, plus that flow across a kernel support:
      // what bounds a neighbour's speed relative to a particle.
      const double support = std::visit([](const auto& k) { return k.support(); }, kernel_);
      double u2 = 0;
      const int n = static_cast<int>(x_.size());
#pragma omp parallel for schedule(static) reduction(max : u2)
      for (int i = 0; i < n; ++i) u2 = std::max(u2, peculiar_velocity(i).squaredNorm());
      v_adv = std::sqrt(u2) + std::fabs(config_.shear_rate) * support;
    }
    if (v_adv > 0) l.advective = 0.25 * h / v_adv;
  }
  return l;
}

template <int D>
double Scene<D>::viscous_limit(double rho0) const {
  const double h = config_.h;
  // The central operator's longitudinal damping at the grid scale is up to
  // (d + 2)/2 times Morris's (its pair force carries the (d + 2) factor along
  // r_ij), so its explicit diffusion limit is that much smaller.
  double eta_eff = config_.fluid.viscosity;
  if (config_.fluid.viscosity_model == ViscosityModel::central) eta_eff *= 0.5 * (D + 2);
  if (config_.fluid.viscosity_model == ViscosityModel::stabilised) {
    eta_eff *= 1.0 + 0.5 * (D + 2) * config_.fluid.stabilisation;
  }
  return eta_eff > 0 ? 0.125 * h * h * rho0 / (eta_eff * viscous_stiffness_) : std::numeric_limits<double>::infinity();
}

// V_i = m_i / rho_i of every particle into volume_ (scratch): the pair loops
// read V_j instead of dividing once per pair.
template <int D>
const double* Scene<D>::particle_volumes() {
  const int n = static_cast<int>(x_.size());
  volume_.resize(x_.size());
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) volume_[i] = m_[i] / rho_[i];
  return volume_.data();
}

template <int D>
SLURRY_ISA_CLONES void Scene<D>::density_summation(double w0) {
  if (neighbours_.half) {
    density_summation_half(w0);
    return;
  }
  const int n = static_cast<int>(x_.size());
  const auto& nl = neighbours_;
  const int* const order = neighbours_.order().data();  // the lists' storage order
#pragma omp parallel for schedule(static)
  for (int o = 0; o < n; ++o) {
    const int i = order[o];
    double rho = m_[i] * w0;
    for (int s = nl.list_begin[i]; s < nl.list_end[i]; ++s) rho += m_[nl.index[s]] * nl.w[s];
    rho_[i] = rho;
  }
}

// rho_i = m_i W(0) + sum_j m_j W_ij over a half list: each pair's W once,
// into both particles, the even chunks and then the odd ones
// (NeighbourList::chunks: a fixed order of the sums for any thread count).
template <int D>
SLURRY_ISA_CLONES void Scene<D>::density_summation_half(double w0) {
  const int n = static_cast<int>(x_.size());
  const auto& nl = neighbours_;
  const int* const order = nl.order().data();
  const int* const chunk = nl.chunks().data();
  const int* const begin = nl.list_begin.data();
  const int* const end = nl.list_end.data();
  const int* const index = nl.index.data();
  const double* const w = nl.w.data();
  const double* const m = m_.data();
  double* const rho = rho_.data();
#pragma omp parallel
  {
#pragma omp for schedule(static)
    for (int i = 0; i < n; ++i) rho[i] = m[i] * w0;
    const auto [c_lo, c_hi] = nl.thread_chunks();
    for (int phase = 0; phase < 2; ++phase) {
      for (int c = NeighbourList<D>::first_of_phase(c_lo, phase); c < c_hi; c += 2) {
        for (int o = chunk[c]; o < chunk[c + 1]; ++o) {
          const int i = order[o];
          const double mi = m[i];
          double rho_i = 0;
          for (int s = begin[i]; s < end[i]; ++s) {
            const int j = index[s];
            rho_i += m[j] * w[s];
            rho[j] += mi * w[s];
          }
          rho[i] += rho_i;
        }
      }
#pragma omp barrier
    }
  }
}

// Central model: the viscous pressure (1 + 2/d) eta div u, with
// rho_i div u_i = sum_j m_j (u_j - u_i) . grad_i W_ij. `jump`: the
// Lees-Edwards velocity jump of the field (0 for a velocity increment).
template <int D>
SLURRY_ISA_CLONES void Scene<D>::viscous_divergence(const std::vector<Vec<D>>& u, double jump) {
  require_full_lists("the velocity divergence");
  const int n = static_cast<int>(x_.size());
  const double bulk = (1.0 + 2.0 / D) * config_.fluid.viscosity;
  const Vec<D> jump_x = jump * Vec<D>::UnitX();  // (see forces: no partial write to u_ji)
  const auto& nl = neighbours_;
  const int* const order = neighbours_.order().data();  // the lists' storage order
#pragma omp parallel for schedule(static)
  for (int o = 0; o < n; ++o) {
    const int i = order[o];
    double mdiv = 0;
    for (int s = nl.list_begin[i]; s < nl.list_end[i]; ++s) {
      const int j = nl.index[s];
      const Vec<D> uji = u[j] - u[i] + nl.image[s] * jump_x;
      mdiv += m_[j] * nl.f[s] * uji.dot(nl.d[s]);
    }
    viscous_pressure_[i] = bulk * mdiv / rho_[i];
  }
}

template <int D>
void Scene<D>::equation_of_state() {
  const auto& f = config_.fluid;
  const int n = static_cast<int>(x_.size());
  const double c2 = c0_ * c0_;
  if (f.eos == EquationOfState::linear) {
#pragma omp parallel for schedule(static)
    for (int i = 0; i < n; ++i) p_[i] = c2 * (rho_[i] - f.density) + f.background_pressure;
  } else {
    const double B = f.density * c2 / f.tait_gamma;
#pragma omp parallel for schedule(static)
    for (int i = 0; i < n; ++i) {
      p_[i] = B * (tait_power(rho_[i] / f.density, f.tait_gamma) - 1.0) + f.background_pressure;
    }
  }
}

// dp/drho of the equation of state at rho (the imex solve's linearised pressure).
template <int D>
double Scene<D>::pressure_slope(double rho) const {
  const auto& f = config_.fluid;
  const double c2 = c0_ * c0_;
  return f.eos == EquationOfState::linear ? c2 : c2 * tait_power(rho / f.density, f.tait_gamma - 1);
}

// T_i = eta (G + G^T - 2/d tr G I), G = A M^-1 with
// A = sum_j V_j (v_j - v_i) (x) grad_i W_ij and M = sum_j V_j (x_j - x_i) (x) grad_i W_ij:
// the renormalised gradient, exact for linear velocity fields, so a rigid
// rotation has T = 0 exactly. The force pass uses S_i = T_i M_i^-T / rho_i^2:
// with the renormalised kernel gradient the pair virial of the viscous forces
// equals T (the lattice's M differs from I by ~2% at h = dx).
template <int D>
SLURRY_ISA_CLONES void Scene<D>::viscous_stress(const std::vector<Vec<D>>& u, double jump, const std::vector<Mat<D>>* minv,
                              double drho_dt) {
  require_full_lists("the viscous stress");
  const int n = static_cast<int>(x_.size());
  const double eta = config_.fluid.viscosity;
  const Vec<D> jump_x = jump * Vec<D>::UnitX();  // (see forces: no partial write to u_ji)
  const bool keep_gradient = !G_.empty();
  // imex: M^-1 depends on the positions only, so a solve passes it in; with
  // drho_dt > 0 the pass also gives the pressure change of moving by
  // drho_dt u (pressure_correction, fused: one pass over the pairs less).
  const bool density_change = drho_dt > 0;
  if (density_change) dp_.resize(x_.size());
  // The renormalised pressure gradient's P_ (PressureGradient): of p_ for
  // the full forces, of the pressure change dp_ for the imex solve's.
  const bool renormalised_p =
      (!minv || density_change) && config_.fluid.pressure_gradient == PressureGradient::renormalised;
  if (renormalised_p) P_.resize(x_.size());
  const int* const order = neighbours_.order().data();  // the lists' storage order
  const double* const vol = particle_volumes();
#pragma omp parallel for schedule(static)
  for (int o = 0; o < n; ++o) {
    const int i = order[o];
    Mat<D> A = Mat<D>::Zero(), M = Mat<D>::Zero();
    double mdiv = 0;  // sum_j m_j (u_j - u_i) . grad_i W_ij
    const auto& nl = neighbours_;
    for (int s = nl.list_begin[i]; s < nl.list_end[i]; ++s) {
      const int j = nl.index[s];
      const Vec<D>& d = nl.d[s];
      const Vec<D> gradW = nl.f[s] * d;
      const double Vj = vol[j];
      const Vec<D> uji = u[j] - u[i] + nl.image[s] * jump_x;
      A.noalias() += Vj * uji * gradW.transpose();
      if (!minv) M.noalias() -= Vj * d * gradW.transpose();
      if (density_change) mdiv += m_[j] * uji.dot(gradW);
    }
    const Mat<D> Minv = minv ? (*minv)[i] : Mat<D>(M.inverse());
    const Mat<D> G = A * Minv;
    const Mat<D> T = eta * (G + G.transpose() - (2.0 / D) * G.trace() * Mat<D>::Identity());
    S_[i] = T * Minv.transpose() / (rho_[i] * rho_[i]);
    if (keep_gradient) G_[i] = G;
    if (density_change) {
      dp_[i] = -pressure_slope(rho_[i]) * drho_dt * mdiv;
    }
    if (renormalised_p) P_[i] = ((density_change ? dp_[i] : p_[i]) / (rho_[i] * rho_[i])) * Minv.transpose();
  }
}

// imex: the renormalisation matrices M_i^-1 of viscous_stress at the current positions.
template <int D>
void Scene<D>::renormalisation(std::vector<Mat<D>>& minv) const {
  require_full_lists("the renormalisation");
  const int n = static_cast<int>(x_.size());
  minv.resize(x_.size());
  const int* const order = neighbours_.order().data();  // the lists' storage order
#pragma omp parallel for schedule(static)
  for (int o = 0; o < n; ++o) {
    const int i = order[o];
    Mat<D> M = Mat<D>::Zero();
    const auto& nl = neighbours_;
    for (int s = nl.list_begin[i]; s < nl.list_end[i]; ++s) {
      const Vec<D>& d = nl.d[s];
      M.noalias() -= (m_[nl.index[s]] / rho_[nl.index[s]]) * d * (nl.f[s] * d).transpose();
    }
    minv[i] = M.inverse();
  }
}

// Pair forces of eq. (1) on the velocity field u (Lees-Edwards jump `jump`),
// as accelerations into `out`: Part::all the pressure and viscous ones (the
// pressure part also into a_p_ when the IMEX integrator keeps it),
// Part::pressure or Part::viscous one of them. Returns max |out|.
template <int D>
template <ViscosityModel Model, bool Virial, ForcePart Part>
SLURRY_ISA_CLONES double Scene<D>::forces(const std::vector<Vec<D>>& u, double jump, std::vector<Vec<D>>& out) {
  static_assert(!Virial || Part == ForcePart::all);
  if constexpr (Model == ViscosityModel::morris && Part == ForcePart::all) {
    if (neighbours_.half) return morris_forces_half<Virial>(u, jump, out);
  }
  require_full_lists("the pair forces");
  constexpr bool pressure = Part != ForcePart::viscous, viscous = Part != ForcePart::pressure;
  // ForcePart::implicit: the viscous forces plus the pressure forces of dp_
  // (the pressure change of the imex solve), in one pass.
  const std::vector<double>& press = Part == ForcePart::implicit ? dp_ : p_;
  const int n = static_cast<int>(x_.size());
  const bool keep_pressure = Part == ForcePart::all && !a_p_.empty();
  // The renormalised pressure gradient (PressureGradient): P_ of press, from
  // viscous_stress (the stress models' full and implicit passes) or from
  // renormalised_pressure (imex: the pressure passes, whatever Model).
  const bool renormalised_p = pressure && config_.fluid.pressure_gradient == PressureGradient::renormalised &&
                              (Part == ForcePart::pressure || Model == ViscosityModel::stabilised ||
                               Model == ViscosityModel::stress_tensor);
  const double eta2 = 2.0 * config_.fluid.viscosity;  // eta_i + eta_j
  const double eps2 = 0.01 * config_.h * config_.h;
  const double alpha = config_.fluid.stabilisation;
  // The Lees-Edwards jump as a vector: v_ij in one vector expression (writing
  // its x component alone made the compiler store v_ij, overwrite half of it
  // and reload it whole, a store-forwarding stall on every pair).
  const Vec<D> jump_x = jump * Vec<D>::UnitX();
  double amax2 = 0;
  // Per-particle virials, summed afterwards in particle order: the stress
  // does not depend on the thread count.
  [[maybe_unused]] const bool classify = Virial && !body_of_.empty();
  if constexpr (Virial) {
    particle_virial_.resize(x_.size());
    pressure_virial_.resize(x_.size());
    if (classify) class_virial_.resize(x_.size());
  }
  const int* const order = neighbours_.order().data();  // the lists' storage order
  const double* const vol = particle_volumes();
  // Where nothing needs the pressure part apart (no virial, no kept a_p_),
  // the renormalised pressure and the viscous stress enter as one matrix
  // per particle, S - P: one matrix-vector product per pair less (the
  // stabilised pass had three).
  const bool fuse_p = renormalised_p && viscous && !Virial && !keep_pressure;
  const bool symmetric_p = pressure && !renormalised_p;  // p_i / rho_i^2 + p_j / rho_j^2
  if (symmetric_p) pressure_rho2_.resize(x_.size());
  const double* const pr2 = pressure_rho2_.data();
  if (fuse_p) stress_less_p_.resize(x_.size());
  const std::vector<Mat<D>>& stress = fuse_p ? stress_less_p_ : S_;
#pragma omp parallel
  {
#pragma omp for schedule(static)
    for (int i = 0; i < n; ++i) {
      if (symmetric_p) pressure_rho2_[i] = press[i] / (rho_[i] * rho_[i]);
      if (fuse_p) stress_less_p_[i] = S_[i] - P_[i];
    }
#pragma omp for schedule(static) reduction(max : amax2)
    for (int o = 0; o < n; ++o) {
      const int i = order[o];
      const double pi = symmetric_p ? pr2[i] : 0.0;
      // Morris and the damping: m_j (eta_i + eta_j) / (rho_i rho_j) = eta2_i V_j
      const double eta2_i = eta2 / rho_[i];
      double qi = 0;
      if constexpr (Model == ViscosityModel::central) qi = viscous_pressure_[i] / (rho_[i] * rho_[i]);
      Vec<D> ap = Vec<D>::Zero(), av = Vec<D>::Zero();
      [[maybe_unused]] Mat<D> local_vi = Mat<D>::Zero(), local_pi = Mat<D>::Zero();
      [[maybe_unused]] std::array<Mat<D>, 3> local_c{Mat<D>::Zero(), Mat<D>::Zero(), Mat<D>::Zero()};
      [[maybe_unused]] const int body_i = classify ? body_of_[i] : -1;
      const auto& nl = neighbours_;
      for (int s = nl.list_begin[i]; s < nl.list_end[i]; ++s) {
        const int j = nl.index[s];
        const int image = nl.image[s];
        const Vec<D>& d = nl.d[s];
        const double r2 = d.squaredNorm();
        const Vec<D> gradW = nl.f[s] * d;
        Vec<D> fp = Vec<D>::Zero(), fv = Vec<D>::Zero();
        if constexpr (pressure) {
          if (symmetric_p) {
            fp = -m_[j] * (pi + pr2[j]) * gradW;
          } else if (!fuse_p) {  // fused: in fv, through stress
            fp = -m_[j] * ((P_[i] + P_[j]) * gradW);
          }
        }
        const Vec<D> vij = u[i] - u[j] - image * jump_x;
        if constexpr (!viscous) {
        } else if constexpr (Model == ViscosityModel::morris) {
          // r_ij . grad_i W_ij = r dW/dr = F r^2
          fv = (eta2_i * vol[j] * nl.f[s] * r2 / (r2 + eps2)) * vij;
        } else if constexpr (Model == ViscosityModel::central) {
          const double qj = viscous_pressure_[j] / (rho_[j] * rho_[j]);
          fv = (m_[j] * ((D + 2) * eta2 / (rho_[i] * rho_[j]) * vij.dot(d) / (r2 + eps2) - (qi + qj))) * gradW;
        } else {
          fv = m_[j] * ((stress[i] + stress[j]) * gradW);
          if constexpr (Model == ViscosityModel::stabilised) {
            const Vec<D> dv = vij - 0.5 * (G_[i] + G_[j]) * d;
            fv += (alpha * (D + 2) * eta2_i * vol[j] * dv.dot(d) / (r2 + eps2)) * gradW;
          }
        }
        ap += fp;
        av += fv;
        if constexpr (Virial) {
          // sigma_ab = -(1/V) sum f_a r_b: for a non-symmetric stress (Morris)
          // xy is then the x-force per area across planes normal to y.
          local_pi.noalias() += (0.5 * m_[i]) * fp * d.transpose();
          local_vi.noalias() += (0.5 * m_[i]) * fv * d.transpose();
          if (classify) {
            const int body_j = body_of_[j];
            const int c = body_i < 0 ? (body_j < 0 ? -1 : 0) : (body_j < 0 ? 0 : (body_i == body_j ? 2 : 1));
            if (c >= 0) local_c[c].noalias() += (0.5 * m_[i]) * (fp + fv) * d.transpose();
          }
        }
      }
      out[i] = ap + av;
      if (keep_pressure) a_p_[i] = ap;
      if constexpr (Virial) {
        particle_virial_[i] = local_vi;
        pressure_virial_[i] = local_pi;
        if (classify) class_virial_[i] = local_c;
      }
      amax2 = std::max(amax2, out[i].squaredNorm());
    }
  }
  if constexpr (Virial) {
    sum_pair_virials();
    if (classify) {
      std::array<Mat<D>, 3> vir_c{Mat<D>::Zero(), Mat<D>::Zero(), Mat<D>::Zero()};
      for (int i = 0; i < n; ++i) {
        for (int c = 0; c < 3; ++c) vir_c[c] += class_virial_[i][c];
      }
      virial_.fluid_body = -vir_c[0] / cell_.volume();
      virial_.body_body = -vir_c[1] / cell_.volume();
      virial_.intra_body = -vir_c[2] / cell_.volume();
    }
  }
  return std::sqrt(amax2);
}

// eq. (1) with Morris's viscous term over a half list (half_lists_apply):
// pair (i, j) adds m_j X to a_i and -m_i X to a_j, with
// X = -(p_i / rho_i^2 + p_j / rho_j^2) grad_i W_ij
//     + (eta_i + eta_j) / (rho_i rho_j) F r^2 / (r^2 + eps^2) v_ij,
// the full pass's terms (forces), each pair's computed once.
template <int D>
template <bool Virial>
SLURRY_ISA_CLONES double Scene<D>::morris_forces_half(const std::vector<Vec<D>>& u, double jump, std::vector<Vec<D>>& out) {
  const int n = static_cast<int>(x_.size());
  const auto& nl = neighbours_;
  const int* const order = nl.order().data();
  const int* const chunk = nl.chunks().data();
  const double eta2 = 2.0 * config_.fluid.viscosity;  // eta_i + eta_j
  const double eps2 = 0.01 * config_.h * config_.h;
  const Vec<D> jump_x = jump * Vec<D>::UnitX();  // (see forces)
  pressure_rho2_.resize(x_.size());
  inverse_rho_.resize(x_.size());
  if constexpr (Virial) {
    particle_virial_.resize(x_.size());
    pressure_virial_.resize(x_.size());
  }
  double* const pr2 = pressure_rho2_.data();
  double* const inv_rho = inverse_rho_.data();
  const double* const m = m_.data();
  const Vec<D>* const up = u.data();
  Vec<D>* const a = out.data();
  // (Raw pointers: the writes to a_j could otherwise alias the list's
  // vectors and force their reloads on every pair.)
  const int* const begin = nl.list_begin.data();
  const int* const end = nl.list_end.data();
  const int* const index = nl.index.data();
  const signed char* const image = nl.image.data();
  const Vec<D>* const dp = nl.d.data();
  const double* const fp = nl.f.data();
  double amax2 = 0;
#pragma omp parallel
  {
#pragma omp for schedule(static)
    for (int i = 0; i < n; ++i) {
      inv_rho[i] = 1.0 / rho_[i];
      pr2[i] = p_[i] * inv_rho[i] * inv_rho[i];
      a[i] = Vec<D>::Zero();
    }
    const auto [c_lo, c_hi] = nl.thread_chunks();
    for (int phase = 0; phase < 2; ++phase) {
      for (int c = NeighbourList<D>::first_of_phase(c_lo, phase); c < c_hi; c += 2) {
        for (int o = chunk[c]; o < chunk[c + 1]; ++o) {
          const int i = order[o];
          const double mi = m[i], pi = pr2[i], eta2_i = eta2 * inv_rho[i];
          const Vec<D> ui = up[i];
          Vec<D> ai = Vec<D>::Zero();
          [[maybe_unused]] Mat<D> local_vi = Mat<D>::Zero(), local_pi = Mat<D>::Zero();
          for (int s = begin[i]; s < end[i]; ++s) {
            const int j = index[s];
            const Vec<D> d = dp[s];
            const double r2 = d.squaredNorm();
            const double f = fp[s];
            const Vec<D> vij = ui - up[j] - image[s] * jump_x;
            const Vec<D> xp = (-(pi + pr2[j]) * f) * d;
            const Vec<D> xv = (eta2_i * inv_rho[j] * f * r2 / (r2 + eps2)) * vij;
            const Vec<D> x = xp + xv;
            ai += m[j] * x;
            a[j] -= mi * x;
            if constexpr (Virial) {
              // The pair's virial, -f_ij (x) r_ij once (the full pass's two halves).
              local_pi.noalias() += (mi * m[j]) * xp * d.transpose();
              local_vi.noalias() += (mi * m[j]) * xv * d.transpose();
            }
          }
          a[i] += ai;
          if constexpr (Virial) {
            particle_virial_[i] = local_vi;
            pressure_virial_[i] = local_pi;
          }
        }
      }
#pragma omp barrier
    }
#pragma omp for schedule(static) reduction(max : amax2)
    for (int i = 0; i < n; ++i) amax2 = std::max(amax2, a[i].squaredNorm());
  }
  if constexpr (Virial) sum_pair_virials();
  return std::sqrt(amax2);
}

// sigma = -(1/V) sum_pairs f_ij (x) r_ij (the pair virial), from the force
// pass's per-particle parts, summed in particle order (thread-count free).
template <int D>
void Scene<D>::sum_pair_virials() {
  Mat<D> vir_p = Mat<D>::Zero(), vir_v = Mat<D>::Zero();
  for (size_t i = 0; i < x_.size(); ++i) {
    vir_p += pressure_virial_[i];
    vir_v += particle_virial_[i];
  }
  virial_.pressure = -vir_p / cell_.volume();
  virial_.viscous = -vir_v / cell_.volume();
}

// Where every pass the scene runs takes half lists (SceneConfig::half_lists).
template <int D>
bool Scene<D>::half_lists_apply() const {
  return config_.half_lists && config_.fluid.viscosity_model == ViscosityModel::morris && bodies_.empty() &&
         config_.integrator == Integrator::explicit_kdk;
}

template <int D>
void Scene<D>::require_full_lists(const char* pass) const {
  if (neighbours_.half) {
    throw std::logic_error(std::string(pass) + " needs full neighbour lists, but the scene built half lists "
                           "(Scene::half_lists_apply)");
  }
}

template <int D>
void Scene<D>::build_neighbours() {
  neighbours_.half = half_lists_apply();
  std::visit([&](const auto& kernel) { neighbours_.build(x_, cell_, kernel, skin_); }, kernel_);
  ++list_builds_;
  // imex: the corrector moves the particles after the list is built; with a
  // skin the candidates outlive their positions: the positions of the
  // search are kept for a checkpoint to rebuild the list from.
  if (config_.integrator == Integrator::imex || skin_ > 0) x_listed_ = x_;
  if (skin_ > 0) {
    xi_.assign(x_.size(), Vec<D>::Zero());
    x_checked_ = x_;
    t_listed_ = t_checked_ = t_;
  }
}

// With a skin (SceneConfig::neighbour_skin) the candidates hold every pair
// closer than support + skin at the search, and cover the neighbours while
// no pair from outside can have closed the skin. Separations change by the
// particles' displacements relative to the imposed shear flow (xi_, summed
// check by check with the minimum image, so a boundary crossing is no jump)
// plus the shear's own deformation of the pair, which moves a pair within
// support + skin by at most |rate| (support + skin) per unit time: the
// search runs again once 2 max |xi| + |rate| (support + skin) (t - t_listed)
// reaches the skin, and otherwise only the candidates' pair data are
// recomputed. Without a skin: the search at every call.
template <int D>
void Scene<D>::update_neighbours() {
  const int n = static_cast<int>(x_.size());
  if (skin_ == 0 || static_cast<int>(xi_.size()) != n || neighbours_.half != half_lists_apply()) {
    build_neighbours();
    return;
  }
  const double dt = t_ - t_checked_;
  double xi2 = 0;
#pragma omp parallel for schedule(static) reduction(max : xi2)
  for (int i = 0; i < n; ++i) {
    int image;
    Vec<D> moved = cell_.displacement(x_[i], x_checked_[i], image);
    if (cell_.sheared()) moved[0] -= cell_.shear_velocity(x_checked_[i][1] + 0.5 * moved[1]) * dt;
    xi_[i] += moved;
    x_checked_[i] = x_[i];
    xi2 = std::max(xi2, xi_[i].squaredNorm());
  }
  t_checked_ = t_;
  const double support = std::visit([](const auto& k) { return k.support(); }, kernel_);
  if (2 * std::sqrt(xi2) + std::fabs(config_.shear_rate) * (support + skin_) * (t_ - t_listed_) >= skin_) {
    build_neighbours();
  } else {
    std::visit([&](const auto& kernel) { neighbours_.refresh(x_, cell_, kernel); }, kernel_);
  }
}

template <int D>
void Scene<D>::evaluate(bool virial) {
  update_neighbours();
  const double w0 = std::visit([&](const auto& kernel) { return kernel.W(0.0); }, kernel_);
  density_summation(w0);
  equation_of_state();
  const double jump = cell_.velocity_jump();
  auto run_forces = [&]<ViscosityModel M>() {
    if (virial) {
      a_max_ = forces<M, true, ForcePart::all>(v_est_, jump, a_);
    } else {
      a_max_ = forces<M, false, ForcePart::all>(v_est_, jump, a_);
    }
  };
  switch (config_.fluid.viscosity_model) {
    case ViscosityModel::stabilised:
      viscous_stress(v_est_, jump);
      run_forces.template operator()<ViscosityModel::stabilised>();
      break;
    case ViscosityModel::stress_tensor:
      viscous_stress(v_est_, jump);
      run_forces.template operator()<ViscosityModel::stress_tensor>();
      break;
    case ViscosityModel::morris: run_forces.template operator()<ViscosityModel::morris>(); break;
    case ViscosityModel::central:
      viscous_divergence(v_est_, jump);
      run_forces.template operator()<ViscosityModel::central>();
      break;
  }
}

// imex: the viscous accelerations of an increment u plus the pressure
// forces of moving by dt u, two passes instead of four, for the
// stress_tensor model (the stabilised one has its own, StabilisedIncrement
// in scene_imex.cpp; Morris and central return false: the general path).
template <int D>
bool Scene<D>::fused_increment_accelerations(const std::vector<Vec<D>>& u, const std::vector<Mat<D>>& minv, double dt,
                                             std::vector<Vec<D>>& out) {
  switch (config_.fluid.viscosity_model) {
    case ViscosityModel::stress_tensor:
      viscous_stress(u, 0.0, &minv, dt);
      forces<ViscosityModel::stress_tensor, false, ForcePart::implicit>(u, 0.0, out);
      return true;
    default: return false;
  }
}

template <int D>
void Scene<D>::viscous_accelerations(const std::vector<Vec<D>>& u, double jump, std::vector<Vec<D>>& out) {
  switch (config_.fluid.viscosity_model) {
    case ViscosityModel::stabilised:
      viscous_stress(u, jump);
      forces<ViscosityModel::stabilised, false, ForcePart::viscous>(u, jump, out);
      break;
    case ViscosityModel::stress_tensor:
      viscous_stress(u, jump);
      forces<ViscosityModel::stress_tensor, false, ForcePart::viscous>(u, jump, out);
      break;
    case ViscosityModel::morris: forces<ViscosityModel::morris, false, ForcePart::viscous>(u, jump, out); break;
    case ViscosityModel::central:
      viscous_divergence(u, jump);
      forces<ViscosityModel::central, false, ForcePart::viscous>(u, jump, out);
      break;
  }
}

// imex step 3: neighbour search, density, pressure forces only (into a_p_).
template <int D>
void Scene<D>::evaluate_pressure() {
  build_neighbours();
  const double w0 = std::visit([&](const auto& kernel) { return kernel.W(0.0); }, kernel_);
  density_summation(w0);
  equation_of_state();
  // The renormalisation matrices at these positions: the solve's operator
  // uses them (imex_solve), and the renormalised pressure gradient here.
  std::vector<Mat<D>>& minv = imex_minv_;
  minv.clear();
  if (config_.fluid.viscosity_model == ViscosityModel::stabilised ||
      config_.fluid.viscosity_model == ViscosityModel::stress_tensor) {
    renormalisation(minv);
  }
  if (config_.fluid.pressure_gradient == PressureGradient::renormalised) renormalised_pressure(p_, minv);
  forces<ViscosityModel::morris, false, ForcePart::pressure>(v_est_, cell_.velocity_jump(), a_p_);
}

// P_i = p_i M_i^-T / rho_i^2 for a pressure pass (PressureGradient::renormalised).
template <int D>
void Scene<D>::renormalised_pressure(const std::vector<double>& p, const std::vector<Mat<D>>& minv) {
  const int n = static_cast<int>(x_.size());
  P_.resize(x_.size());
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) P_[i] = (p[i] / (rho_[i] * rho_[i])) * minv[i].transpose();
}

template <int D>
void Scene<D>::pressure_correction(const std::vector<Vec<D>>& w, double dt, std::vector<Vec<D>>& out) {
  require_full_lists("the pressure correction");
  // The density change of density summation when the particles move by dt w:
  // d rho_i = dt sum_j m_j (w_i - w_j) . grad_i W_ij, and d p_i = (dp/drho)_i d rho_i.
  const int n = static_cast<int>(x_.size());
  const auto& nl = neighbours_;
  dp_.resize(x_.size());
  const int* const order = neighbours_.order().data();  // the lists' storage order
#pragma omp parallel for schedule(static)
  for (int o = 0; o < n; ++o) {
    const int i = order[o];
    double drho = 0;
    for (int s = nl.list_begin[i]; s < nl.list_end[i]; ++s) {
      const int j = nl.index[s];
      drho += m_[j] * nl.f[s] * (w[i] - w[j]).dot(nl.d[s]);
    }
    dp_[i] = pressure_slope(rho_[i]) * dt * drho;
  }
  if (config_.fluid.pressure_gradient == PressureGradient::renormalised) renormalised_pressure(dp_, imex_minv_);
  // The pressure forces of d p (the pressure pass on the swapped array).
  std::swap(p_, dp_);
  forces<ViscosityModel::morris, false, ForcePart::pressure>(w, 0.0, out);
  std::swap(p_, dp_);
}

template <int D>
void Scene<D>::reevaluate() {
  for (size_t i = 0; i < x_.size(); ++i) cell_.wrap(x_[i], v_[i]);
  v_est_ = v_;
  xi_.clear();  // the positions may have jumped anywhere: search again
  evaluate(false);
}

template <int D>
void Scene<D>::step(double dt) {
  // (Not again before the next search: the numbering is still its order.)
  if (config_.renumber_every > 0 && steps_ > 0 && steps_ % config_.renumber_every == 0 &&
      list_builds_ != renumbered_build_) {
    renumber_particles();
    renumbered_build_ = list_builds_;
  }
  if (config_.integrator == Integrator::imex) {
    step_imex(dt);
  } else {
    step_explicit(dt);
  }
}

template <int D>
void Scene<D>::step_explicit(double dt) {
  const int n = static_cast<int>(x_.size());
  const double half = 0.5 * dt;
  const bool bodies = !bodies_.empty();
  if (bodies) prepare_bodies();
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) {
    v_[i] += half * a_[i];
    x_[i] += dt * v_[i];
  }
  if (bodies) bodies_kick_drift(half, dt);
  t_ += dt;
  cell_.set_time(t_);
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) {
    cell_.wrap(x_[i], v_[i]);
    v_est_[i] = v_[i] + half * a_[i];
  }
  if (bodies) bodies_place(half);
  if (config_.fluid.shifting > 0) shift_particles(dt);
  evaluate(false);
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) v_[i] += half * a_[i];
  if (bodies) bodies_finish(half);
  ++steps_;
  last_dt_ = dt;
  check_state(dt);
}

// SceneConfig::renumber_every: new particle s is old particle order[s], the
// order the last neighbour search stored the lists in (cell by cell), so the
// passes, which visit particles in that order, also read and write their
// arrays front to back, and a cell's neighbours sit in a few contiguous runs.
// Every array of state moves (the checkpoint's list, for_each_particle_array:
// the next step may read any of them, e.g. shifting the last evaluation's
// pair data), the members' indices and the neighbour list are relabelled, so
// the next step computes what it would have, up to the order of the sums.
template <int D>
void Scene<D>::renumber_particles() {
  const int n = static_cast<int>(x_.size());
  const std::vector<int>& order = neighbours_.order();  // relabelled last
  if (static_cast<int>(order.size()) != n) return;       // no list yet
  std::vector<int> new_of_old(static_cast<size_t>(n));
  for (int s = 0; s < n; ++s) new_of_old[order[s]] = s;
  for_each_particle_array([&](auto& a, const char*) {
    if (static_cast<int>(a.size()) != n) return;  // not used by this scene
    const auto old = a;
#pragma omp parallel for schedule(static)
    for (int s = 0; s < n; ++s) a[s] = old[order[s]];
  });
  for (auto& b : bodies_) {
    for (int& i : b.members) i = new_of_old[i];
  }
  neighbours_.relabel(new_of_old);
}

// Particle shifting (FluidConfig::shifting): shifts computed for all fluid
// particles from the previous pair data, then applied; members are not moved.
template <int D>
SLURRY_ISA_CLONES void Scene<D>::shift_particles(double dt) {
  const bool bodies = !body_of_.empty();
  const auto near_mode = config_.fluid.shifting_near_bodies;
  const bool away_none = config_.fluid.shifting_away_from_bodies == FluidConfig::AwayFromBodies::none;
  if (away_none && (!bodies || near_mode == FluidConfig::NearBodies::none)) return;  // nothing shifts
  const int n = static_cast<int>(x_.size());
  const double w_dx = std::visit([&](const auto& k) { return k.W(config_.dx); }, kernel_);
  const double coef = config_.fluid.shifting * config_.h * v_ref_ * dt;
  const double cap = 0.05 * config_.dx;
  const double inv_w_dx = 1.0 / w_dx;
  std::vector<Vec<D>> shift(n, Vec<D>::Zero());
  const auto& nl = neighbours_;
  const int* const order = neighbours_.order().data();  // the lists' storage order
  const double* const vol = particle_volumes();
  auto shift_of = [&](const Vec<D>& s) {
    Vec<D> dr = -coef * s;
    const double len = dr.norm();
    if (len > cap) dr *= cap / len;
    return dr;
  };
  if (nl.half) {
    // Each pair's term once, into both (d_ji = -d_ij), the even chunks and
    // then the odd ones (NeighbourList::chunks); a half list has no bodies.
    if (bodies) throw std::logic_error("particle shifting: half neighbour lists in a scene with bodies");
    const int* const chunk = nl.chunks().data();
    Vec<D>* const sum = shift.data();
#pragma omp parallel
    {
      const auto [c_lo, c_hi] = nl.thread_chunks();
      for (int phase = 0; phase < 2; ++phase) {
        for (int c = NeighbourList<D>::first_of_phase(c_lo, phase); c < c_hi; c += 2) {
          for (int o = chunk[c]; o < chunk[c + 1]; ++o) {
            const int i = order[o];
            Vec<D> s = Vec<D>::Zero();
            for (int k = nl.list_begin[i]; k < nl.list_end[i]; ++k) {
              const int j = nl.index[k];
              const double q = nl.w[k] * inv_w_dx;
              const Vec<D> g = ((1.0 + 0.2 * q * q * q * q) * nl.f[k]) * nl.d[k];
              s += vol[j] * g;
              sum[j] -= vol[i] * g;
            }
            sum[i] += s;
          }
        }
#pragma omp barrier
      }
#pragma omp for schedule(static)
      for (int i = 0; i < n; ++i) sum[i] = shift_of(sum[i]);
    }
  } else {
    // Whether a member lies within i's support matters only with a
    // non-default shifting_near_bodies or shifting_away_from_bodies.
    const bool tangential = bodies && near_mode == FluidConfig::NearBodies::tangential;
    const bool near_none = near_mode == FluidConfig::NearBodies::none;
    const bool classify = bodies && (tangential || near_none || away_none);
#pragma omp parallel for schedule(static)
    for (int o = 0; o < n; ++o) {
      const int i = order[o];
      if (bodies && body_of_[i] >= 0) continue;
      Vec<D> s = Vec<D>::Zero(), normal = Vec<D>::Zero();
      bool near = false;
      for (int k = nl.list_begin[i]; k < nl.list_end[i]; ++k) {
        const int j = nl.index[k];
        const double q = nl.w[k] * inv_w_dx;
        s += vol[j] * (1.0 + 0.2 * q * q * q * q) * nl.f[k] * nl.d[k];
        if (classify && body_of_[j] >= 0 && nl.w[k] > 0) {  // within the support, not only the skin
          near = true;
          if (tangential) normal += vol[j] * nl.f[k] * nl.d[k];
        }
      }
      if (near ? near_none : away_none) continue;  // FluidConfig::shifting_near/away_from_bodies: no shift
      const double nn = normal.squaredNorm();  // zero unless tangential
      if (nn > 0) s -= (s.dot(normal) / nn) * normal;  // FluidConfig::shifting_near_bodies
      shift[i] = shift_of(s);
    }
  }
  const bool grad = !G_.empty();
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) {
    if (shift[i].isZero(0)) continue;
    x_[i] += shift[i];
    if (grad) {
      const Vec<D> dv = G_[i] * shift[i];
      v_[i] += dv;
      v_est_[i] += dv;
    }
    Vec<D> x2 = x_[i];
    cell_.wrap(x_[i], v_[i]);
    cell_.wrap(x2, v_est_[i]);  // the same image for v_est
  }
}

template <int D>
std::string Scene<D>::worst_particle() const {
  size_t worst = 0;
  double worst_a = -1;
  for (size_t i = 0; i < x_.size(); ++i) {
    double a = a_[i].squaredNorm();
    if (!std::isfinite(a) || !std::isfinite(rho_[i])) {
      worst = i;
      break;
    }
    if (a > worst_a) {
      worst_a = a;
      worst = i;
    }
  }
  std::ostringstream s;
  s << "particle " << id_[worst] /* its number as built */ << " at (" << x_[worst].transpose() << ") m, v = (" << v_[worst].transpose()
    << ") m/s, |a| = " << a_[worst].norm() << " m/s^2, rho/rho0 = " << rho_[worst] / config_.fluid.density;
  return s.str();
}

template <int D>
void Scene<D>::check_state(double dt) const {
  std::string problem;
  if (!std::isfinite(a_max_)) problem = "non-finite acceleration";
  if (problem.empty()) {
    auto [lo, hi] = density_range();
    if (!(lo > 0.5 && hi < 1.5)) {
      problem = "density left [0.5, 1.5] rho0 (range " + fmt(lo) + " .. " + fmt(hi) +
                "): the fluid is too compressible (raise fluid.sound_speed) or the step too large";
    }
  }
  if (problem.empty() && steps_ % 16 == 0) {
    const double ref = 0.5 * m_[0] * static_cast<double>(x_.size()) * std::max(v_ref_ * v_ref_, 1e-300);
    const double ke = peculiar_kinetic_energy();
    if (!std::isfinite(ke) || ke > config_.runaway_factor * ref) {
      problem = "runaway kinetic energy: " + fmt(ke) + " J against the reference " + fmt(ref) + " J";
      // Early, inside the step limits and well below c0, it is more likely the
      // start than the step: a disordered start's density error ~ jitter is
      // released as sound of speed ~ c0 x that error, which a low viscosity does
      // not damp (measured: 5% jitter, c0 = 100 m/s, eta = 1 Pa s: 0.2 m/s = 50
      // v_ref at step 16, with dt at the acoustic limit; studies/stability_imex.lua).
      const double rms = v_ref_ * std::sqrt(ke / ref);  // ref = (1/2) M v_ref^2
      if (std::isfinite(ke) && steps_ <= 64 && rms < 0.1 * c0_ && dt <= limits().chosen() * (1 + 1e-9)) {
        problem += " (rms peculiar speed " + fmt(rms) + " m/s = " + fmt(rms / c0_) + " c0, at step " +
                   std::to_string(steps_) + " with dt inside its limits: more likely sound released by the initial "
                   "state, e.g. a jittered lattice's density error at this sound speed, than a time-step "
                   "instability; a smaller jitter, a lower fluid.sound_speed or a higher viscosity damps it)";
      }
    }
  }
  if (problem.empty() && steps_ % 16 == 0) {
    // A particle at the sound speed: weakly compressible SPH no longer holds
    // (run() refuses Mach >= 1 of the imposed flow; this catches it in flight).
    double v2 = 0;
    for (const auto& v : v_) v2 = std::max(v2, v.squaredNorm());
    if (std::sqrt(v2) >= c0_) {
      problem = "a particle reached the sound speed (|v| = " + fmt(std::sqrt(v2)) + " m/s, c0 = " + fmt(c0_) +
                " m/s, Mach >= 1): the flow is no longer weakly compressible; raise fluid.sound_speed";
    }
  }
  if (problem.empty()) return;
  const auto l = limits();
  std::ostringstream s;
  s << "simulation unstable at step " << steps_ << ", t = " << t_ << " s, dt = " << dt << " s: " << problem
    << ". Limits: acoustic " << l.acoustic << " s, viscous " << l.viscous << " s, force " << l.force
    << " s (c0 = " << c0_ << " m/s). Worst " << worst_particle();
  throw SimulationError(s.str());
}

template <int D>
std::pair<double, double> Scene<D>::density_range() const {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double r : rho_) {
    if (!std::isfinite(r)) return {std::nan(""), std::nan("")};
    lo = std::min(lo, r);
    hi = std::max(hi, r);
  }
  return {lo / config_.fluid.density, hi / config_.fluid.density};
}

template <int D>
RunStats Scene<D>::run(double t_end, std::optional<double> dt_user, double sample_every,
                       const std::function<void()>& on_sample, std::vector<std::string>* warnings) {
  RunHooks hooks;
  hooks.on_sample = on_sample;
  return run(t_end, dt_user, sample_every, hooks, warnings);
}

template <int D>
RunStats Scene<D>::run(double t_end, std::optional<double> dt_user, double sample_every, const RunHooks& hooks,
                       std::vector<std::string>* warnings) {
  const auto start = std::chrono::steady_clock::now();
  RunProgress p;
  if (hooks.resume) {
    p = *hooks.resume;
  } else {
    p.t0 = t_;
    p.t_end = t_end;
    p.stats.dt_min = std::numeric_limits<double>::infinity();
    auto [lo0, hi0] = density_range();
    p.stats.rho_min_ratio = lo0;
    p.stats.rho_max_ratio = hi0;
    // Weak compressibility (physics.md section 1): density variations go as
    // Mach^2 and as eta rate / (rho0 c0^2). The automatic c0 keeps both small;
    // a given one may not. Measured (tests/unit/test_extreme.cpp, ellipse in
    // a shear cell, strain 1): Mach 0.3: density 0.94 .. 1.03 rho0, spin
    // -1.6% against Mach 0.1; Mach 1: 0.86 .. 1.09, +2.7%; Mach 3: 0.78 ..
    // 1.21, +14%, with no blow-up to stop it: silently wrong, so refused.
    const double mach = c0_ > 0 ? v_ref_ / c0_ : std::numeric_limits<double>::infinity();
    if (mach >= 1.0) {
      throw SimulationError("Mach number v_ref/c0 = " + fmt(mach) + " >= 1 (largest imposed speed " + fmt(v_ref_) +
                            " m/s, fluid.sound_speed = " + fmt(c0_) +
                            " m/s): the flow is not weakly compressible and the run would be wrong without "
                            "blowing up (density range ~0.8 .. 1.2 rho0 and spin +14% measured at Mach 3); raise "
                            "fluid.sound_speed to at least 10 v_ref = " + fmt(10 * v_ref_) + " m/s");
    }
    if (mach > 0.1) {
      p.warnings.push_back("Mach number v_ref/c0 = " + fmt(mach) + " > 0.1 (fluid.sound_speed = " + fmt(c0_) +
                           " m/s, largest imposed speed " + fmt(v_ref_) +
                           " m/s): density variations ~Mach^2 = " + fmt(mach * mach) +
                           " and compressibility errors of a few % in forces and spin (measured: density 0.94 .. "
                           "1.03 rho0 and spin -1.6% at Mach 0.3); c0 >= 10 v_ref = " + fmt(10 * v_ref_) +
                           " m/s keeps them near 1%");
    }
    const double rate = std::fabs(config_.shear_rate);
    const double viscous_compression = config_.fluid.viscosity * rate / (config_.fluid.density * c0_ * c0_);
    if (viscous_compression > kViscousCompression * (1 + 1e-9)) {  // round-off: the automatic c0 sits exactly on it
      // Not an accuracy verdict: in the Jeffery sound-speed sweep (reports/jeffery.md)
      // the most accurate orbits had eta rate / (rho0 c0^2) = 1/42 .. 1/16.
      p.warnings.push_back("eta rate / (rho0 c0^2) = " + fmt(viscous_compression) +
                           " > 1e-3: the viscous stress compresses the fluid near bodies by about that fraction "
                           "(physics.md section 1); fluid.sound_speed >= " +
                           fmt(std::sqrt((1.0 / kViscousCompression) * config_.fluid.viscosity * rate / config_.fluid.density)) +
                           " m/s keeps it below 1e-3. Measured on the Jeffery ellipse (reports/jeffery.md, sound "
                           "speed sweep): the orbit was most accurate at 1/42 .. 1/16, not below 1e-3, while a "
                           "sphere's dilute stresslet falls with a softer fluid (reports/batchelor.md), so check "
                           "what your study measures against c0");
    }
    // The other side of that criterion: with rigid bodies a given c0 well
    // above the automatic one slows their rotation. Measured at h = 1.5 dx,
    // Re_p = 0.1 (reports/jeffery.md, 'The disk against the fluid's
    // stiffness'): the fluid's torque on a disk held at -rate/2 grows with K
    // = rho0 c0^2 / (eta rate) whatever the step, and a uniform background
    // pressure does not make it; the automatic c0 gives K = 1000.
    const double c0_auto = config_.fluid.sound_speed ? automatic_sound_speed(config_.fluid.density) : c0_;
    if (config_.fluid.sound_speed && !bodies_.empty() && rate > 0 &&
        viscous_compression < kViscousCompression / kBodyStiffnessWarning && c0_ > c0_auto * (1 + 1e-9)) {
      p.warnings.push_back("rho0 c0^2 / (eta rate) = " + fmt(1 / viscous_compression) + " > " +
                           fmt(kBodyStiffnessWarning / kViscousCompression) + " with rigid bodies (fluid.sound_speed = " +
                           fmt(c0_) + " m/s): a stiffer fluid slows the bodies' rotation instead of sharpening it. "
                           "Measured at h = 1.5 dx, Re_p = 0.1 (reports/jeffery.md, 'The disk against the fluid's "
                           "stiffness'): free disk 0.991 / 0.976 / 0.87 of -rate/2 at K = 1e3 / 1e4 / 1e5, the ellipse's "
                           "period +1.5% / +3.1% at K = 1e3 / 1e4; the automatic c0 (" +
                           fmt(c0_auto) + " m/s here) gives K = 1000 where its "
                           "viscous criterion sets it. A sphere's dilute stresslet goes the other way, rising with K "
                           "(reports/batchelor.md), so check what your study measures against c0");
    }
    if (config_.integrator == Integrator::imex && !dt_user) {
      // Measured (reports/jeffery.md, docs/integrators.md): imex orbits match
      // the explicit step's up to ~250x its viscous limit and drift from it
      // beyond (Jeffery ellipse, h = 0.1 mm: t90 0.4 points off at 330x,
      // 1.8 at 500x; h = 0.2 mm: none at 250x, 1.1 at 660x).
      const auto l = limits();
      const double ratio = config_.dt_safety * l.chosen() / l.viscous;
      if (ratio > 250) {
        p.warnings.push_back("imex dt = " + fmt(config_.dt_safety * l.chosen()) + " s is " + fmt(ratio) +
                             "x the explicit viscous limit: beyond ~250x the Jeffery orbit drifted from the explicit "
                             "step's (t90 0.4 points at 330x, 1.8 at 500x, docs/integrators.md); a lower "
                             "implicit_acoustic_factor (" + fmt(config_.implicit_acoustic_factor * 250 / ratio) +
                             " here) keeps dt below 250x");
      }
    }
    if (dt_user) {
      const double limit = limits().chosen();
      if (*dt_user > limit) {
        p.warnings.push_back("dt = " + fmt(*dt_user) + " s exceeds the stable limit " + fmt(limit) +
                             " s (acoustic " + fmt(limits().acoustic) + ", viscous " + fmt(limits().viscous) +
                             ", force " + fmt(limits().force) + ")");
      }
    }
  }
  if (warnings) warnings->insert(warnings->end(), p.warnings.begin(), p.warnings.end());
  RunStats& stats = p.stats;
  const double wall_before = stats.wall_time_s;  // earlier sessions of a resumed run
  const double tol = 1e-12 * std::max(1.0, std::fabs(t_end));
  double next_sample = p.t0 + p.sample_index * sample_every;
  auto sample_if_due = [&] {
    if (sample_every > 0 && hooks.on_sample && t_ >= next_sample - tol) {
      hooks.on_sample();
      ++p.sample_index;
      next_sample = p.t0 + p.sample_index * sample_every;
    }
  };
  // A resumed run took its start sample before the checkpoint.
  if (!hooks.resume) sample_if_due();
  while (t_ < t_end - tol) {
    double dt = dt_user ? *dt_user : config_.dt_safety * limits().chosen();
    double stop = t_end;
    if (sample_every > 0) stop = std::min(stop, next_sample);
    if (t_ + dt > stop - tol) dt = stop - t_;
    if (!(dt > 0)) dt = std::max(stop - t_, tol);
    step(dt);
    stats.operator_applications += last_applications_;
    stats.max_operator_applications = std::max(stats.max_operator_applications, last_applications_);
    stats.dt_min = std::min(stats.dt_min, dt);
    stats.dt_max = std::max(stats.dt_max, dt);
    ++stats.steps;
    if (stats.steps % 8 == 0) {
      auto [lo, hi] = density_range();
      stats.rho_min_ratio = std::min(stats.rho_min_ratio, lo);
      stats.rho_max_ratio = std::max(stats.rho_max_ratio, hi);
    }
    sample_if_due();
    if (hooks.after_step) {
      stats.wall_time_s =
          wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      hooks.after_step(p);
    }
  }
  double vmax = 0;
  for (const auto& v : v_) vmax = std::max(vmax, v.norm());
  stats.max_speed = std::max(vmax, v_ref_);
  stats.wall_time_s = wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (stats.steps == 0) stats.dt_min = 0;
  return stats;
}

template <int D>
std::vector<double> Scene<D>::shear_rates() const {
  std::vector<double> out;
  if (G_.empty()) return out;
  out.resize(G_.size());
  for (size_t i = 0; i < G_.size(); ++i) {
    const Mat<D> E = 0.5 * (G_[i] + G_[i].transpose());
    out[i] = std::sqrt(2.0 * E.squaredNorm());  // gamma_dot = sqrt(2 E:E); simple shear gives the rate
  }
  return out;
}

template <int D>
StressParts<D> Scene<D>::stress() {
  if (!bodies_.empty()) prepare_bodies();
  evaluate(true);
  StressParts<D> s = virial_;
  Mat<D> kin = Mat<D>::Zero();
  for (size_t i = 0; i < x_.size(); ++i) {
    Vec<D> u = v_[i];
    u[0] -= cell_.shear_velocity(x_[i][1]) * (cell_.sheared() ? 1.0 : 0.0);
    kin.noalias() += m_[i] * u * u.transpose();
  }
  s.kinetic = -kin / cell_.volume();
  for (size_t b = 0; b < bodies_.size(); ++b) s.bodies += body_stresslet(b);
  s.bodies /= cell_.volume();
  if (config_.contact_range > 0) {
    for (const auto& c : contacts()) s.contacts.noalias() -= c.F * c.r.transpose();
    s.contacts /= cell_.volume();
  }
  return s;
}

template <int D>
std::vector<std::pair<double, double>> Scene<D>::velocity_profile(int nbins) const {
  if (nbins < 1) throw std::invalid_argument("velocity_profile needs at least one bin");
  std::vector<double> sum(nbins, 0.0), count(nbins, 0.0);
  const double Ly = cell_.L[1];
  for (size_t i = 0; i < x_.size(); ++i) {
    int b = std::clamp(static_cast<int>(x_[i][1] / Ly * nbins), 0, nbins - 1);
    sum[b] += v_[i][0];
    count[b] += 1;
  }
  std::vector<std::pair<double, double>> out;
  for (int b = 0; b < nbins; ++b) {
    out.emplace_back((b + 0.5) * Ly / nbins, count[b] > 0 ? sum[b] / count[b] : std::nan(""));
  }
  return out;
}

template <int D>
double Scene<D>::peculiar_kinetic_energy() const {
  double e = 0;
  for (size_t i = 0; i < x_.size(); ++i) e += 0.5 * m_[i] * peculiar_velocity(static_cast<int>(i)).squaredNorm();
  return e;
}

template <int D>
double Scene<D>::kinetic_energy() const {
  double e = 0;
  for (size_t i = 0; i < x_.size(); ++i) e += 0.5 * m_[i] * v_[i].squaredNorm();
  return e;
}

template <int D>
Vec<D> Scene<D>::total_momentum() const {
  Vec<D> p = Vec<D>::Zero();
  for (size_t i = 0; i < x_.size(); ++i) p += m_[i] * v_[i];
  return p;
}

template <int D>
double Scene<D>::reynolds() const {
  if (config_.fluid.viscosity == 0) return std::numeric_limits<double>::infinity();
  return config_.fluid.density * v_ref_ * cell_.L.minCoeff() / config_.fluid.viscosity;
}

template <int D>
double Scene<D>::mean_neighbours() const {
  const double listed = static_cast<double>(neighbours_.pairs()) * (neighbours_.half ? 2.0 : 1.0);
  return x_.empty() ? 0.0 : listed / static_cast<double>(x_.size());
}

template <int D>
double Scene<D>::min_pair_distance() const {
  double dmin2 = std::numeric_limits<double>::infinity();
  const int n = static_cast<int>(x_.size());
#pragma omp parallel for schedule(static) reduction(min : dmin2)
  for (int i = 0; i < n; ++i) {
    for (int s = neighbours_.list_begin[i]; s < neighbours_.list_end[i]; ++s) {
      dmin2 = std::min(dmin2, neighbours_.d[s].squaredNorm());
    }
  }
  return std::sqrt(dmin2) / config_.dx;
}

template <int D>
double Scene<D>::velocity_noise() const {
  double sum = 0;
  for (size_t i = 0; i < x_.size(); ++i) {
    Vec<D> u = v_[i];
    if (cell_.sheared()) u[0] -= cell_.shear_velocity(x_[i][1]);
    sum += u.squaredNorm();
  }
  return std::sqrt(sum / static_cast<double>(std::max<size_t>(1, x_.size())));
}

template <int D>
double Scene<D>::fluid_disorder() const {
  const int n = static_cast<int>(x_.size());
  const auto& nl = neighbours_;
  std::vector<Vec<D>> grad(x_.size(), Vec<D>::Zero());
  for (int i = 0; i < n; ++i) {
    const double vol_i = m_[i] / rho_[i];
    for (int k = nl.list_begin[i]; k < nl.list_end[i]; ++k) {
      const int j = nl.index[k];
      grad[i] += (m_[j] / rho_[j] * nl.f[k]) * nl.d[k];
      if (nl.half) grad[j] -= (vol_i * nl.f[k]) * nl.d[k];  // d_ji = -d_ij
    }
  }
  double sum = 0;
  int fluid = 0;
  for (int i = 0; i < n; ++i) {
    if (!body_of_.empty() && body_of_[i] >= 0) continue;
    sum += grad[i].squaredNorm();
    ++fluid;
  }
  return config_.h * std::sqrt(sum / std::max(1, fluid));
}

template class Scene<2>;
template class Scene<3>;

}  // namespace slurry
