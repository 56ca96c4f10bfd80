// Cell-linked-list neighbour search, O(N) per step, across periodic and
// Lees-Edwards images. Produces a full neighbour list (each pair appears for
// both particles; each particle's list is one contiguous range of the pair
// arrays), so every pass writes only to particle i: no atomics, and sums in a
// fixed order whatever the thread count. Or, with `half`, each pair once, in
// the list of its owner (see `half`), for passes that write both particles
// of a pair, chunk by chunk in two phases (chunks()).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <omp.h>

#include "cell.hpp"
#include "isa.hpp"

namespace slurry {

template <int D>
class NeighbourList {
 public:
  // Neighbours of i are the entries list_begin[i] .. list_end[i]. For each entry:
  // the neighbour j, its Lees-Edwards image (-1, 0, +1), the minimum-image
  // displacement d = x_i - x_j, W(r) and F = (dW/dr)/r, so that
  // grad_i W_ij = F d. Computed once per step, read by every pass.
  std::vector<int> list_begin, list_end;
  std::vector<int> index;
  std::vector<signed char> image;
  std::vector<Vec<D>> d;
  std::vector<double> w, f;

  // Built with a skin (build(..., skin > 0)), the cell search lists the
  // candidates closer than support + skin, particle i's being
  // candidates[list_begin[i] .. candidates_end[i]), and refresh() stores the
  // pair data of those within the support at the positions of the moment, in
  // place (list_begin[i] .. list_end[i], a prefix of i's candidate range). A
  // refresh skips the cell search: 0.43 us per particle against 0.59 for a
  // search with its pair data (3D, 80 neighbours, one core), and a candidate
  // list stays valid for as many steps as the particles take to close the
  // skin (Scene::update_neighbours). Both are bound by the pair data (the
  // sqrt, the division and the kernel; Kernel::W_F), not by the search.
  std::vector<int> candidates, candidates_end;

  size_t pairs() const { return pairs_; }

  // Half lists: the pair (i, j) is listed once, for its owner: the particle
  // whose layer (along the last axis) the other's image lies above, or, in
  // the same layer, the one stored first (order()). Both tests are
  // antisymmetric in i and j, whatever the images, so each pair has exactly
  // one owner, and the search skips the stencil rows below a particle (half
  // its candidates). A pass that adds pair (i, j) to both particles writes
  // only within its owner's layer and the `reach` layers above: see chunks().
  // Set before build(); a pass reading the list must know which it is.
  bool half = false;

  // Half lists: the storage order (order()) cut at layer boundaries into an
  // even number of chunks, each at least `reach` layers thick (reach: the
  // stencil's extent along the last axis), chunk c being slots
  // chunks()[c] .. chunks()[c + 1]. The pairs owned in chunk c touch only
  // chunks c and c + 1 (cyclically), so the even chunks can run in parallel,
  // then the odd ones, and every particle receives its pair terms in the
  // same order for any thread count. Empty for a full list.
  const std::vector<int>& chunks() const { return chunks_; }

  // Inside a parallel region: this thread's share of the chunks, [lo, hi),
  // a contiguous run, so that a thread finds the pair data the refresh (a
  // static schedule over the storage order) wrote in its own cache. (Chunks
  // dealt round-robin made the two-thread 2D case no faster than one thread
  // on this machine: every chunk's pair data had been written by the other
  // core.) A pass runs the chunks of one parity in its share, then, after a
  // barrier, the other parity.
  std::pair<int, int> thread_chunks() const {
    const int k = static_cast<int>(chunks_.size()) - 1, nt = omp_get_num_threads(), t = omp_get_thread_num();
    return {k * t / nt, k * (t + 1) / nt};
  }
  // The first chunk of parity `phase` (0: even, 1: odd) at or after chunk lo.
  static int first_of_phase(int lo, int phase) { return lo + ((lo & 1) != phase); }

  // The particles in the order their lists are stored (cell by cell): a pass
  // over the pairs that visits particles in this order reads the pair arrays
  // front to back (in index order it jumps between cells' lists).
  const std::vector<int>& order() const { return sorted_; }

  // The cells stack in layers along the last axis (cell order runs through
  // a layer before the next): how many, how thick, and particle i's layer.
  int layers() const { return nc_[D - 1]; }
  double layer_width() const { return cs_[D - 1]; }
  int layer_of(int i) const {
    int per_layer = 1;
    for (int k = 0; k + 1 < D; ++k) per_layer *= nc_[k];
    return cell_of_[i] / per_layer;
  }

