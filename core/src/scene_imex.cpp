// The IMEX integrator (SceneConfig::integrator = Integrator::imex; issue 7,
// part 3): a linearly implicit Euler step. In these flows the explicit
// viscous limit 0.125 h^2 rho0 / eta lies far below the acoustic one (36x to
// 145x at the paper's Jeffery set-up), and at low Reynolds numbers the
// automatic sound speed (eta rate / (rho0 c0^2) <= 1e-3) puts the acoustic
// one far below what the flow needs too. Here neither binds: dt = safety *
// min(implicit_acoustic_factor * acoustic, 0.25 h / v_ref, force).
//
// One step (the explicit one is in scene.hpp):
//   1. predictor  x~ = x + v dt (bodies: drift with V, omega); t += dt; wrap;
//                 members from the body frame; particle shifting
//   2. neighbour search, density summation, equation of state at x~: a_p
//   3. solve      M v' = M v + dt m a_p + dt m L v' + dt m C (v' - v):
//                 L the scene's own viscous operator (any viscosity_model),
//                 C the pressure forces of the density change that moving
//                 by dt (v' - v) instead of dt v makes (density summation
//                 linearised: d rho_i = dt sum_j m_j (w_i - w_j) . grad W_ij,
//                 d p = (dp/drho) d rho), so x' = x + dt v' is what the
//                 pressure saw: backward Euler for the pressure too. A
//                 body's members move rigidly, so its unknowns are (V, omega)
//                 and its rows are its momentum balances (M_B V' = P + dt
//                 (F_p + F_v + F_c), I omega' = L + dt tau); constraint forces
//                 never appear.
//   4. corrector  x' = x~ + dt (v' - v); bodies X += dt dV, rotated by dt domega
//   5. a = a_p + L v' + C (v' - v); body F, tau and constraint forces, as
//      the explicit step's 8b.
// Why the pressure is in the solve: an explicit pressure with implicit
// viscosity (kick-drift-kick, viscous backward Euler; tried first) splits
// two forces that balance in Stokes flow, an error of order dt rho0 c0^2 /
// eta (the relaxation rate of the pressure in a viscous fluid): measured on
// the Jeffery ellipse (h = 0.2 mm, rho0 = 994), t90 9.7% long at dt =
// 0.9 x acoustic against the explicit step's 2.7%, and 3.2% only at 0.1 x
// acoustic. This step gives 2.73% at 0.9 x acoustic and 2.65% at 27x.
//
// The solve is for the increment over the guess v + dt (a_p + the last
// step's implicit accelerations): the increment is a periodic field with no
// Lees-Edwards jump, so the operator is linear and the images enter only
// through the residual of the guess. It is matrix-free BiCGSTAB (van der
// Vorst 1992; the stabilised operator is not exactly symmetric, so not CG),
// right-preconditioned (NearestLaplacian below, or the diagonal estimate
// m (1 + dt lambda); implicit_preconditioner), and stops when the largest residual in velocity units (|r_i| / m_i) is below
// implicit_tolerance * v_ref: the velocity error is then of that order,
// since (M - dt A)^-1 is bounded by M^-1 for dissipative A. A maximum, not
// an RMS over the cell, because the error sits next to the bodies, a small
// share of the particles. Sums are taken in fixed blocks, so the result does
// not depend on the thread count.
#include <omp.h>

#include <Eigen/IterativeLinearSolvers>
#include <algorithm>
#include <type_traits>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <sstream>

#include "format.hpp"
#include "slurry/scene.hpp"

