// Cell-list neighbour search against brute force over explicit images, on
// random particles in a Lees-Edwards cell with a non-zero shear offset, 2D and 3D.
#define BOOST_TEST_MODULE neighbours
#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <map>
#include <random>
#include <set>
#include <tuple>

#include "slurry/kernels.hpp"
#include "slurry/neighbours.hpp"
#include "slurry/scene.hpp"

using namespace slurry;

// n positions uniform in the cell [0, L).
template <int D>
std::vector<Vec<D>> random_positions(const Vec<D>& L, int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec<D>> x(n);
  for (auto& p : x)
    for (int k = 0; k < D; ++k) p[k] = u(rng) * L[k];
  return x;
}

// Brute force: every pair within rc over every image of j, written out
// explicitly (not via displacement()): {i, j, Lees-Edwards image}.
template <int D>
std::set<std::tuple<int, int, int>> brute_force_pairs(const std::vector<Vec<D>>& x, const Cell<D>& cell, double rc) {
  std::set<std::tuple<int, int, int>> brute;
  const int n = static_cast<int>(x.size());
  const int nz = D == 3 ? 1 : 0;
  const bool sheared = cell.shear_rate != 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      if (i == j) continue;
      for (int iy = -1; iy <= 1; ++iy)
        for (int ix = -2; ix <= 2; ++ix)
          for (int iz = -nz; iz <= nz; ++iz) {
            Vec<D> xj = x[j];
            xj[1] += iy * cell.L[1];
            if (sheared) xj[0] += iy * cell.offset;
            xj[0] += ix * cell.L[0];
            if constexpr (D == 3) xj[2] += iz * cell.L[2];
            if ((x[i] - xj).squaredNorm() < rc * rc) brute.insert({i, j, sheared ? iy : 0});
          }
    }
  return brute;
}

// The list's pairs {i, j, image}, checking each entry on the way: within the
// support, W the kernel's at the stored displacement (the one to that image),
// no pair twice.
template <int D>
std::set<std::tuple<int, int, int>> listed_pairs(const NeighbourList<D>& nl, const CubicSpline<D>& kernel) {
  std::set<std::tuple<int, int, int>> listed;
  const double rc = kernel.support();
  const int n = static_cast<int>(nl.list_begin.size());
  for (int i = 0; i < n; ++i)
    for (int s = nl.list_begin[i]; s < nl.list_end[i]; ++s) {
      BOOST_TEST(nl.d[s].norm() < rc);
      BOOST_TEST(std::abs(nl.w[s] - kernel.W(nl.d[s].norm())) < 1e-12 * kernel.W(0));
      listed.insert({i, nl.index[s], nl.image[s]});
    }
  BOOST_TEST(listed.size() == nl.pairs());  // no duplicates
  return listed;
}

template <int D>
void compare_with_brute_force(double offset_fraction, double shear_rate, Vec<D> L, int n, unsigned seed) {
  Cell<D> cell;
  cell.L = L;
  cell.shear_rate = shear_rate;
  cell.offset = offset_fraction * L[0];
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec<D>> x(n);
  for (auto& p : x)
    for (int k = 0; k < D; ++k) p[k] = u(rng) * L[k];
  CubicSpline<D> kernel(0.11);
  const double rc = kernel.support();
  const auto brute = brute_force_pairs(x, cell, rc);
  BOOST_TEST(brute.size() > static_cast<size_t>(n));  // the test has pairs to compare
  // Cells of the support (1) and finer (the default 2, and 3): the finer
  // stencils cut corner cells and merge x runs, which must lose no pair.
  for (int sub : {1, 2, 3}) {
    NeighbourList<D> nl;
    nl.subdivision = sub;
    nl.build(x, cell, kernel);
    const auto listed = listed_pairs(nl, kernel);
    BOOST_TEST((listed == brute), "subdivision " << sub);
    BOOST_TEST(nl.pairs() == brute.size());
    BOOST_TEST(nl.chunks().empty());
    // The half list: each pair once, for one of the two, and within the
    // chunks the two-phase passes rely on (NeighbourList::chunks).
    NeighbourList<D> half;
    half.subdivision = sub;
    half.half = true;
    half.build(x, cell, kernel);
    const auto owned = listed_pairs(half, kernel);
    BOOST_TEST(2 * half.pairs() == brute.size(), "subdivision " << sub);
    std::set<std::tuple<int, int, int>> both;  // each owned pair in both directions
    for (const auto& [i, j, image] : owned) {
      both.insert({i, j, image});
      both.insert({j, i, -image});
    }
    BOOST_TEST((both == brute), "subdivision " << sub);
    const auto& chunk = half.chunks();
    const int chunks = static_cast<int>(chunk.size()) - 1;
    BOOST_TEST((chunks >= 2 && chunks % 2 == 0), chunks << " chunks");
    BOOST_TEST(chunk.front() == 0);
    BOOST_TEST(chunk.back() == n);
    std::vector<int> chunk_of(static_cast<size_t>(n));
    for (int c = 0; c < chunks; ++c) {
      for (int o = chunk[c]; o < chunk[c + 1]; ++o) chunk_of[half.order()[o]] = c;
    }
    int outside = 0;
    for (const auto& [i, j, image] : owned) {
      const int ci = chunk_of[i], cj = chunk_of[j];
      outside += !(cj == ci || cj == (ci + 1) % chunks);
    }
    BOOST_TEST(outside == 0, outside << " owned pairs reach beyond the next chunk (subdivision " << sub << ")");
  }
}