  // The particles were renumbered, particle i now being new_of_old[i]: the
  // list becomes the one build() would make from the renumbered positions,
  // exactly, when the new numbers follow order() (a cell's particles are then
  // still listed in the same order; see Scene::renumber_particles).
  void relabel(const std::vector<int>& new_of_old) {
    const int n = static_cast<int>(list_begin.size());
    std::vector<int> begin(static_cast<size_t>(n)), end(static_cast<size_t>(n)), cell_of(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) {
      begin[new_of_old[i]] = list_begin[i];
      end[new_of_old[i]] = list_end[i];
      cell_of[new_of_old[i]] = cell_of_[i];
    }
    list_begin.swap(begin);
    list_end.swap(end);
    cell_of_.swap(cell_of);
    int* const idx = index.data();
#pragma omp parallel for schedule(static)
    for (int i = 0; i < n; ++i) {
      for (int s = list_begin[i]; s < list_end[i]; ++s) idx[s] = new_of_old[idx[s]];
    }
    if (!candidates_end.empty()) {
      std::vector<int> cend(static_cast<size_t>(n));
      for (int i = 0; i < n; ++i) cend[new_of_old[i]] = candidates_end[i];
      candidates_end.swap(cend);
      int* const cand = candidates.data();
#pragma omp parallel for schedule(static)
      for (int i = 0; i < n; ++i) {
        for (int s = list_begin[i]; s < candidates_end[i]; ++s) cand[s] = new_of_old[cand[s]];
      }
    }
    for (int& i : sorted_) i = new_of_old[i];
  }

  // Cell edge = at least cutoff / subdivision (1: the classic cutoff-sized cells).
  // 2 measured fastest (bench_sph, 2D and 3D): it scans about half the
  // candidates of 1; 3 and 4 spend more on short loops over nearly empty cells.
  int subdivision = 2;

  // skin > 0: the candidates within support + skin, then refresh(x).
  template <class Kernel>
  void build(const std::vector<Vec<D>>& x, const Cell<D>& cell, const Kernel& kernel, double skin = 0.0) {
    if (skin > 0) {
      search<true>(x, cell, kernel, kernel.support() + skin);
      refresh(x, cell, kernel);
    } else {
      candidates.clear();
      candidates_end.clear();
      search<false>(x, cell, kernel, kernel.support());
    }
  }

  // The pair data of the candidates within the support at positions x
  // (any positions the candidates still cover).
  template <class Kernel>
  SLURRY_ISA_CLONES void refresh(const std::vector<Vec<D>>& x, const Cell<D>& cell, const Kernel& kernel) {
    const int n = static_cast<int>(x.size());
    const double support = kernel.support(), support2 = support * support;
    const int* const cand = candidates.data();
    int* const index_ = index.data();
    signed char* const image_ = image.data();
    Vec<D>* const d_ = d.data();
    double* const w_ = w.data();
    double* const f_ = f.data();
    const Vec<D>* const xp = x.data();
    // (Raw pointers and local bounds: the writes through them could
    // otherwise alias the vectors' own pointers and force reloads per pair.)
    const int* const sorted = sorted_.data();
    const int* const begin = list_begin.data();
    const int* const cend = candidates_end.data();
    int* const lend = list_end.data();
    const Vec<D> L = cell.L;
    size_t total = 0;
#pragma omp parallel for schedule(static) reduction(+ : total)
    for (int o = 0; o < n; ++o) {
      const int i = sorted[o];  // the storage order: the writes go front to back
      const Vec<D> xi = xp[i];
      // A particle at least a support from every face has each neighbour
      // within the support inside the cell, unshifted; x_i - x_j of any
      // other image is longer than L - support > support: no image search.
      bool inside = true;
      for (int k = 0; k < D; ++k) inside = inside && xi[k] >= support && xi[k] <= L[k] - support;
      const int first = begin[i], last = cend[i];
      int at = first;
      for (int s = first; s < last; ++s) {
        const int j = cand[s];
        int img = 0;
        const Vec<D> dij = inside ? Vec<D>(xi - xp[j]) : cell.displacement(xi, xp[j], img);
        const double r2 = dij.squaredNorm();
        // Written whether or not j is within the support and kept by
        // advancing `at` only if it is: no branch to mispredict on the ~15%
        // of candidates in the skin. (at <= s: the slot is this candidate's
        // own or one already read; the candidates are a separate array.)
        index_[at] = j;
        image_[at] = static_cast<signed char>(img);
        d_[at] = dij;
        w_[at] = r2;
        at += r2 < support2;
      }
      kernel.W_F(w_ + first, f_ + first, at - first);
      lend[i] = at;
      total += static_cast<size_t>(at - first);
    }
    pairs_ = total;
  }