namespace slurry {

namespace {
using detail::fmt;

// sum_k term(k), k < n, in fixed blocks summed in order.
template <class F>
double fixed_sum(long n, F&& term) {
  constexpr long kBlock = 4096;
  const long nb = (n + kBlock - 1) / kBlock;
  std::vector<double> part(static_cast<size_t>(nb), 0.0);
#pragma omp parallel for schedule(static)
  for (long b = 0; b < nb; ++b) {
    double s = 0;
    const long hi = std::min(n, (b + 1) * kBlock);
    for (long k = b * kBlock; k < hi; ++k) s += term(k);
    part[static_cast<size_t>(b)] = s;
  }
  double s = 0;
  for (double p : part) s += p;
  return s;
}

double dot(const std::vector<double>& a, const std::vector<double>& b) {
  return fixed_sum(static_cast<long>(a.size()), [&](long k) { return a[k] * b[k]; });
}

// The stabilised operator on an increment (jump 0) with its pressure
// correction: what viscous_stress(u, 0, &minv, dt) and
// forces<stabilised, false, implicit> compute, term for term, with every
// factor that depends only on the positions and densities taken once per
// solve instead of once per application:
//   pass 1: G_i = sum_j V_j (u_j - u_i) (x) grad_i W_ij M_i^-1,
//           S_i = eta (G + G^T - 2/d tr G I) M_i^-T / rho_i^2,
//           pi_i = dp_i / rho_i^2, dp_i = -(dp/drho)_i dt sum_j m_j (u_j - u_i) . grad_i W_ij;
//   pass 2: a_i = sum_j m_j ((S_i + S_j) - (pi_i + pi_j)) grad_i W_ij
//               + alpha (d + 2) 2 eta m_j / (rho_i rho_j) (dv . r_ij) / (r^2 + eps^2) grad_i W_ij,
//           dv = u_i - u_j - (G_i + G_j) r_ij / 2.
// Pass 2 is summed as S'_i g_i + c2_i u_i - q_i h_i + sum_j [m_j F S'_j r_ij
// - cf_ij (u_j . r_ij + r_ij . H_j r_ij) r_ij], S' = S - pi I, H = G / 2
// (h its symmetric part, packed), with g_i, c2_i and q_i (Moments below)
// taken once per solve. Taking the H_i half out (q_i) cut pass 2's samples
// by 11% (27-spheroid cell at h = 4 um, factor 30, one thread, perf: 17.2k
// against 19.5k per 400 applications; pass 1 unchanged at 9.7k).
// Per pair: m_j F, V_j F and the stabilisation's coefficient times F; per
// particle the pass-1 results side by side, so pass 2 reads one record per
// neighbour. An application is the solve's cost (BiCGSTAB makes two per
// iteration); at h = 0.05 mm the two passes were 59% of an imex step.
template <int D>
class StabilisedIncrement {
 public:
  void build(const NeighbourList<D>& nl, const std::vector<double>& m, const std::vector<double>& rho,
             const std::vector<Mat<D>>& minv, const std::vector<double>& slope, double eta, double alpha, double h,
             double dt, bool renormalised_pressure) {
    const int n = static_cast<int>(m.size());
    const size_t np = nl.index.size();
    nl_ = &nl;
    minv_ = &minv;
    eta_ = eta;
    renormalised_pressure_ = renormalised_pressure;
    for (int k = 0; k < D; ++k) r_[k].resize(np);
    mf_.resize(np);
    vf_.resize(np);
    cf_.resize(np);
    rho2_.resize(static_cast<size_t>(n));
    dp_coef_.resize(static_cast<size_t>(n));
    state_.resize(static_cast<size_t>(n));
    moments_.resize(static_cast<size_t>(n));
    const double eps2 = 0.01 * h * h;
    const double c = alpha * (D + 2) * 2.0 * eta;
#pragma omp parallel for schedule(static)
    for (int i = 0; i < n; ++i) {
      rho2_[i] = rho[i] * rho[i];
      dp_coef_[i] = -slope[i] * dt / rho2_[i];
      Moments& mo = moments_[i];
      mo.g = Vec<D>::Zero();
      mo.c2 = Mat<D>::Zero();
      mo.q = Eigen::Matrix<double, D, kSym>::Zero();
      for (int s = nl.list_begin[i]; s < nl.list_end[i]; ++s) {
        const int j = nl.index[s];
        const double f = nl.f[s];
        const Vec<D>& r = nl.d[s];
        for (int k = 0; k < D; ++k) r_[k][s] = r[k];
        mf_[s] = m[j] * f;
        vf_[s] = m[j] / rho[j] * f;
        cf_[s] = c * m[j] / (rho[i] * rho[j]) * f / (r.squaredNorm() + eps2);
        mo.g += mf_[s] * r;
        mo.c2.noalias() += (cf_[s] * r) * r.transpose();
        mo.q.noalias() += (cf_[s] * r) * quadratic_monomials(r).transpose();
      }
    }
  }
  // out = the increment's accelerations; members included (their rows are
  // the bodies' sums). Both passes take a particle's pairs two at a time,
  // one in each lane of a two-double vector (what SSE2, in every x86-64,
  // and NEON hold), the odd one last on its own: the scalar loops spent a
  // third of their instructions shuffling 3-vectors in and out of SSE2
  // registers. Measured side by side on one thread each (anisotropy,
  // factor 60, tolerance 1e-6): 27 bodies, 3 pairs, 0.0219-0.0228 against
  // 0.0234-0.0254 s per application (-8%); the paper's cell (287k
  // particles), 24 steps, 0.148 against 0.154 s (-3.6%).
  void apply(const std::vector<Vec<D>>& u, std::vector<Vec<D>>& out) {
    const NeighbourList<D>& nl = *nl_;
    const int n = static_cast<int>(state_.size());
    const int* const order = nl.order().data();
    const int* const index = nl.index.data();
    const double* r[D];
    for (int k = 0; k < D; ++k) r[k] = r_[k].data();
    const double* const mf = mf_.data();
    const double* const vf = vf_.data();
    const double* const cf = cf_.data();
#pragma omp parallel for schedule(static)
    for (int o = 0; o < n; ++o) {
      const int i = order[o];
      const Vec<D> ui = u[i];
      V2 A2[D][D] = {};
      V2 mdiv2 = {};
      int s = nl.list_begin[i];
      const int end = nl.list_end[i];
      for (; s + 1 < end; s += 2) {
        const Vec<D>& u0 = u[index[s]];
        const Vec<D>& u1 = u[index[s + 1]];
        V2 d[D], du[D];
        for (int k = 0; k < D; ++k) {
          d[k] = load2(r[k] + s);
          du[k] = V2{u0[k], u1[k]} - ui[k];
        }
        V2 along = du[0] * d[0];
        for (int k = 1; k < D; ++k) along += du[k] * d[k];
        mdiv2 += load2(mf + s) * along;
        const V2 w = load2(vf + s);
        for (int a = 0; a < D; ++a) {
          const V2 wa = w * du[a];
          for (int b = 0; b < D; ++b) A2[a][b] += wa * d[b];
        }
      }
      Mat<D> A;
      for (int a = 0; a < D; ++a)
        for (int b = 0; b < D; ++b) A(a, b) = A2[a][b][0] + A2[a][b][1];
      double mdiv = mdiv2[0] + mdiv2[1];
      if (s < end) {
        const Vec<D> uji = u[index[s]] - ui;
        Vec<D> d;
        for (int k = 0; k < D; ++k) d[k] = r[k][s];
        A.noalias() += (vf[s] * uji) * d.transpose();
        mdiv += mf[s] * uji.dot(d);
      }
      const Mat<D>& Minv = (*minv_)[i];
      const Mat<D> G = A * Minv;
      const Mat<D> T = eta_ * (G + G.transpose() - (2.0 / D) * G.trace() * Mat<D>::Identity());
      State& st = state_[i];
      st.S = T * Minv.transpose() / rho2_[i];
      if (renormalised_pressure_) {  // PressureGradient::renormalised: dp M^-T / rho^2
        st.S.noalias() -= (dp_coef_[i] * mdiv) * Minv.transpose();
      } else {
        st.S.diagonal().array() -= dp_coef_[i] * mdiv;
      }
      st.h = symmetric_part_packed(G);
      st.u = ui;
    }
#pragma omp parallel for schedule(static)
    for (int o = 0; o < n; ++o) {
      const int i = order[o];
      const State& si = state_[i];
      const Moments& mo = moments_[i];
      V2 a2[D] = {};
      int s = nl.list_begin[i];
      const int end = nl.list_end[i];
      for (; s + 1 < end; s += 2) {
        const State& s0 = state_[index[s]];
        const State& s1 = state_[index[s + 1]];
        V2 d[D];
        for (int k = 0; k < D; ++k) d[k] = load2(r[k] + s);
        // along = u_j . r + r . H_j r (H_j packed against r's monomials)
        V2 along = V2{s0.u[0], s1.u[0]} * d[0];
        for (int k = 1; k < D; ++k) along += V2{s0.u[k], s1.u[k]} * d[k];
        for (int k = 0; k < D; ++k) along += V2{s0.h[k], s1.h[k]} * (d[k] * d[k]);
        if constexpr (D == 2) {
          along += V2{s0.h[2], s1.h[2]} * (d[0] * d[1]);
        } else {
          along += V2{s0.h[3], s1.h[3]} * (d[0] * d[1]) + V2{s0.h[4], s1.h[4]} * (d[0] * d[2]) +
                   V2{s0.h[5], s1.h[5]} * (d[1] * d[2]);
        }
        const V2 m2 = load2(mf + s);
        const V2 ca = load2(cf + s) * along;
        for (int a = 0; a < D; ++a) {
          V2 Sd = V2{s0.S(a, 0), s1.S(a, 0)} * d[0];
          for (int b = 1; b < D; ++b) Sd += V2{s0.S(a, b), s1.S(a, b)} * d[b];
          a2[a] += m2 * Sd - ca * d[a];
        }
      }
      Vec<D> acc;
      for (int k = 0; k < D; ++k) acc[k] = a2[k][0] + a2[k][1];
      if (s < end) {
        const State& sj = state_[index[s]];
        Vec<D> d;
        for (int k = 0; k < D; ++k) d[k] = r[k][s];
        const double along = sj.u.dot(d) + quadratic_monomials(d).dot(sj.h);
        acc.noalias() += mf[s] * (sj.S * d) - (cf[s] * along) * d;
      }
      out[i] = acc + si.S * mo.g + mo.c2 * si.u - mo.q * si.h;
    }
  }

