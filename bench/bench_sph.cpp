// Throughput benchmark (issue 3): particle-steps per second per core for the
// LAMMPS peer's cases (../shared/peers/lammps/): periodic box, lattice
// spacing dx, cubic spline with h = 1.3 dx (support 2.6 dx: 20 neighbours in
// 2D, 80 in 3D), Tait equation of state, density summation, Morris
// viscosity; 2D Taylor-Green vortex and 3D shear wave at Re 20, Mach 0.1.
// The kinetic-energy decay is printed next to the analytic one so a fast
// wrong answer cannot pass as a win.
//
//   bench_sph            the 2D 100^2 and 3D 40^3 cases, 1 and 2 threads
//   bench_sph --large    also 2D 1000^2 and 3D 100^3 (cache effects)
//   bench_sph --model stabilised   another viscous operator
//   bench_sph --steps-scale 0.02   fewer steps (for callgrind instruction counts)
//   bench_sph --only 2             one dimension
//   bench_sph --repeat 5           best of 5 runs per figure (default 3)
//   bench_sph --skin 0             the neighbour list's skin, a fraction of the support (default
//                                  SceneConfig's; 0: a list with pair data rebuilt every step)
//   bench_sph --full-lists         full pair lists for Morris too (SceneConfig::half_lists = false)
//   bench_sph --lammps 4.23,1.20   LAMMPS's 1-rank figures (M particle-steps/s, 2D and 3D) measured on
//                                  this machine (../shared/peers/lammps/run_all.sh), for a same-machine
//                                  ratio; the default is the peer README's figures, from another machine
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <algorithm>
#include <numbers>
#include <string>

#include "slurry/scene.hpp"

using namespace slurry;

namespace {

struct Result {
  double mps = 0;  // million particle-steps per second
  double neighbours = 0;
  double ke_ratio = 0, ke_analytic = 0;
  size_t n = 0;
  long builds = 0;  // neighbour list builds in the timed steps
};

bool full_lists = false;  // --full-lists

template <int D>
Result run_case(int n, int steps, int threads, ViscosityModel model, double skin) {
  omp_set_num_threads(threads);
  // Reduced units as in the LAMMPS deck: dx = 1, rho0 = 1, U = 1, c0 = 10, Re = 20.
  const double L = n, U = 1.0, Re = 20.0, nu = U * L / Re, k = 2 * std::numbers::pi / L;
  SceneConfig<D> c;
  c.box = Vec<D>::Constant(L);
  c.dx = 1.0;
  c.h = 1.3;
  c.fluid.viscosity = nu;
  c.fluid.density = 1.0;
  c.fluid.sound_speed = 10.0;
  c.fluid.eos = EquationOfState::tait;
  c.fluid.background_pressure = 0.0355 * 10.0 * 10.0 / 7.0;  // as the LAMMPS deck's rho0/1.005
  c.fluid.viscosity_model = model;
  c.fluid.shifting = 0.0;  // the peer runs without particle shifting
  if (skin >= 0) c.neighbour_skin = skin;
  c.half_lists = !full_lists;
  c.start = SceneConfig<D>::Start::function;
  c.initial_velocity = [&](const Vec<D>& x) {
    Vec<D> v = Vec<D>::Zero();
    if constexpr (D == 2) {
      v[0] = U * std::sin(k * x[0]) * std::cos(k * x[1]);
      v[1] = -U * std::cos(k * x[0]) * std::sin(k * x[1]);
    } else {
      v[0] = U * std::sin(k * x[2]);
    }
    return v;
  };
  Scene<D> s(c);
  const double ke0 = s.kinetic_energy();
  const double dt = 0.01;  // the LAMMPS deck's step
  for (int w = 0; w < 5; ++w) s.step(dt);  // warm-up
  const double ke_w = s.kinetic_energy(), t_w = s.time();
  const long builds_w = s.neighbour_builds();
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < steps; ++i) s.step(dt);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Result r;
  r.n = s.size();
  r.mps = static_cast<double>(steps) * static_cast<double>(s.size()) / wall / 1e6;
  r.neighbours = s.mean_neighbours();
  r.builds = s.neighbour_builds() - builds_w;
  r.ke_ratio = s.kinetic_energy() / ke_w;
  // Taylor-Green: KE ~ exp(-4 nu k^2 t); shear wave: KE ~ exp(-2 nu k^2 t).
  r.ke_analytic = std::exp(-(D == 2 ? 4.0 : 2.0) * nu * k * k * (s.time() - t_w));
  (void)ke0;
  return r;
}