 private:
  // The cell search: Candidates, every j within `cutoff` into candidates
  // (index only); otherwise the pair data of those within the support.
  template <bool Candidates, class Kernel>
  SLURRY_ISA_CLONES void search(const std::vector<Vec<D>>& x, const Cell<D>& cell, const Kernel& kernel, double cutoff) {
    const int n = static_cast<int>(x.size());
    for (int k = 0; k < D; ++k) {
      if (cell.L[k] < 2.0 * cutoff) {
        throw std::runtime_error("cell edge " + std::to_string(k + 1) + " (" + std::to_string(cell.L[k]) +
                                 " m) is shorter than twice the kernel support (" +
                                 std::to_string(2 * cutoff) + " m): enlarge the box or lower h");
      }
      // Cells of at least cutoff / subdivision: finer cells cut the
      // candidates scanned per particle (a 3 x 3 x 3 block of cutoff-sized
      // cells holds 27 rc^3 of candidates around a sphere of 4.2 rc^3).
      nc_[k] = std::max(1, static_cast<int>(std::floor(cell.L[k] * subdivision / cutoff)));
      cs_[k] = cell.L[k] / nc_[k];
    }
    int ncells = 1;
    for (int k = 0; k < D; ++k) ncells *= nc_[k];
    // Counting sort of particles into cells.
    cell_of_.resize(n);
    cell_start_.assign(ncells + 1, 0);
#pragma omp parallel for schedule(static)
    for (int i = 0; i < n; ++i) cell_of_[i] = cell_index(x[i]);
    for (int i = 0; i < n; ++i) ++cell_start_[cell_of_[i] + 1];
    for (int c = 0; c < ncells; ++c) cell_start_[c + 1] += cell_start_[c];
    sorted_.resize(n);
    {
      std::vector<int> fill(cell_start_.begin(), cell_start_.end() - 1);
      for (int i = 0; i < n; ++i) sorted_[fill[cell_of_[i]]++] = i;
    }
    // Positions in cell order, so the candidates of a cell are contiguous in memory.
    xs_.resize(n);
#pragma omp parallel for schedule(static)
    for (int s = 0; s < n; ++s) xs_[s] = x[sorted_[s]];
    // One pass over the cells, each thread taking a contiguous block of
    // cells (about n / threads particles) and computing each cell's stencil
    // -- neighbour cells with the image shift that applies to every particle
    // in them, so the pair loop needs no minimum-image branches -- when it
    // gets there. Each thread writes its particles' lists straight into its
    // own region of the pair arrays, sized from the previous build with some
    // slack; a region that overflows (the first build, or a denser state)
    // makes the pass run again with the regions resized. Particle i's list
    // is list_begin[i] .. list_end[i]; the gaps between regions are never
    // read. (A list built in per-thread buffers and then copied into
    // index order moved three times the bytes: the build is bound by memory
    // traffic as much as by the distance tests.) The order within a list is
    // set by the cell structure alone, so it is the same for any thread count.
    const double rc2 = cutoff * cutoff;
    list_begin.resize(n);
    list_end.resize(n);
    if (Candidates) candidates_end.resize(n);
    int* const ends = Candidates ? candidates_end.data() : list_end.data();
    const int nt_max = omp_get_max_threads();
    if (static_cast<int>(region_.size()) != nt_max) region_.assign(static_cast<size_t>(nt_max), Region{});
    // (Raw pointers and local bounds: the writes through int arrays could
    // otherwise alias the cell arrays and force their reloads per candidate.)
    const int* const cstart = cell_start_.data();
    const Vec<D>* const xs = xs_.data();
    const int* const sorted = sorted_.data();
    for (;;) {
      size_t total = 0;
      for (Region& r : region_) {
        r.offset = total;
        total += r.capacity;
      }
      if (total > static_cast<size_t>(std::numeric_limits<int>::max())) {
        throw std::runtime_error("neighbour list: more than 2^31 pairs");
      }
      if (Candidates) candidates.resize(total);
      index.resize(total);
      image.resize(total);
      d.resize(total);
      w.resize(total);
      f.resize(total);
      bool overflow = false;
#pragma omp parallel reduction(|| : overflow)
      {
        const int nt = omp_get_num_threads(), tid = omp_get_thread_num();
        auto first_cell = [&](int t) {
          const int slot = static_cast<int>(static_cast<long long>(n) * t / nt);
          return static_cast<int>(std::lower_bound(cell_start_.begin(), cell_start_.end() - 1, slot) -
                                  cell_start_.begin());
        };
        const int clo = first_cell(tid), chi = tid + 1 == nt ? ncells : first_cell(tid + 1);
        Region& region = region_[static_cast<size_t>(tid)];
        const size_t end = region.offset + region.capacity;
        size_t at = region.offset;
        int* const index_ = Candidates ? candidates.data() : index.data();
        signed char* const image_ = image.data();
        Vec<D>* const d_ = d.data();
        double* const w_ = w.data();
        double* const f_ = f.data();
        int rows_for = -1;
        for (int c = clo; c < chi; ++c) {
          const int s_begin = cstart[c], s_end = cstart[c + 1];
          if (s_begin == s_end) continue;
          const int cx = c % nc_[0], row_of_cells = c / nc_[0];
          if (row_of_cells != rows_for) {
            rows_for = row_of_cells;
            stencil_rows(row_of_cells % nc_[1], D == 3 ? row_of_cells / nc_[1] : 0, cell, cutoff, region.rows);
          }
          stencil(cx, region.rows, cell, region.stencil);
          for (int si = s_begin; si < s_end; ++si) {
            const int i = sorted[si];
            const Vec<D> xi = xs[si];
            list_begin[i] = static_cast<int>(std::min(at, end));
            for (const StencilEntry& e : region.stencil) {
              if (half && e.up < 0) continue;  // the pairs below are owned there
              const Vec<D> xi_shifted = xi - e.shift;  // x_i - (x_j + shift) = xi_shifted - x_j
              const int lo = (half && e.up == 0) ? std::max(cstart[e.cell], si + 1) : cstart[e.cell];
              const int hi = cstart[e.cell_end];
              for (int s = lo; s < hi; ++s) {
                const Vec<D> dij = xi_shifted - xs[s];
                const double r2 = dij.squaredNorm();
                if (r2 < rc2 && s != si) {
                  if (at < end) {
                    index_[at] = sorted[s];
                    if constexpr (!Candidates) {
                      image_[at] = e.image;
                      d_[at] = dij;
                      w_[at] = r2;  // W and F below, for the whole list at once
                    }
                  }
                  ++at;
                }
              }
            }
            ends[i] = static_cast<int>(std::min(at, end));
            if constexpr (!Candidates) kernel.W_F(w_ + list_begin[i], f_ + list_begin[i], ends[i] - list_begin[i]);
          }
        }
        region.used = at - region.offset;
        overflow = region.used > region.capacity;
      }
      pairs_ = 0;
      for (const Region& r : region_) pairs_ += std::min(r.used, r.capacity);
      if (!overflow) break;
      for (Region& r : region_) r.capacity = r.used + r.used / 8 + 1024;
    }
    chunks_.clear();
    if (half) {
      // As many chunks of at least `reach` layers as fit, an even number
      // (>= 2: each edge is at least two cutoffs, so layers >= 2 reach),
      // their layers shared out as evenly as the count allows.
      const int layers = nc_[D - 1], reach = static_cast<int>(std::ceil(cutoff / cs_[D - 1] - 1e-9));
      int k = std::max(2, layers / reach);
      if (k % 2) --k;
      int per_layer = 1;
      for (int a = 0; a + 1 < D; ++a) per_layer *= nc_[a];
      for (int c = 0; c <= k; ++c) chunks_.push_back(cell_start_[static_cast<size_t>(layers * c / k) * per_layer]);
    }
  }