 private:
  // Two doubles, one pair in each lane (GCC's and Clang's vector extension).
  typedef double V2 __attribute__((vector_size(16)));
  static V2 load2(const double* p) {
    V2 v;
    std::memcpy(&v, p, sizeof v);
    return v;
  }
  // r . H r for a symmetric H depends on D (D + 1) / 2 numbers: H packed
  // as (H_00, H_11, [H_22,] 2 H_01[, 2 H_02, 2 H_12]) dotted with r's
  // monomials (r_0^2, r_1^2, [r_2^2,] r_0 r_1[, r_0 r_2, r_1 r_2]).
  static constexpr int kSym = D * (D + 1) / 2;
  using Sym = Eigen::Matrix<double, kSym, 1>;
  static Sym quadratic_monomials(const Vec<D>& r) {
    Sym q;
    if constexpr (D == 2) {
      q << r[0] * r[0], r[1] * r[1], r[0] * r[1];
    } else {
      q << r[0] * r[0], r[1] * r[1], r[2] * r[2], r[0] * r[1], r[0] * r[2], r[1] * r[2];
    }
    return q;
  }
  // (G / 2) symmetrised and packed: H = G / 2 enters only as r . H r.
  static Sym symmetric_part_packed(const Mat<D>& G) {
    Sym h;
    if constexpr (D == 2) {
      h << 0.5 * G(0, 0), 0.5 * G(1, 1), 0.5 * (G(0, 1) + G(1, 0));
    } else {
      h << 0.5 * G(0, 0), 0.5 * G(1, 1), 0.5 * G(2, 2), 0.5 * (G(0, 1) + G(1, 0)), 0.5 * (G(0, 2) + G(2, 0)),
          0.5 * (G(1, 2) + G(2, 1));
    }
    return h;
  }
  struct State {
    Mat<D> S;  // S_i - pi_i I (pi_i = dp_i / rho_i^2)
    Sym h;     // H_i = G_i / 2, packed
    Vec<D> u;  // u_i, so that pass 2 reads one record per neighbour
  };
  // Pass 2's sums over j of what depends on i alone, taken out of the pair
  // loop (the S_i and u_i terms): g_i = sum_j m_j F r_ij, c2_i = sum_j
  // cf_ij r_ij r_ij^T. Measured: pass 2 was 36% of an imex step at the full
  // anisotropy configuration (one thread, perf).
  // q_i = sum_j cf_ij r_ij (r_ij's monomials)^T carries the H_i half of
  // r . (H_i + H_j) r out of the loop too: sum_j cf_ij (r . H_i r) r_ij =
  // q_i h_i.
  struct Moments {
    Vec<D> g;
    Mat<D> c2;
    Eigen::Matrix<double, D, kSym> q;
  };
  std::vector<Moments> moments_;
  const NeighbourList<D>* nl_ = nullptr;
  const std::vector<Mat<D>>* minv_ = nullptr;
  double eta_ = 0;
  bool renormalised_pressure_ = false;  // the pressure change enters as dp M^-T, not dp I
  // Per pair, in the neighbour list's order: r_ij by component, m_j F,
  // V_j F and the stabilisation's coefficient times F, each in its own
  // array so that two neighbours' values load as one vector.
  // r_ij is copied next to the coefficients: reading it from the neighbour
  // list instead (half the memory) made the 2D Jeffery window at h = 0.05 mm
  // ~35% slower (median 7.0 s against 5.1 s over 6 alternating runs). The
  // copy costs (D + 3) doubles per pair: the full anisotropy configuration
  // (287k particles) peaks at 1.27 GB with imex against 0.54 GB explicit.
  std::vector<double> r_[D], mf_, vf_, cf_;
  std::vector<double> rho2_, dp_coef_;
  std::vector<State> state_;
};

// The preconditioner (implicit_preconditioner = "laplacian", the default):
// the fluid block of M - dt L - dt C replaced by a Morris (1997) Laplacian
// over each particle's nearest lattice neighbours,
//   (K z)_i = m_i z_i + dt sum_j c_ij (z_i - z_j),
//   c_ij = -2 eta_K m_i m_j F_ij / (rho_i rho_j) * (alpha_i + alpha_j) / 2,
// the same for each velocity component, rebuilt every step. Why it works:
// what BiCGSTAB is slow on is the long waves, where every viscous operator is
// eta lap; the short ones are damped by M anyway. eta_K = eta + dt rho0 c0^2
// (c0^2 = dp/drho at rho0): the pressure correction C is, at long waves,
// dt c0^2 grad div, the operator of a bulk viscosity dt rho0 c0^2, which
// outweighs eta where dt is above the pressure's viscous relaxation time
// eta / (rho0 c0^2). K is isotropic, so it carries that stiffness in every
// component where the real one acts on the compressive part only. Measured
// (2 threads, applications per step with eta_K = eta / eta + dt rho0 c0^2,
// the diagonal preconditioner in brackets): the full anisotropy
// configuration at factor 30 (287k particles, dt rho0 c0^2 / eta = 6.8)
// 59.1 / 33.0 (44.1), 8 steps; the same cell with 27 spheroids (46.7k
// particles, ratio 11.5) 98 / 48.8 (74.9); the reduced one at h = 8.75 um
// (ratio 28) 93.2 / 53.8 (64.0), 4 steps; the Jeffery ellipse at h = 0.05 mm,
// Re 0.1, factor 10 (ratio 1.7) 24.5 / 22.5 and factor 30 (ratio 4.5)
// 41.6 / 37.1; at a real density, ratio 0.03, 24.5 / 24.4. Twice and three
// times the pressure's share did up to 10% better or up to 38% worse,
// depending on the scene; on the 27-spheroid cell (ratio ~15) 0.3, 0.5, 0.7,
// 1 and 1.5 times it gave 60.6, 52.3, 51.4, 47 and 50.1. Carrying the
// grad-div part apart instead (a second, scalar factor; docs/integrators.md,
// "What else was tried") needs 35% fewer applications in a fluid without
// bodies and 50% more with them. alpha_i = (sum over all
// neighbours of -F r^2) / (the same over the kept ones) restores each row's
// second moment, so K has the full operator's viscosity at long waves.
// A body enters K by its translation, one more unknown per component: its
// members' velocities are V_B there, so a pair of a fluid particle and a
// member couples the particle to V_B, and a pair of members of two bodies
// couples the bodies (pairs inside one body move rigidly and carry no
// viscous force). Its rotation keeps the diagonal estimate: omega x r mixes
// the components. Without the translation (members held fixed), the crowded
// 3D scene below needed more applications than the diagonal (116 against
// 84 per step): there most of the fluid is near a body and moves with it.
// K is a symmetric, diagonally dominant M-matrix for any particle
// arrangement (a particle with no neighbour within the cut gets a diagonal
// row), which an incomplete Cholesky factorises without breakdown.
// The factor: an incomplete Cholesky factorisation of K over the neighbours
// within 1.5 dx (the first two lattice shells), in 2D and 3D, unknowns in
// the neighbour list's cell order so that the factor sees a local ordering.
//   3D: the exact factor fills in (a step took 12x longer than with the
//   diagonal, Jeffery spheroid, h = 0.2 mm). Measured on that scene: 32.5 ->
//   21.1 applications per step, a step 1.3-1.4x faster; within 1.2 dx 26.0,
//   within 1.8 dx 19.8 but slower; Eigen's default AMD ordering of the
//   incomplete factor gained nothing in wall time.
//   2D: an exact factor (sparse LDL^T, AMD ordering) of the first shell
//   (1.2 dx) was used first. Once the operator cost a third of what it had
//   (StabilisedIncrement above), the factor's solves and factorisation were
//   45% of a step, and the incomplete one is faster. Measured at the paper's
//   Jeffery set-up, h = 0.05 mm, factor 30, 98 steps on one thread: exact
//   within 1.2 dx 37.5 applications per step, 8.2 s; incomplete within
//   1.2 dx 57.8, 6.2 s; within 1.5 dx 46.7, 5.2 s; within 2.1 dx 48.4, 6.5 s.
// The factorisations and the solves are sequential, so the result does not
// depend on the thread count.
template <int D>
class NearestLaplacian {
 public:
  // unknown[i]: the row of fluid particle i (0 .. fluid_rows - 1), -1 for
  // members; body b's translation is row fluid_rows + b.
  void build(const NeighbourList<D>& nl, const std::vector<int>& unknown, int fluid_rows,
             const std::vector<int>& body_of, const std::vector<double>& body_mass, const std::vector<double>& m,
             const std::vector<double>& rho, double eta, double dt, double dx, const std::vector<int>& block_begin) {
    const int n = static_cast<int>(unknown.size());
    const int nb = static_cast<int>(body_mass.size());
    fluid_rows_ = fluid_rows;
    block_begin_ = block_begin;
    const double cut = 1.5 * dx, cut2 = cut * cut;
    alpha_.assign(static_cast<size_t>(n), 1.0);
    std::vector<double>& alpha = alpha_;
#pragma omp parallel for schedule(static)
    for (int i = 0; i < n; ++i) {
      double all = 0, kept = 0;
      for (int s = nl.list_begin[i]; s < nl.list_end[i]; ++s) {
        const double r2 = nl.d[s].squaredNorm();
        all -= nl.f[s] * r2;
        if (r2 < cut2) kept -= nl.f[s] * r2;
      }
      alpha[i] = kept > 0 ? all / kept : 1.0;
    }
    // K's lower triangle, assembled column by column in compressed form
    // (Eigen's incomplete Cholesky reads only that triangle): column c of
    // fluid particle i holds its diagonal m_i + dt sum_j c_ij and -dt c_ij
    // for each kept neighbour j of a higher row (a member's row is its
    // body's, fluid_rows + b, above every fluid row; members of one body
    // summed); the bodies' columns follow. Built in parallel, each column
    // from its own list in a fixed order, so K does not depend on the thread
    // count. Before, triplets and setFromTriplets over both triangles, a
    // sequential pass that was ~8% of an imex step on one thread (full
    // anisotropy configuration).
    const int rows = fluid_rows + nb;
    auto row = [&](int i) { return unknown[i] >= 0 ? unknown[i] : fluid_rows + body_of[i]; };
    auto coefficient = [&](int i, int j, int s) {
      return -dt * eta * m[i] * m[j] * nl.f[s] * (alpha[i] + alpha[j]) / (rho[i] * rho[j]);
    };
    auto kept = [&](int i, int j, int s, int bi) {
      const int bj = unknown[j] >= 0 ? -1 : body_of[j];
      return j != i && nl.d[s].squaredNorm() < cut2 && !(bi >= 0 && bi == bj);
    };
    particle_of_.resize(static_cast<size_t>(fluid_rows));
    for (int i = 0; i < n; ++i) {
      if (unknown[i] >= 0) particle_of_[unknown[i]] = i;
    }
    // Capacity per fluid column: the diagonal and every kept neighbour.
    start_.assign(static_cast<size_t>(fluid_rows) + 1, 0);
#pragma omp parallel for schedule(static)
    for (int c = 0; c < fluid_rows; ++c) {
      const int i = particle_of_[c];
      int k = 1;
      for (int s = nl.list_begin[i]; s < nl.list_end[i]; ++s) k += kept(i, nl.index[s], s, -1) ? 1 : 0;
      start_[c + 1] = k;
    }
    for (int c = 0; c < fluid_rows; ++c) start_[c + 1] += start_[c];
    slot_row_.resize(static_cast<size_t>(start_[fluid_rows]));
    slot_value_.resize(static_cast<size_t>(start_[fluid_rows]));
    count_.resize(static_cast<size_t>(fluid_rows));
#pragma omp parallel
    {
      std::vector<std::pair<int, double>> lower;
#pragma omp for schedule(static)
      for (int c = 0; c < fluid_rows; ++c) {
        const int i = particle_of_[c];
        double diag = m[i];
        lower.clear();
        for (int s = nl.list_begin[i]; s < nl.list_end[i]; ++s) {
          const int j = nl.index[s];
          if (!kept(i, j, s, -1)) continue;
          const double cij = coefficient(i, j, s);
          diag += cij;
          if (row(j) > c) lower.emplace_back(row(j), -cij);
        }
        std::stable_sort(lower.begin(), lower.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
        int at = start_[c];
        slot_row_[at] = c;
        slot_value_[at] = diag;
        for (size_t k = 0; k < lower.size(); ++k) {
          if (slot_row_[at] == lower[k].first) {
            slot_value_[at] += lower[k].second;  // members of one body
          } else {
            ++at;
            slot_row_[at] = lower[k].first;
            slot_value_[at] = lower[k].second;
          }
        }
        count_[c] = at - start_[c] + 1;
      }
    }
    // The bodies' columns: the diagonal M_B + dt sum over the members' kept
    // pairs, and the pairs of members of two bodies (b < b2: column b).
    std::vector<double> body_diag(body_mass);
    std::vector<std::map<int, double>> body_lower(static_cast<size_t>(nb));
    for (int i = 0; i < n; ++i) {
      if (unknown[i] >= 0) continue;
      const int bi = body_of[i];
      for (int s = nl.list_begin[i]; s < nl.list_end[i]; ++s) {
        const int j = nl.index[s];
        if (!kept(i, j, s, bi)) continue;
        const double cij = coefficient(i, j, s);
        body_diag[bi] += cij;
        if (unknown[j] < 0 && body_of[j] > bi) body_lower[bi][fluid_rows + body_of[j]] -= cij;
      }
    }
    long nnz = 0;
    for (int c = 0; c < fluid_rows; ++c) nnz += count_[c];
    for (int b = 0; b < nb; ++b) nnz += 1 + static_cast<long>(body_lower[b].size());
    Eigen::SparseMatrix<double>& K = K_;
    K.resize(rows, rows);
    K.resizeNonZeros(static_cast<Eigen::Index>(nnz));
    int* outer = K.outerIndexPtr();
    int* inner = K.innerIndexPtr();
    double* value = K.valuePtr();
    outer[0] = 0;
    for (int c = 0; c < fluid_rows; ++c) outer[c + 1] = outer[c] + count_[c];
#pragma omp parallel for schedule(static)
    for (int c = 0; c < fluid_rows; ++c) {
      std::copy_n(slot_row_.begin() + start_[c], count_[c], inner + outer[c]);
      std::copy_n(slot_value_.begin() + start_[c], count_[c], value + outer[c]);
    }
    for (int b = 0; b < nb; ++b) {
      const int c = fluid_rows + b;
      int at = outer[c];
      inner[at] = c;
      value[at++] = body_diag[b];
      for (const auto& [r, v] : body_lower[b]) {
        inner[at] = r;
        value[at++] = v;
      }
      outer[c + 1] = at;
    }
    factor_.compute(K);
    if (factor_.info() != Eigen::Success) {
      throw SimulationError("implicit solve: the Laplacian preconditioner's incomplete Cholesky factorisation failed");
    }
    const auto& L = factor_.matrixL();
    for (int c = 0; c < L.outerSize(); ++c) {
      if (!L.isCompressed() || L.outerIndexPtr()[c] == L.outerIndexPtr()[c + 1] ||
          L.innerIndexPtr()[L.outerIndexPtr()[c]] != c) {
        throw SimulationError("implicit solve: the preconditioner's factor is not in the expected column form");
      }
    }
    // The block sweeps need each block's columns to reach only its own rows
    // and the tail's; where a block reaches another (a separator too thin
    // for the factor's fill), the sweeps run in one sequence instead.
    const int blocks = static_cast<int>(block_begin_.size()) - 1;
    const int tail = block_begin_.back();
    bool separate = blocks > 1;
    for (int q = 0; q < blocks && separate; ++q) {
      for (int c = block_begin_[q]; c < block_begin_[q + 1] && separate; ++c) {
        for (int p = L.outerIndexPtr()[c] + 1; p < L.outerIndexPtr()[c + 1]; ++p) {
          const int r = L.innerIndexPtr()[p];
          if (r < tail && r >= block_begin_[q + 1]) {
            separate = false;
            break;
          }
        }
      }
    }
    if (!separate) block_begin_ = {0, tail};
    y_.resize(static_cast<size_t>(D) * (fluid_rows + nb));
  }
  // The blocks the triangular solves sweep side by side (1: one sequence).
  int blocks() const { return static_cast<int>(block_begin_.size()) - 1; }
  // out = K^-1 in over the fluid unknowns (D per particle, interleaved) and
  // the bodies' translations (D at body_at + stride * b).
  void solve(const std::vector<int>& unknown, long body_at, int stride, const std::vector<double>& in,
             std::vector<double>& out) {
    const int n = static_cast<int>(unknown.size());
    const int rows = static_cast<int>(y_.size()) / D;
    const int nb = rows - fluid_rows_;
#pragma omp parallel for schedule(static)
    for (int i = 0; i < n; ++i) {
      if (unknown[i] < 0) continue;
      for (int k = 0; k < D; ++k) y_[D * static_cast<long>(unknown[i]) + k] = in[D * i + k];
    }
    for (int b = 0; b < nb; ++b) {
      for (int k = 0; k < D; ++k) y_[D * static_cast<long>(fluid_rows_ + b) + k] = in[body_at + static_cast<long>(stride) * b + k];
    }
    factor_solve_interleaved();
#pragma omp parallel for schedule(static)
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < D; ++k) out[D * i + k] = unknown[i] < 0 ? 0.0 : y_[D * static_cast<long>(unknown[i]) + k];
    }
    for (int b = 0; b < nb; ++b) {
      for (int k = 0; k < D; ++k) out[body_at + static_cast<long>(stride) * b + k] = y_[D * static_cast<long>(fluid_rows_ + b) + k];
    }
  }