BOOST_AUTO_TEST_CASE(lees_edwards_2d) {
  for (double off : {0.0, 0.137, 0.5, 0.93}) {
    compare_with_brute_force<2>(off, 3.0, Vec<2>(1.0, 0.9), 400, 7);
  }
}

BOOST_AUTO_TEST_CASE(periodic_2d_small_cell) {
  // Only two or three cells per direction: the stencil must not list a cell twice.
  compare_with_brute_force<2>(0.0, 0.0, Vec<2>(0.47, 0.66), 150, 3);
  compare_with_brute_force<2>(0.31, 1.0, Vec<2>(0.47, 0.66), 150, 4);
}

BOOST_AUTO_TEST_CASE(lees_edwards_3d) {
  for (double off : {0.0, 0.29, 0.71}) {
    compare_with_brute_force<3>(off, -2.0, Vec<3>(0.8, 0.7, 0.6), 600, 11);
  }
}

BOOST_AUTO_TEST_CASE(too_small_cell_is_an_error) {
  Cell<2> cell;
  cell.L = Vec<2>(0.3, 1.0);
  NeighbourList<2> nl;
  std::vector<Vec<2>> x(3, Vec<2>(0.1, 0.1));
  BOOST_CHECK_THROW(nl.build(x, cell, CubicSpline<2>(0.1)), std::runtime_error);
}

BOOST_AUTO_TEST_CASE(wrap_remaps_velocity_across_lees_edwards) {
  Cell<2> cell;
  cell.L = Vec<2>(1.0, 2.0);
  cell.shear_rate = 0.5;
  cell.set_time(0.3);  // offset = 0.5 * 2 * 0.3 = 0.3
  BOOST_TEST(std::abs(cell.offset - 0.3) < 1e-15);
  Vec<2> x(0.2, 2.05), v(0.7, 0.0);
  cell.wrap(x, v);
  BOOST_TEST(std::abs(x[1] - 0.05) < 1e-12);
  BOOST_TEST(std::abs(x[0] - 0.9) < 1e-12);  // 0.2 - 0.3 + 1
  BOOST_TEST(std::abs(v[0] - (0.7 - 1.0)) < 1e-12);  // v_x - shear_rate * Ly
  Vec<2> y(0.95, -0.01), w(0.0, 0.0);
  cell.wrap(y, w);
  BOOST_TEST(std::abs(y[0] - 0.25) < 1e-12);  // 0.95 + 0.3 - 1
  BOOST_TEST(std::abs(w[0] - 1.0) < 1e-12);
}

// One list object kept across calls (its buffers persist) while particles
// drift and the Lees-Edwards offset advances: at every call the listed pairs
// must be exactly the brute-force pairs within the support.
template <int D>
void drifting_list(double shear_rate, Vec<D> L, int n, unsigned seed) {
  Cell<D> cell;
  cell.L = L;
  cell.shear_rate = shear_rate;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> step(-1.0, 1.0);
  std::vector<Vec<D>> x = random_positions(L, n, rng), v(n, Vec<D>::Zero());
  CubicSpline<D> kernel(0.11);
  const double rc = kernel.support();
  NeighbourList<D> nl;  // one object: its regions are resized as the pair count changes
  const int calls = 40;
  double t = 0;
  for (int c = 0; c < calls; ++c) {
    // Drift by up to 0.3% of the support per call and advance the offset.
    for (auto& p : x) {
      for (int k = 0; k < D; ++k) p[k] += 0.003 * rc * step(rng);
      p[0] += 0.002 * rc;  // and a uniform drift: particles cross the cell's edges
    }
    t += 0.0005;
    cell.set_time(t);
    for (int i = 0; i < n; ++i) cell.wrap(x[i], v[i]);
    nl.build(x, cell, kernel);
    const auto brute = brute_force_pairs(x, cell, rc);
    const auto listed = listed_pairs(nl, kernel);
    BOOST_TEST((listed == brute), "call " << c << ": " << listed.size() << " listed, " << brute.size() << " brute force");
  }
}