  // A run of neighbour cells along x, cell .. cell_end - 1, of a stencil:
  // the images of their particles sit at x_j + shift; `image` is the
  // Lees-Edwards image index (velocity jump).
  struct StencilEntry {
    int cell, cell_end;
    signed char image;
    int up;  // the row's offset along the last axis (its sign sets a half list's owner)
    Vec<D> shift;
  };

  // One row (dy, dz) of the stencil of the cells at height (cy, cz): the
  // neighbour cells cx + lo .. cx + hi of row `base` (cell index of cx = 0),
  // their images shifted by `shift` (x: the Lees-Edwards offset only).
  struct StencilRow {
    int base, lo, hi;
    signed char image;
    int up;  // dz in 3D, dy in 2D
    Vec<D> shift;
  };

  // The rows (dy, dz) within reach of the cells at (cy, cz), including the
  // Lees-Edwards shifted rows across the y boundaries, and in each the x
  // range whose cell boxes come within the cutoff of the cell's box (the
  // row's remaining radius). The same for every cx, so computed once per row
  // of cells.
  void stencil_rows(int cy0, int cz0, const Cell<D>& cell, double cutoff, std::vector<StencilRow>& out) const {
    out.clear();
    // Cells a whole number of cutoffs away only hold particles at r >= cutoff
    // (pairs listed need r < cutoff): the 1e-9 keeps round-off from adding them.
    auto reach = [&](int k) { return static_cast<int>(std::ceil(cutoff / cs_[k] - 1e-9)); };
    auto gap = [&](int k, int dk) { return std::max(0, std::abs(dk) - 1) * cs_[k]; };
    const int ry = reach(1), rz = (D == 3) ? reach(2) : 0;
    for (int dz = -rz; dz <= rz; ++dz) {
      const double gz = (D == 3) ? gap(2, dz) : 0.0;
      for (int dy = -ry; dy <= ry; ++dy) {
        const double gy = gap(1, dy);
        const double rem = cutoff * cutoff - gy * gy - gz * gz;
        if (rem <= 0) continue;
        const double rx = std::sqrt(rem);
        int ky;
        const int cy = wrap(cy0 + dy, nc_[1], ky);
        StencilRow row;
        row.image = static_cast<signed char>(cell.sheared() ? ky : 0);
        // j's image is displaced by image*offset: x_j - cx cs in
        // [-image*offset - rx, cs - image*offset + rx].
        const double shift_x = row.image * cell.offset;
        row.lo = static_cast<int>(std::floor((-shift_x - rx) / cs_[0] + 1e-9));
        row.hi = static_cast<int>(std::ceil((cs_[0] - shift_x + rx) / cs_[0] - 1e-9)) - 1;
        row.base = nc_[0] * cy;
        row.up = D == 3 ? dz : dy;
        row.shift = Vec<D>::Zero();
        row.shift[0] = shift_x;
        row.shift[1] = ky * cell.L[1];
        if constexpr (D == 3) {
          int kz;
          const int cz = wrap(cz0 + dz, nc_[2], kz);
          row.base += nc_[0] * nc_[1] * cz;
          row.shift[2] = kz * cell.L[2];
        }
        out.push_back(row);
      }
    }
  }