 private:
  // y_ = K^-1 y_ from the factor S K S ~ L L^T (S the factor's diagonal
  // scaling, natural ordering), the D components in one sweep over L:
  // Eigen's solve sweeps L once per component, and the sweeps are bound by
  // reading L. The unknowns are numbered block by block, then the tail (the
  // separators between the blocks, then the bodies): a block's columns reach
  // only its own rows and the tail's, so the blocks are swept side by side,
  // what each subtracts from the tail gathered apart and added in block
  // order (the result does not depend on the thread count), and the tail,
  // a few per cent of the rows, alone.
  void factor_solve_interleaved() {
    const auto& L = factor_.matrixL();  // lower, column-major, each column's diagonal first
    const auto& scale = factor_.scalingS();
    const int rows = static_cast<int>(L.outerSize());
    double* y = y_.data();
    const int blocks = static_cast<int>(block_begin_.size()) - 1;
    if (blocks == 1) {
      for (int c = 0; c < rows; ++c) {
        for (int k = 0; k < D; ++k) y[D * c + k] *= scale[c];
      }
      forward(0, rows, rows, y, nullptr);
      backward(0, rows, y);
      for (int c = 0; c < rows; ++c) {
        for (int k = 0; k < D; ++k) y[D * c + k] *= scale[c];
      }
      return;
    }
    const int tail = block_begin_.back();
    const long tail_values = static_cast<long>(D) * (rows - tail);
    tail_sum_.assign(static_cast<size_t>(blocks * tail_values), 0.0);
#pragma omp parallel for schedule(static, 1)
    for (int q = 0; q < blocks; ++q) {
      for (int c = block_begin_[q]; c < block_begin_[q + 1]; ++c) {
        for (int k = 0; k < D; ++k) y[D * c + k] *= scale[c];
      }
      forward(block_begin_[q], block_begin_[q + 1], tail, y, tail_sum_.data() + q * tail_values);
    }
    for (int c = tail; c < rows; ++c) {
      for (int k = 0; k < D; ++k) y[D * c + k] *= scale[c];
    }
    for (int q = 0; q < blocks; ++q) {
      const double* acc = tail_sum_.data() + q * tail_values;
      for (long k = 0; k < tail_values; ++k) y[D * static_cast<long>(tail) + k] += acc[k];
    }
    forward(tail, rows, rows, y, nullptr);
    backward(tail, rows, y);
#pragma omp parallel for schedule(static, 1)
    for (int q = 0; q < blocks; ++q) {
      backward(block_begin_[q], block_begin_[q + 1], y);
      for (int c = block_begin_[q]; c < block_begin_[q + 1]; ++c) {
        for (int k = 0; k < D; ++k) y[D * c + k] *= scale[c];
      }
    }
    for (int c = tail; c < rows; ++c) {
      for (int k = 0; k < D; ++k) y[D * c + k] *= scale[c];
    }
  }
  // L y = y over columns [from, to): rows below `tail` in place, rows from
  // `tail` on into acc (their own offsets from tail).
  void forward(int from, int to, int tail, double* y, double* acc) const {
    const auto& L = factor_.matrixL();
    const int* outer = L.outerIndexPtr();
    const int* inner = L.innerIndexPtr();
    const double* value = L.valuePtr();
    for (int c = from; c < to; ++c) {
      double yc[D];
      for (int k = 0; k < D; ++k) yc[k] = y[D * c + k] /= value[outer[c]];
      for (int p = outer[c] + 1; p < outer[c + 1]; ++p) {
        const int r = inner[p];
        double* yr = r < tail ? y + D * static_cast<long>(r) : acc + D * static_cast<long>(r - tail);
        for (int k = 0; k < D; ++k) yr[k] -= value[p] * yc[k];
      }
    }
  }
  // L^T y = y over columns [from, to), last first (the rows they reach,
  // theirs or the tail's, already solved).
  void backward(int from, int to, double* y) const {
    const auto& L = factor_.matrixL();
    const int* outer = L.outerIndexPtr();
    const int* inner = L.innerIndexPtr();
    const double* value = L.valuePtr();
    for (int c = to - 1; c >= from; --c) {
      double yc[D];
      for (int k = 0; k < D; ++k) yc[k] = y[D * c + k];
      for (int p = outer[c] + 1; p < outer[c + 1]; ++p) {
        const double* yr = y + D * static_cast<long>(inner[p]);
        for (int k = 0; k < D; ++k) yc[k] -= value[p] * yr[k];
      }
      for (int k = 0; k < D; ++k) y[D * c + k] = yc[k] / value[outer[c]];
    }
  }
  int fluid_rows_ = 0;
  std::vector<int> block_begin_;  // first row of each block, then of the tail
  std::vector<double> tail_sum_;  // per block: what its columns subtract from the tail's rows
  Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::NaturalOrdering<int>> factor_;
  std::vector<double> y_;  // D per unknown, interleaved
  std::vector<double> alpha_;
  Eigen::SparseMatrix<double> K_;
  std::vector<int> particle_of_, start_, count_, slot_row_;
  std::vector<double> slot_value_;
};
}  // namespace