BOOST_AUTO_TEST_CASE(drifting_list_2d) {
  drifting_list<2>(3.0, Vec<2>(1.0, 0.9), 400, 21);
  drifting_list<2>(0.0, Vec<2>(1.0, 0.9), 400, 22);
}

BOOST_AUTO_TEST_CASE(drifting_list_3d) { drifting_list<3>(-2.0, Vec<3>(0.8, 0.7, 0.6), 500, 23); }

// One list object rebuilt for more particles, then fewer: the pair regions
// sized from the previous build overflow and are resized, and the list is
// still exactly the brute-force one.
BOOST_AUTO_TEST_CASE(list_regions_grow_and_shrink) {
  Cell<3> cell;
  cell.L = Vec<3>(0.8, 0.7, 0.6);
  cell.shear_rate = 1.0;
  cell.offset = 0.33;
  CubicSpline<3> kernel(0.11);
  NeighbourList<3> nl;
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int n : {150, 900, 300}) {
    std::vector<Vec<3>> x(n);
    for (auto& p : x)
      for (int k = 0; k < 3; ++k) p[k] = u(rng) * cell.L[k];
    nl.build(x, cell, kernel);
    const auto brute = brute_force_pairs(x, cell, kernel.support());
    BOOST_TEST((listed_pairs(nl, kernel) == brute), n << " particles");
    BOOST_TEST(nl.pairs() == brute.size());
  }
}

// relabel() after a renumbering in the list's own order (what
// Scene::renumber_particles does) is exactly the list a build from the
// renumbered positions makes: the same lists, entry for entry, in the same
// order, with the same displacements and kernel values. Random particles in
// a sheared cell (with a stale list from other positions first, so the
// regions hold more than one build's data), 2D and 3D, on two threads.
template <int D>
void relabel_matches_rebuild(Vec<D> L, int n, unsigned seed, double skin = 0.0) {
  Cell<D> cell;
  cell.L = L;
  cell.shear_rate = 1.5;
  cell.offset = 0.37 * L[0];
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto random_points = [&] {
    std::vector<Vec<D>> x(n);
    for (auto& p : x)
      for (int k = 0; k < D; ++k) p[k] = u(rng) * L[k];
    return x;
  };
  CubicSpline<D> kernel(0.11);
  const int threads = omp_get_max_threads();
  omp_set_num_threads(2);
  NeighbourList<D> nl;
  nl.build(random_points(), cell, kernel, skin);
  const std::vector<Vec<D>> x = random_points();
  nl.build(x, cell, kernel, skin);
  const std::vector<int> order = nl.order();
  std::vector<int> new_of_old(n);
  std::vector<Vec<D>> renumbered(n);
  for (int s = 0; s < n; ++s) {
    new_of_old[order[s]] = s;
    renumbered[s] = x[order[s]];
  }
  bool moved = false;
  for (int s = 0; s < n; ++s) moved = moved || order[s] != s;
  BOOST_TEST(moved);  // random numbering: the renumbering is not the identity
  nl.relabel(new_of_old);
  if (skin > 0) nl.refresh(renumbered, cell, kernel);  // from the relabelled candidates
  NeighbourList<D> fresh;
  fresh.build(renumbered, cell, kernel, skin);
  BOOST_TEST(nl.pairs() == fresh.pairs());
  int differing = 0;
  for (int i = 0; i < n; ++i) {
    const int len = nl.list_end[i] - nl.list_begin[i];
    if (len != fresh.list_end[i] - fresh.list_begin[i]) {
      ++differing;
      continue;
    }
    for (int k = 0; k < len; ++k) {
      const int a = nl.list_begin[i] + k, b = fresh.list_begin[i] + k;
      if (nl.index[a] != fresh.index[b] || nl.image[a] != fresh.image[b] || nl.d[a] != fresh.d[b] ||
          nl.w[a] != fresh.w[b] || nl.f[a] != fresh.f[b]) {
        ++differing;
        break;
      }
    }
  }
  BOOST_TEST(differing == 0);
  BOOST_TEST((nl.order() == fresh.order()));
  omp_set_num_threads(threads);
}