// Best of `repeat` runs: this machine class shares its cores, and the
// slowest runs measure the neighbours, not the code.
template <int D>
Result best_case(int n, int steps, int threads, ViscosityModel model, int repeat, double skin) {
  Result best;
  for (int k = 0; k < repeat; ++k) {
    Result r = run_case<D>(n, steps, threads, model, skin);
    if (r.mps > best.mps) best = r;
  }
  return best;
}

template <int D>
void report(int n, int steps, ViscosityModel model, double lammps_per_core, int repeat, double skin) {
  Result r1 = best_case<D>(n, steps, 1, model, repeat, skin);
  Result r2 = best_case<D>(n, steps, 2, model, repeat, skin);
  std::printf("%dD  %8zu  %5.1f  %8.3f  %8.3f  %8.3f  %6.2fx  %8.5f  %8.5f  %6.2fx  %4ld/%d\n", D, r1.n, r1.neighbours,
              r1.mps, r2.mps, r2.mps / 2, r2.mps / r1.mps, r1.ke_ratio, r1.ke_analytic,
              lammps_per_core > 0 ? r1.mps / lammps_per_core : 0.0, r1.builds, steps);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  bool large = false;
  double scale = 1.0;
  int only = 0, repeat = 3;
  double skin = -1;  // SceneConfig's default
  double lammps2 = 2.83, lammps3 = 1.12;  // ../shared/peers/lammps/README.md (another machine of the class)
  bool lammps_here = false;
  ViscosityModel model = ViscosityModel::morris;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--large")) {
      large = true;
    } else if (!std::strcmp(argv[i], "--steps-scale") && i + 1 < argc) {
      scale = std::atof(argv[++i]);
    } else if (!std::strcmp(argv[i], "--repeat") && i + 1 < argc) {
      repeat = std::max(1, std::atoi(argv[++i]));
    } else if (!std::strcmp(argv[i], "--lammps") && i + 1 < argc) {
      if (std::sscanf(argv[++i], "%lf,%lf", &lammps2, &lammps3) != 2 || !(lammps2 > 0) || !(lammps3 > 0)) {
        std::fprintf(stderr, "bench_sph: --lammps takes the 2D and 3D figures as X,Y (M particle-steps/s), got '%s'\n",
                     argv[i]);
        return 2;
      }
      lammps_here = true;
    } else if (!std::strcmp(argv[i], "--full-lists")) {
      full_lists = true;
    } else if (!std::strcmp(argv[i], "--skin") && i + 1 < argc) {
      skin = std::atof(argv[++i]);
      if (!(skin >= 0)) {
        std::fprintf(stderr, "bench_sph: --skin takes a fraction of the kernel support >= 0, got '%s'\n", argv[i]);
        return 2;
      }
    } else if (!std::strcmp(argv[i], "--only") && i + 1 < argc) {
      only = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--model") && i + 1 < argc) {
      std::string m = argv[++i];
      model = m == "stabilised" ? ViscosityModel::stabilised
              : m == "stress_tensor" ? ViscosityModel::stress_tensor
              : m == "central" ? ViscosityModel::central
                               : ViscosityModel::morris;
    } else {
      std::fprintf(stderr, "usage: bench_sph [--large] [--only 2|3] [--steps-scale S] [--repeat N] [--skin S] [--full-lists] [--lammps X2D,X3D] [--model morris|stabilised|stress_tensor|central]\n");
      return 2;
    }
  }
  std::printf("viscosity model: %s; LAMMPS 1-rank figures %.3g (2D), %.3g (3D) M particle-steps/s, %s\n",
              to_string(model), lammps2, lammps3,
              lammps_here ? "measured on this machine (--lammps)"
                          : "from ../shared/peers/lammps (another machine of the class: --lammps X,Y for this one's)");
  std::printf("neighbour skin: %g of the support; %s pair lists\n", skin >= 0 ? skin : SceneConfig<2>{}.neighbour_skin,
              full_lists ? "full" : "half (where the model allows)");
  std::printf("dim N         nbrs  Mps/s(1t) Mps/s(2t) per-core  speedup  KE/KE0    analytic  vs LAMMPS/core  builds/steps\n");
  auto steps = [&](int n) { return std::max(1, static_cast<int>(n * scale)); };
  if (only != 3) report<2>(100, steps(500), model, lammps2, repeat, skin);
  if (only != 2) report<3>(40, steps(100), model, lammps3, repeat, skin);
  if (large) {
    if (only != 3) report<2>(1000, steps(20), model, 0, repeat, skin);
    if (only != 2) report<3>(100, steps(10), model, 0, repeat, skin);
  }
  return 0;
}