namespace detail {
// What imex_solve allocates, kept from step to step: at the full anisotropy
// configuration (287k particles, 3D) the pair coefficients alone are ~0.45
// GB, and allocating, zeroing and faulting in the buffers afresh every step
// was ~13% of a step (perf, one thread). Every buffer is rebuilt or
// overwritten by each solve: nothing carries over from the last step.
template <int D>
struct ImexWorkspace {
  StabilisedIncrement<D> increment;
  NearestLaplacian<D> nearest;
  std::vector<Vec<D>> u, w, ac;
  std::vector<double> slope, mass, precond, speed;
  std::vector<int> unknown, group;
  std::vector<double> guess, r, x, rhat, p, vv, s, t, yh, zh, steady, r_steady;
};
}  // namespace detail

template <int D>
void Scene<D>::step_imex(double dt) {
  const int n = static_cast<int>(x_.size());
  const bool bodies = !bodies_.empty();
  if (bodies) prepare_bodies();
  const int nb = static_cast<int>(bodies_.size());
  // 1. predictor drift with v^n
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) x_[i] += dt * v_[i];
  for (int b = 0; b < nb; ++b) bodies_[b].rigid.drift(dt);
  t_ += dt;
  cell_.set_time(t_);
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) cell_.wrap(x_[i], v_[i]);
  if (bodies) bodies_place(0.0);
  if (config_.fluid.shifting > 0) shift_particles(dt);
  v_est_ = v_;
  // 2. pressure at the predicted positions
  evaluate_pressure();
  if (bodies) body_sums(false);
  // 3. the implicit velocity update; 4. the corrector drift
  std::vector<Vec<D>> V_old(static_cast<size_t>(nb));
  std::vector<Angular<D>> w_old(static_cast<size_t>(nb));
  for (int b = 0; b < nb; ++b) {
    V_old[b] = bodies_[b].rigid.velocity();
    w_old[b] = bodies_[b].rigid.angular_velocity();
  }
  imex_solve(dt);
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) {
    if (bodies && body_of_[i] >= 0) continue;
    x_[i] += dt * (v_[i] - v_est_[i]);
    cell_.wrap(x_[i], v_[i]);
  }
  for (int b = 0; b < nb; ++b) {
    auto& r = bodies_[b].rigid;
    r.correct_drift(r.velocity() - V_old[b], r.angular_velocity() - w_old[b], dt);
  }
  if (bodies) {
    bodies_place(0.0);
    body_sums();
    bodies_finish(0.0);
  }
  v_est_ = v_;
  ++steps_;
  last_dt_ = dt;
  check_state(dt);
}

template <int D>
detail::ImexWorkspace<D>& Scene<D>::workspace() {
  if (!imex_workspace_) imex_workspace_ = std::make_shared<detail::ImexWorkspace<D>>();
  return *imex_workspace_;
}