BOOST_AUTO_TEST_CASE(relabel_matches_rebuild_2d) { relabel_matches_rebuild<2>(Vec<2>(1.0, 0.9), 500, 41); }

BOOST_AUTO_TEST_CASE(relabel_matches_rebuild_3d) { relabel_matches_rebuild<3>(Vec<3>(0.8, 0.7, 0.6), 700, 43); }

// The same for a list with a skin: its candidates relabelled, then refreshed.
BOOST_AUTO_TEST_CASE(relabel_matches_rebuild_skin) {
  relabel_matches_rebuild<2>(Vec<2>(1.0, 0.9), 500, 45, 0.05);
  relabel_matches_rebuild<3>(Vec<3>(0.8, 0.7, 0.6), 700, 47, 0.05);
}

// A list with a skin, searched once and then only refreshed while the
// particles drift (randomly, and uniformly across the cell's edges, wrapped
// with the Lees-Edwards remap) and the offset advances, by less in all than
// the skin: at every refresh the listed pairs are exactly the brute-force
// pairs within the support, and the pair data those of a search at the same
// positions (the same pairs in another order: compared pair by pair).
template <int D>
void skin_refresh(double shear_rate, Vec<D> L, int n, unsigned seed) {
  Cell<D> cell;
  cell.L = L;
  cell.shear_rate = shear_rate;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> step(-1.0, 1.0);
  std::vector<Vec<D>> x = random_positions(L, n, rng), v(n, Vec<D>::Zero());
  CubicSpline<D> kernel(0.11);
  const double rc = kernel.support(), skin = 0.3 * rc;
  NeighbourList<D> nl;
  nl.build(x, cell, kernel, skin);
  BOOST_TEST(nl.candidates.size() >= nl.pairs());
  double t = 0;
  // Per call: a pair's separation changes by at most 2 x 0.003 rc sqrt(D)
  // (the random steps) plus the offset's advance |rate| Ly 0.0004 for a pair
  // across the sheared boundary: over 20 calls < 0.2 rc + 0.03 Ly |rate| < skin.
  for (int c = 0; c < 20; ++c) {
    for (auto& p : x) {
      for (int k = 0; k < D; ++k) p[k] += 0.003 * rc * step(rng);
      p[0] += 0.05 * rc;  // particles cross the x edges
      p[1] += 0.02 * rc;  // and the sheared y ones
    }
    t += 0.0004;
    cell.set_time(t);
    for (int i = 0; i < n; ++i) cell.wrap(x[i], v[i]);
    nl.refresh(x, cell, kernel);
    const auto brute = brute_force_pairs(x, cell, rc);
    const auto listed = listed_pairs(nl, kernel);
    BOOST_TEST((listed == brute), "call " << c << ": " << listed.size() << " listed, " << brute.size() << " brute force");
    NeighbourList<D> fresh;
    fresh.build(x, cell, kernel);
    std::map<std::pair<int, int>, int> at;
    for (int i = 0; i < n; ++i)
      for (int e = fresh.list_begin[i]; e < fresh.list_end[i]; ++e) at[{i, fresh.index[e]}] = e;
    double worst = 0;
    for (int i = 0; i < n; ++i)
      for (int e = nl.list_begin[i]; e < nl.list_end[i]; ++e) {
        const auto it = at.find({i, nl.index[e]});
        if (it == at.end()) continue;  // (a missing pair failed above)
        const int g = it->second;
        BOOST_TEST(nl.image[e] == fresh.image[g]);
        worst = std::max({worst, (nl.d[e] - fresh.d[g]).norm() / rc, std::abs(nl.w[e] - fresh.w[g]) / kernel.W(0),
                          std::abs(nl.f[e] - fresh.f[g]) * rc / std::abs(kernel.dWdr(0.5 * rc))});
      }
    BOOST_TEST(worst < 1e-13, "call " << c << ": worst relative difference " << worst);
  }
}

BOOST_AUTO_TEST_CASE(skin_refresh_2d) {
  skin_refresh<2>(3.0, Vec<2>(1.0, 0.9), 400, 51);
  skin_refresh<2>(0.0, Vec<2>(1.0, 0.9), 400, 52);
}

BOOST_AUTO_TEST_CASE(skin_refresh_3d) { skin_refresh<3>(-2.0, Vec<3>(0.8, 0.7, 0.6), 500, 53); }