  // The stencil of the cell at cx in the rows' row of cells. The cells of a
  // row with the same x image are consecutive cell indices, so their
  // particles are one contiguous range of slots: one entry. Since every edge
  // is at least twice the cutoff, at most one image of a particle lies
  // within the cutoff, so a cell listed with two shifts is harmless.
  void stencil(int cx0, const std::vector<StencilRow>& rows, const Cell<D>& cell,
               std::vector<StencilEntry>& out) const {
    out.clear();
    for (const StencilRow& row : rows) {
      const int xhi = cx0 + row.hi;
      for (int cx = cx0 + row.lo; cx <= xhi;) {
        int kx;
        const int wx = wrap(cx, nc_[0], kx);
        const int run = std::min(xhi - cx + 1, nc_[0] - wx);
        StencilEntry e;
        e.cell = row.base + wx;
        e.cell_end = e.cell + run;
        e.image = row.image;
        e.up = row.up;
        e.shift = row.shift;
        e.shift[0] += kx * cell.L[0];
        out.push_back(e);
        cx += run;
      }
    }
  }

 private:
  std::array<int, D> nc_{};
  std::array<double, D> cs_{};
  std::vector<int> cell_of_, cell_start_, sorted_, chunks_;
  std::vector<Vec<D>> xs_;
  // One thread's part of the pair arrays.
  struct Region {
    size_t offset = 0, capacity = 0, used = 0;
    std::vector<StencilEntry> stencil;
    std::vector<StencilRow> rows;
  };

  // raw = wrapped + k n, wrapped in [0, n). Stencils reach at most one or
  // two cells beyond an edge: branches, not an integer division per entry.
  static int wrap(int raw, int n, int& k) {
    k = 0;
    while (raw < 0) {
      raw += n;
      --k;
    }
    while (raw >= n) {
      raw -= n;
      ++k;
    }
    return raw;
  }
  std::vector<Region> region_;
  size_t pairs_ = 0;

  int cell_index(const Vec<D>& p) const {
    int id = 0, stride = 1;
    for (int k = 0; k < D; ++k) {
      int c = static_cast<int>(p[k] / cs_[k]);
      c = std::clamp(c, 0, nc_[k] - 1);
      id += c * stride;
      stride *= nc_[k];
    }
    return id;
  }
};

}  // namespace slurry