template <int D>
void Scene<D>::implicit_accelerations(const std::vector<Vec<D>>& u, double jump, const std::vector<Vec<D>>* u_old,
                                      double dt, std::vector<Vec<D>>& out) {
  viscous_accelerations(u, jump, out);
  corr_.resize(x_.size());
  if (u_old) {
    std::vector<Vec<D>>& diff = corr_;
    const int n = static_cast<int>(x_.size());
#pragma omp parallel for schedule(static)
    for (int i = 0; i < n; ++i) diff[i] = u[i] - (*u_old)[i];
    std::vector<Vec<D>>& ac = workspace().ac;
    ac.resize(x_.size());
    pressure_correction(diff, dt, ac);
#pragma omp parallel for schedule(static)
    for (int i = 0; i < n; ++i) out[i] += ac[i];
  } else {
    pressure_correction(u, dt, corr_);
    const int n = static_cast<int>(x_.size());
#pragma omp parallel for schedule(static)
    for (int i = 0; i < n; ++i) out[i] += corr_[i];
  }
}

template <int D>
void Scene<D>::imex_solve(double dt) {
  constexpr int A = D == 2 ? 1 : 3;  // angular unknowns per body
  constexpr int B = D + A;           // unknowns per body
  const int n = static_cast<int>(x_.size());
  const int nb = static_cast<int>(bodies_.size());
  const long nf = static_cast<long>(D) * n;
  const long N = nf + static_cast<long>(B) * nb;
  const double jump = cell_.velocity_jump();
  auto member = [&](int i) { return nb > 0 && body_of_[i] >= 0; };
  auto angular = [](const double* z) {
    if constexpr (D == 2) {
      return z[0];
    } else {
      return Vec<3>(z[0], z[1], z[2]);
    }
  };
  auto put_angular = [](const Angular<D>& w, double* z) {
    if constexpr (D == 2) {
      z[0] = w;
    } else {
      for (int k = 0; k < 3; ++k) z[k] = w[k];
    }
  };

  // Unknown weights: mass (the residual norm) and the diagonal preconditioner
  // (of the bodies' rows always, of the fluid's with "diagonal")
  // 1 / (mass (1 + dt lambda)), lambda ~ the viscous operator's diagonal per
  // unit mass on the lattice (0.5 / explicit limit), for a body scaled by the
  // share of its members that touch fluid.
  detail::ImexWorkspace<D>& ws = workspace();
  std::vector<double>& mass = ws.mass;
  std::vector<double>& precond = ws.precond;
  mass.assign(static_cast<size_t>(N), 0.0);
  precond.assign(static_cast<size_t>(N), 0.0);
  const double lambda = 0.5 / viscous_limit(config_.fluid.density);
  for (int i = 0; i < n; ++i) {
    if (member(i)) continue;
    for (int k = 0; k < D; ++k) {
      mass[D * i + k] = m_[i];
      precond[D * i + k] = 1.0 / (m_[i] * (1.0 + dt * lambda));
    }
  }
  std::vector<std::vector<Vec<D>>> offsets(static_cast<size_t>(nb));
  for (int b = 0; b < nb; ++b) {
    const auto& body = bodies_[b];
    const auto& r = body.rigid;
    auto& off = offsets[b];
    off.resize(body.members.size());
    double wet = 0, wet_r2 = 0, all_r2 = 0;
    for (size_t k = 0; k < body.members.size(); ++k) {
      off[k] = r.offset(k);
      const int i = body.members[k];
      bool touches = false;
      for (int s = neighbours_.list_begin[i]; s < neighbours_.list_end[i] && !touches; ++s) {
        touches = body_of_[neighbours_.index[s]] != b;
      }
      const double r2 = off[k].squaredNorm();
      all_r2 += r2;
      if (touches) {
        wet += 1;
        wet_r2 += r2;
      }
    }
    const double f_move = wet / static_cast<double>(body.members.size());
    const double f_turn = all_r2 > 0 ? wet_r2 / all_r2 : f_move;
    const long at = nf + static_cast<long>(B) * b;
    for (int k = 0; k < D; ++k) {
      mass[at + k] = r.mass();
      precond[at + k] = 1.0 / (r.mass() * (1.0 + dt * lambda * f_move));
    }
    for (int k = 0; k < A; ++k) {
      mass[at + D + k] = r.mean_inertia();
      precond[at + D + k] = 1.0 / (r.mean_inertia() * (1.0 + dt * lambda * f_turn));
    }
  }
  // The largest residual in velocity units: |r| / m for a fluid particle,
  // |r| / M_B for a body's velocity, |r| / sqrt(I M_B) for its rotation (the
  // rim speed at the radius of gyration). A maximum, not an RMS: the error
  // sits next to the bodies, a small share of the particles.
  std::vector<double>& speed = ws.speed;
  speed.assign(static_cast<size_t>(N), 0.0);
  for (long k = 0; k < N; ++k) speed[k] = mass[k] > 0 ? 1.0 / mass[k] : 0.0;
  for (int b = 0; b < nb; ++b) {
    const long at = nf + static_cast<long>(B) * b;
    for (int k = 0; k < A; ++k) speed[at + D + k] = 1.0 / std::sqrt(bodies_[b].rigid.mean_inertia() * bodies_[b].rigid.mass());
  }
  auto residual_norm = [&](const std::vector<double>& r) {
    double worst = 0;
#pragma omp parallel for schedule(static) reduction(max : worst)
    for (long k = 0; k < N; ++k) worst = std::max(worst, std::fabs(r[k]) * speed[k]);
    return worst;
  };

  const bool laplacian = resolved_preconditioner(config_) == ImplicitPreconditioner::nearest_laplacian;
  std::vector<int>& unknown = ws.unknown;
  NearestLaplacian<D>& nearest = ws.nearest;
  if (laplacian) {
    // The fluid unknowns in cell order, block by block, the separators after
    // them (see NearestLaplacian::factor_solve_interleaved): the cell's
    // layers along the last axis cut into `blocks` runs, each opening with a
    // separator of the layers that hold the factor's reach, 1.5 dx (the
    // kept neighbours'), so that no pair of particles in two blocks is kept.
    // Fewer blocks where the runs would be too thin to be worth it.
    const int layers = neighbours_.layers();
    const int sep = std::max(1, static_cast<int>(std::ceil(1.5 * config_.dx / neighbours_.layer_width() - 1e-9)));
    int blocks = std::max(1, config_.implicit_preconditioner_blocks);
    while (blocks > 1 && layers / blocks < 4 * sep) --blocks;
    std::vector<int>& group = ws.group;  // 0 .. blocks - 1, or blocks: a separator
    group.assign(static_cast<size_t>(n), 0);
    if (blocks > 1) {
      for (int i = 0; i < n; ++i) {
        const int l = neighbours_.layer_of(i);
        const int q = static_cast<int>(static_cast<long>(l) * blocks / layers);
        const int first = static_cast<int>((static_cast<long>(q) * layers + blocks - 1) / blocks);  // q's first layer
        group[i] = l - first < sep ? blocks : q;
      }
    }
    unknown.assign(static_cast<size_t>(n), -1);
    std::vector<int> block_begin(static_cast<size_t>(blocks) + 1, 0);
    int rows = 0;
    for (int g = 0; g <= (blocks > 1 ? blocks : 0); ++g) {
      if (g <= blocks && g > 0) block_begin[g] = rows;
      for (int i : neighbours_.order()) {
        if (!member(i) && group[i] == g) unknown[i] = rows++;
      }
    }
    block_begin[blocks] = blocks > 1 ? block_begin[blocks] : rows;
    std::vector<double> body_mass(static_cast<size_t>(nb));
    for (int b = 0; b < nb; ++b) body_mass[b] = bodies_[b].rigid.mass();
    // K's viscosity: the solvent's plus the pressure correction's over the
    // step, dt rho0 (dp/drho)(rho0) (see NearestLaplacian).
    const double rho0 = config_.fluid.density;
    const double eta_k = config_.fluid.viscosity + dt * rho0 * pressure_slope(rho0);
    nearest.build(neighbours_, unknown, rows, body_of_, body_mass, m_, rho_, eta_k, dt, config_.dx, block_begin);
    last_preconditioner_blocks_ = nearest.blocks();
  }
  // y = K^-1 z.
  auto precondition = [&](const std::vector<double>& z, std::vector<double>& y) {
    if (laplacian) {
      nearest.solve(unknown, nf, B, z, y);  // fluid and the bodies' translations
      for (int b = 0; b < nb; ++b) {
        for (int k = D; k < B; ++k) y[nf + B * b + k] = precond[nf + B * b + k] * z[nf + B * b + k];
      }
    } else {
#pragma omp parallel for schedule(static)
      for (long k = 0; k < N; ++k) y[k] = precond[k] * z[k];
    }
  };

  std::vector<Vec<D>>& u = ws.u;
  std::vector<Vec<D>>& w = ws.w;
  u.assign(static_cast<size_t>(n), Vec<D>::Zero());
  w.assign(static_cast<size_t>(n), Vec<D>::Zero());
  const std::vector<Mat<D>>& minv = imex_minv_;  // at these positions: evaluate_pressure's
  const bool stabilised = config_.fluid.viscosity_model == ViscosityModel::stabilised;
  StabilisedIncrement<D>& increment = ws.increment;
  if (stabilised) {
    std::vector<double>& slope = ws.slope;
    slope.resize(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) slope[i] = pressure_slope(rho_[i]);
    increment.build(neighbours_, m_, rho_, minv, slope, config_.fluid.viscosity, config_.fluid.stabilisation, config_.h,
                    dt, config_.fluid.pressure_gradient == PressureGradient::renormalised);
  }
  int applications = 0;
  // Member velocities from a body's (V, omega); `absolute`: the members'
  // wrapped images get the Lees-Edwards jump (an increment has none).
  auto set_members = [&](int b, const Vec<D>& V, const Angular<D>& om, bool absolute, std::vector<Vec<D>>& out) {
    const auto& body = bodies_[b];
    for (size_t k = 0; k < body.members.size(); ++k) {
      Vec<D> v = V + cross<D>(om, offsets[b][k]);
      if (absolute) {
        Vec<D> x = body.rigid.centre() + offsets[b][k];
        cell_.wrap(x, v);
      }
      out[body.members[k]] = v;
    }
  };
  // Body rows of (M - dt L) z: M_B V - dt F_v and I omega - dt tau_v, with
  // F_v, tau_v the sums of the members' viscous forces m_i w_i.
  auto body_rows = [&](int b, const Vec<D>& V, const Angular<D>& om, double* y) {
    const auto& body = bodies_[b];
    Vec<D> F = Vec<D>::Zero();
    Angular<D> tau{};
    if constexpr (D == 3) tau = Vec<3>::Zero();
    for (size_t k = 0; k < body.members.size(); ++k) {
      const Vec<D> f = m_[body.members[k]] * w[body.members[k]];
      F += f;
      tau += cross<D>(offsets[b][k], f);
    }
    const Vec<D> yV = body.rigid.mass() * V - dt * F;
    for (int k = 0; k < D; ++k) y[k] = yV[k];
    put_angular(body.rigid.angular_momentum_for(om) - dt * tau, y + D);
  };
  // u = the particle velocities of z (fluid components, then each body's V,
  // omega; members from their body, with the Lees-Edwards jump if `absolute`).
  auto unpack = [&](const std::vector<double>& z, bool absolute) {
#pragma omp parallel for schedule(static)
    for (int i = 0; i < n; ++i) {
      if (member(i)) continue;
      for (int k = 0; k < D; ++k) u[i][k] = z[D * i + k];
    }
    for (int b = 0; b < nb; ++b) {
      const double* zb = z.data() + nf + static_cast<long>(B) * b;
      set_members(b, Vec<D>(Eigen::Map<const Vec<D>>(zb)), angular(zb + D), absolute, u);
    }
  };
  // y = (M - dt L) z for an increment z.
  auto apply = [&](const std::vector<double>& z, std::vector<double>& y) {
    unpack(z, false);
    if (stabilised) {
      increment.apply(u, w);
    } else if (!fused_increment_accelerations(u, minv, dt, w)) {
      implicit_accelerations(u, 0.0, nullptr, dt, w);
    }
    ++applications;
#pragma omp parallel for schedule(static)
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < D; ++k) y[D * i + k] = member(i) ? 0.0 : m_[i] * (u[i][k] - dt * w[i][k]);
    }
    for (int b = 0; b < nb; ++b) {
      const double* zb = z.data() + nf + static_cast<long>(B) * b;
      body_rows(b, Vec<D>(Eigen::Map<const Vec<D>>(zb)), angular(zb + D), y.data() + nf + static_cast<long>(B) * b);
    }
  };

  // The right-hand side b = M v^n + dt m a_p (bodies: P^n + dt F_p,
  // L^n + dt tau_p) and the residual b - A v of a full velocity field v
  // (`field`: fluid components, then each body's V, omega) on the absolute
  // field, Lees-Edwards jump included; it leaves v in u (members from their
  // body) and its implicit accelerations L v + C (v - v^n) in w. v^n is in
  // v_est_ (the velocities the predictor drifted with, remapped by its wrap).
  const std::vector<Vec<D>>& v_old = v_est_;
  std::vector<double> body_rhs(static_cast<size_t>(B) * nb);
  for (int b = 0; b < nb; ++b) {
    const auto& body = bodies_[b];
    const Vec<D> P = body.rigid.momentum() + dt * body.Fp;
    for (int k = 0; k < D; ++k) body_rhs[B * b + k] = P[k];
    put_angular(body.rigid.angular_momentum() + dt * body.taup, body_rhs.data() + B * b + D);
  }
  auto residual_at = [&](const std::vector<double>& field, std::vector<double>& r_out) {
    unpack(field, true);
    implicit_accelerations(u, jump, &v_old, dt, w);
    ++applications;
#pragma omp parallel for schedule(static)
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < D; ++k) {
        r_out[D * i + k] = member(i) ? 0.0 : m_[i] * (v_old[i][k] + dt * a_p_[i][k] - u[i][k] + dt * w[i][k]);
      }
    }
    for (int b = 0; b < nb; ++b) {
      const long at = nf + static_cast<long>(B) * b;
      double y[B];
      body_rows(b, Vec<D>(Eigen::Map<const Vec<D>>(field.data() + at)), angular(field.data() + at + D), y);
      for (int k = 0; k < B; ++k) r_out[at + k] = body_rhs[B * b + k] - y[k];
    }
    return residual_norm(r_out);
  };
  // Two guesses, the one with the smaller residual kept (one application
  // of the increment operator more): v^n + dt a^n, the last step's velocity carried on with its
  // acceleration (a^n = a_, F^n, tau^n: the last step's, all at x^n), and
  // v^n, the quasi-steady one, in case the acceleration does not carry over
  // a step (dt above the period of what drives it). What both avoid is
  // mixing the new pressure with the old implicit forces, v^n + dt (a_p +
  // a^n - a_p^n), the guess until session 9: where dt is far above the
  // viscous and acoustic limits those are large and nearly cancel, and the
  // stiff operator multiplies what is left of their difference. Measured,
  // residual of the guesses (v^n + dt a^n / v^n / the old one) at the paper's
  // h = 0.05 mm Jeffery set-up (factor 30, v ~ 0.075 m/s, goal 7.5e-10 m/s):
  // ~1e-4 / ~3e-3 / ~0.1 m/s; in tiny_reynolds.lua (dt 7e5 x the viscous
  // limit, v ~ 7e-4 m/s, goal 7.5e-12 m/s) ~0.5 / ~0.2 / ~4e4 m/s, where
  // the old guess made the solve gain 16 digits, so that it lived on
  // rounding error and, at step 2272, failed.
  auto make_guess = [&](double carry, std::vector<double>& g) {
#pragma omp parallel for schedule(static)
    for (int i = 0; i < n; ++i) {
      if (member(i)) continue;
      for (int k = 0; k < D; ++k) g[D * i + k] = v_old[i][k] + carry * dt * a_[i][k];
    }
    for (int b = 0; b < nb; ++b) {
      const auto& rigid = bodies_[b].rigid;
      const Vec<D> Vg = rigid.velocity() + (carry * dt / rigid.mass()) * bodies_[b].F;
      const Angular<D> wg = rigid.angular_velocity_for(rigid.angular_momentum() + (carry * dt) * bodies_[b].tau);
      double* gb = g.data() + nf + static_cast<long>(B) * b;
      for (int k = 0; k < D; ++k) gb[k] = Vg[k];
      put_angular(wg, gb + D);
    }
  };
  std::vector<double>&guess = ws.guess, &r = ws.r, &x = ws.x, &rhat = ws.rhat, &p = ws.p, &vv = ws.vv, &s = ws.s,
                     &t = ws.t, &yh = ws.yh, &zh = ws.zh;
  for (std::vector<double>* z : {&guess, &r, &x, &rhat, &p, &vv, &s, &t, &yh, &zh, &ws.steady, &ws.r_steady}) {
    z->assign(static_cast<size_t>(N), 0.0);
  }
  double res = 0;
  {
    std::vector<double>&steady = ws.steady, &r_steady = ws.r_steady;
    make_guess(1.0, guess);
    res = residual_at(guess, r);
    // v^n's residual from the first one's: r(g2) = r(g1) - A (g2 - g1), the
    // difference a periodic field with no Lees-Edwards jump, so an
    // application of the increment operator (~1/3 the cost of residual_at's
    // full passes) does.
    make_guess(0.0, steady);
#pragma omp parallel for schedule(static)
    for (long k = 0; k < N; ++k) yh[k] = steady[k] - guess[k];
    apply(yh, zh);
#pragma omp parallel for schedule(static)
    for (long k = 0; k < N; ++k) r_steady[k] = r[k] - zh[k];
    const double res_steady = residual_norm(r_steady);
    if (res_steady < res) {
      res = res_steady;
      guess.swap(steady);
      r.swap(r_steady);
    }
  }

  // BiCGSTAB, right-preconditioned: A K^-1 (K x) = r, for the increment x
  // over the guess. Its residual is updated by recursion, which drifts from
  // the true b - A (guess + x) by rounding; the true one is what the step
  // gets (and what converged means): it comes free with the accelerations
  // at v' (residual_at), and where it is above the goal the solve restarts
  // from it with v' as the guess, at most max_refinements times.
  const double goal = config_.implicit_tolerance * (v_ref_ > 0 ? v_ref_ : 1.0);
  constexpr int max_refinements = 3;
  const double res0 = res;
  int iterations = 0, restarts = 0;
  const int max_it = config_.implicit_max_iterations;
  for (int refinement = 0;; ++refinement) {
    std::fill(x.begin(), x.end(), 0.0);
    std::fill(p.begin(), p.end(), 0.0);
    std::fill(vv.begin(), vv.end(), 0.0);
    rhat = r;
    double rho_old = 1, alpha = 1, omega = 1, recursive = res;
    while (recursive > goal) {
      if (iterations >= max_it) {
        std::ostringstream msg;
        msg << "implicit viscous solve did not converge in " << max_it << " BiCGSTAB iterations at step " << steps_ + 1
            << ", t = " << t_ << " s, dt = " << dt << " s (" << fmt(dt / limits().viscous)
            << " x the explicit viscous limit): residual " << recursive << " m/s from " << res0 << " m/s, goal " << goal
            << " m/s (implicit_tolerance " << config_.implicit_tolerance
            << " x v_ref); raise implicit_max_iterations or implicit_tolerance, or lower dt_safety";
        throw SimulationError(msg.str());
      }
      const double rho = dot(rhat, r);
      if (!std::isfinite(rho)) throw SimulationError("implicit viscous solve: non-finite residual at step " +
                                                     std::to_string(steps_ + 1) + " (t = " + fmt(t_) + " s)");
      if (rho == 0 || omega == 0) {
        // Breakdown: restart from the current residual.
        if (++restarts > 5) throw SimulationError("implicit viscous solve: BiCGSTAB broke down at step " +
                                                  std::to_string(steps_ + 1));
        rhat = r;
        std::fill(p.begin(), p.end(), 0.0);
        std::fill(vv.begin(), vv.end(), 0.0);
        rho_old = alpha = omega = 1;
        continue;
      }
      const double beta = (rho / rho_old) * (alpha / omega);
#pragma omp parallel for schedule(static)
      for (long k = 0; k < N; ++k) {
        p[k] = r[k] + beta * (p[k] - omega * vv[k]);
      }
      precondition(p, yh);
      apply(yh, vv);
      alpha = rho / dot(rhat, vv);
#pragma omp parallel for schedule(static)
      for (long k = 0; k < N; ++k) {
        s[k] = r[k] - alpha * vv[k];
        x[k] += alpha * yh[k];
      }
      ++iterations;
      recursive = residual_norm(s);
      if (recursive <= goal) break;
      precondition(s, zh);
      apply(zh, t);
      const double tt = dot(t, t);
      omega = tt > 0 ? dot(t, s) / tt : 0.0;
#pragma omp parallel for schedule(static)
      for (long k = 0; k < N; ++k) {
        x[k] += omega * zh[k];
        r[k] = s[k] - omega * t[k];
      }
      recursive = residual_norm(r);
      rho_old = rho;
    }
#pragma omp parallel for schedule(static)
    for (long k = 0; k < N; ++k) guess[k] += x[k];
    // v' = guess; u, w: v' and a_v + a_c there (also S_, G_ for the stress
    // and the shifting).
    res = residual_at(guess, r);
    if (res <= goal) break;
    if (refinement == max_refinements) {
      std::ostringstream msg;
      msg << "implicit viscous solve did not converge to its goal at step " << steps_ + 1 << ", t = " << t_
          << " s, dt = " << dt << " s (" << fmt(dt / limits().viscous)
          << " x the explicit viscous limit): the true residual stays at " << res
          << " m/s after " << max_refinements << " restarts from it (recursive residual " << recursive
          << " m/s, goal " << goal << " m/s, from " << res0
          << " m/s): the goal is below what rounding lets this step reach; raise implicit_tolerance (now "
          << config_.implicit_tolerance << " x v_ref) or lower implicit_acoustic_factor";
      throw SimulationError(msg.str());
    }
  }
  // The bodies' momenta from v' (at the predicted orientation); members
  // rigid.
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) {
    if (!member(i)) v_[i] = u[i];
  }
  for (int b = 0; b < nb; ++b) {
    const double* z = guess.data() + nf + static_cast<long>(B) * b;
    auto& rigid = bodies_[b].rigid;
    const Vec<D> V = Eigen::Map<const Vec<D>>(z);
    rigid.set_momenta(rigid.mass() * V, rigid.angular_momentum_for(angular(z + D)));
    set_members(b, rigid.velocity(), rigid.angular_velocity(), true, v_);
  }
  // The force limit sees the fluid's accelerations and (bodies_finish) the
  // bodies' rigid ones, not the members' SPH accelerations, which the
  // constraints cancel: those are ~eta rate / (rho h) at a body's surface
  // and held dt 10x below what the motion needs (measured: Jeffery ellipse,
  // h = 0.2 mm, Re 0.004).
  double amax2 = 0;
#pragma omp parallel for schedule(static) reduction(max : amax2)
  for (int i = 0; i < n; ++i) {
    a_[i] = a_p_[i] + w[i];
    if (!member(i)) amax2 = std::max(amax2, a_[i].squaredNorm());
  }
  a_max_ = std::sqrt(amax2);
  last_applications_ = applications;
}

#define SLURRY_IMEX_INSTANTIATE(D)                                                                          \
  template void Scene<D>::implicit_accelerations(const std::vector<Vec<D>>&, double, const std::vector<Vec<D>>*, \
                                                 double, std::vector<Vec<D>>&);
SLURRY_IMEX_INSTANTIATE(2)
SLURRY_IMEX_INSTANTIATE(3)
template detail::ImexWorkspace<2>& Scene<2>::workspace();
template detail::ImexWorkspace<3>& Scene<3>::workspace();
template void Scene<2>::step_imex(double);
template void Scene<3>::step_imex(double);
template void Scene<2>::imex_solve(double);
template void Scene<3>::imex_solve(double);

}  // namespace slurry