// The kernels' vectorised W_F gives W and dW/dr / r to the bit (the search
// stores those; a list without a skin is then what it was before W_F).
BOOST_AUTO_TEST_CASE(kernel_w_f_equals_w_and_dwdr) {
  std::mt19937 rng(61);
  std::uniform_real_distribution<double> u(1e-6, 1.0);
  auto check = [&](const auto& k) {
    std::vector<double> r(1000), w(1000), f(1000);
    for (size_t i = 0; i < r.size(); ++i) {
      r[i] = k.support() * u(rng);
      w[i] = r[i] * r[i];
    }
    k.W_F(w.data(), f.data(), static_cast<int>(r.size()));
    int differing = 0;
    for (size_t i = 0; i < r.size(); ++i) {
      const double rr = std::sqrt(r[i] * r[i]);
      differing += w[i] != k.W(rr) || f[i] != k.dWdr(rr) / rr;
    }
    BOOST_TEST(differing == 0);
  };
  check(CubicSpline<2>(0.13));
  check(CubicSpline<3>(0.13));
  check(WendlandC2<2>(0.13));
  check(WendlandC2<3>(0.13));
}

// A scene's list with a skin (SceneConfig::neighbour_skin) through a
// sheared run with a body crossing the Lees-Edwards boundary, at a step
// large enough that the list is searched again every few tens of steps: at
// every step the scene's pairs are those of a fresh search at its positions,
// and the run ends where the same run without a skin does, to round-off.
template <int D>
void scene_with_skin(int steps) {
  SceneConfig<D> c;
  c.dx = 0.1e-3;
  c.h = c.dx;
  c.box = Vec<D>::Constant(1.6e-3);
  c.fluid.viscosity = 0.01;
  c.fluid.density = 1000;
  c.shear_rate = 30;
  c.jitter = 0.05;
  Shape<D> body = make_ellipsoid<D>(Vec<D>::Constant(0.8e-3) + Vec<D>::UnitY() * 0.6e-3,
                                    Vec<D>::Constant(0.5e-3) + Vec<D>::UnitX() * 0.3e-3, Vec<D>::UnitX() + Vec<D>::UnitY());
  Scene<D> with(c);
  with.add_body(body);
  BOOST_TEST(with.neighbour_skin() > 0);
  c.neighbour_skin = 0;
  Scene<D> without(c);
  without.add_body(body);
  BOOST_TEST(without.neighbour_skin() == 0);
  const long builds0 = with.neighbour_builds();
  int missing = 0;
  for (int k = 0; k < steps; ++k) {
    const double dt = 0.9 * with.limits().chosen();
    with.step(dt);
    without.step(dt);
    NeighbourList<D> fresh;
    std::visit([&](const auto& kernel) { fresh.build(with.positions(), with.cell(), kernel); }, with.kernel());
    missing += std::llround(with.mean_neighbours() * static_cast<double>(with.size())) != static_cast<long long>(fresh.pairs());
  }
  BOOST_TEST(missing == 0);
  const long builds = with.neighbour_builds() - builds0;
  BOOST_TEST(builds > 1);      // searched again on the way,
  BOOST_TEST(builds < steps / 4);  // but far from every step
  // (Particle by particle as built: the two renumber at different steps.)
  std::vector<Vec<D>> x_with(with.size()), x_without(with.size());
  for (size_t i = 0; i < with.size(); ++i) {
    x_with[with.particle_ids()[i]] = with.positions()[i];
    x_without[without.particle_ids()[i]] = without.positions()[i];
  }
  double dx_max = 0;
  for (size_t i = 0; i < with.size(); ++i) dx_max = std::max(dx_max, (x_with[i] - x_without[i]).norm());
  BOOST_TEST_MESSAGE(D << "D: " << builds << " searches in " << steps << " steps; positions differ by up to "
                        << dx_max / c.dx << " dx from the run without a skin");
  BOOST_TEST(dx_max / c.dx < 1e-9, "largest position difference " << dx_max / c.dx << " dx");
  BOOST_TEST(std::abs(with.stress().total()(0, 1) - without.stress().total()(0, 1)) <
             1e-8 * std::abs(without.stress().total()(0, 1)));
}

BOOST_AUTO_TEST_CASE(scene_with_skin_2d) { scene_with_skin<2>(300); }

BOOST_AUTO_TEST_CASE(scene_with_skin_3d) { scene_with_skin<3>(120); }
