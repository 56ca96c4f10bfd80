// Cell-linked-list neighbour search, O(N), across periodic and Lees-Edwards
// images, with a Verlet skin: the search lists candidates within the support
// plus a skin and runs again only when particles may have closed the skin;
// every step keeps the candidates within the support. Produces a full
// neighbour list in CSR form (each pair appears for both particles), so every
// pass writes only to particle i: no atomics, and sums in a fixed order
// whatever the thread count.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <omp.h>

#include "cell.hpp"

namespace slurry {

template <int D>
class NeighbourList {
 public:
  // Neighbours of i are the entries start[i] .. start[i+1]. For each entry:
  // the neighbour j, its Lees-Edwards image (-1, 0, +1), the minimum-image
  // displacement d = x_i - x_j, W(r) and F = (dW/dr)/r, so that
  // grad_i W_ij = F d. Computed once per step, read by every pass. Entries
  // are the Verlet candidates: those with |d| >= support (in the skin) have
  // W = F = 0; count neighbours with w > 0 (neighbour_count()).
  std::vector<int> start;
  std::vector<int> index;
  std::vector<signed char> image;
  std::vector<Vec<D>> d;
  std::vector<double> w, f;

  size_t pairs() const { return index.size(); }  // entries, skin included
  // Pairs within the support.
  size_t neighbour_count() const {
    size_t c = 0;
    for (double v : w) c += v > 0 ? 1 : 0;
    return c;
  }

  // Verlet skin, a fraction of the kernel support. The cell search lists
  // candidates within support (1 + skin) and they are kept while no pair can
  // have closed the skin since: 2 max_i |x_i - x_i(listed)| + 2 |offset
  // change| < skin support (a pair across the Lees-Edwards boundary also moves
  // with the offset). Each build() then only recomputes the candidates'
  // displacements. At viscous-limited steps particles move ~1e-3 h per step,
  // so the search runs every few tens of steps instead of every step.
  // 0: search every step.
  double skin = 0.1;
  long searches() const { return searches_; }

  template <class Kernel>
  void build(const std::vector<Vec<D>>& x, const Cell<D>& cell, const Kernel& kernel) {
    const double cutoff = kernel.support();
    const int n = static_cast<int>(x.size());
    for (int k = 0; k < D; ++k) {
      if (cell.L[k] < 2.0 * cutoff) {
        throw std::runtime_error("cell edge " + std::to_string(k + 1) + " (" + std::to_string(cell.L[k]) +
                                 " m) is shorter than twice the kernel support (" +
                                 std::to_string(2 * cutoff) + " m): enlarge the box or lower h");
      }
    }
    if (!candidates_valid(x, cell, cutoff)) {
      search(x, cell, cutoff);
      start = cand_start_;
      index = cand_;
      image.resize(cand_.size());
      d.resize(cand_.size());
      w.resize(cand_.size());
      f.resize(cand_.size());
    }
    // Every candidate's displacement, in place; a candidate in the skin, beyond
    // the support, gets W = F = 0 and so adds exact zeros to every pair sum:
    // the sums equal those over the pairs within the support alone, whenever
    // the search ran (a resumed run, any thread count).
    const double rc2 = cutoff * cutoff;
#pragma omp parallel for schedule(static)
    for (int i = 0; i < n; ++i) {
      const Vec<D> xi = x[i];
      for (int s = start[i]; s < start[i + 1]; ++s) {
        int img;
        d[s] = cell.displacement(xi, x[index[s]], img);
        image[s] = static_cast<signed char>(img);
        const double r2 = d[s].squaredNorm();
        if (r2 < rc2) {
          const double r = std::sqrt(r2);
          w[s] = kernel.W(r);
          f[s] = kernel.dWdr(r) / r;
        } else {
          w[s] = 0.0;
          f[s] = 0.0;
        }
      }
    }
  }

  // One neighbour cell of a stencil: the images of its particles sit at
  // x_j + shift; `image` is the Lees-Edwards image index (velocity jump).
  struct StencilEntry {
    int cell;
    signed char image;
    Vec<D> shift;
  };

  // Cells holding all particles within `cutoff` of any point in cell c,
  // including the Lees-Edwards shifted row across the y boundaries. Since
  // every edge is at least twice the cutoff, at most one image of a particle
  // lies within the cutoff, so an entry listed with two shifts is harmless.
  void stencil(int c, const Cell<D>& cell, double cutoff, std::vector<StencilEntry>& out) const {
    out.clear();
    std::array<int, D> ci;
    int rest = c;
    for (int k = 0; k < D; ++k) {
      ci[k] = rest % nc_[k];
      rest /= nc_[k];
    }
    auto wrap = [](int raw, int n, int& k) {
      k = raw >= 0 ? raw / n : -((-raw + n - 1) / n);
      return raw - k * n;
    };
    const int zr = (D == 3) ? 1 : 0;
    for (int dz = -zr; dz <= zr; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        int ky;
        const int cy = wrap(ci[1] + dy, nc_[1], ky);
        const int image = cell.sheared() ? ky : 0;
        int xlo = ci[0] - 1, xhi = ci[0] + 1;
        if (image != 0) {
          // j's image is displaced by image*offset: x_j in [x_i - image*offset +- cutoff].
          const double lo = ci[0] * cs_[0] - image * cell.offset - cutoff;
          const double hi = (ci[0] + 1) * cs_[0] - image * cell.offset + cutoff;
          xlo = static_cast<int>(std::floor(lo / cs_[0]));
          xhi = static_cast<int>(std::floor(hi / cs_[0]));
        }
        for (int cx = xlo; cx <= xhi; ++cx) {
          int kx;
          const int wx = wrap(cx, nc_[0], kx);
          StencilEntry e;
          e.cell = wx + nc_[0] * cy;
          e.image = static_cast<signed char>(image);
          e.shift = Vec<D>::Zero();
          e.shift[0] = kx * cell.L[0] + image * cell.offset;
          e.shift[1] = ky * cell.L[1];
          if constexpr (D == 3) {
            int kz;
            const int cz = wrap(ci[2] + dz, nc_[2], kz);
            e.cell += nc_[0] * nc_[1] * cz;
            e.shift[2] = kz * cell.L[2];
          }
          out.push_back(e);
        }
      }
    }
  }

 private:
  std::array<int, D> nc_{};
  std::array<double, D> cs_{};
  std::vector<int> cell_of_, cell_start_, sorted_;
  std::vector<Vec<D>> xs_;
  std::vector<int> stencil_start_;
  std::vector<StencilEntry> stencil_;
  struct Buffer {
    std::vector<int> j;
    std::vector<signed char> image;
    std::vector<Vec<D>> d;
  };
  std::vector<Buffer> buffers_;
  // Candidates (CSR, ascending j per particle) and what they were listed for.
  std::vector<int> cand_start_, cand_;
  std::vector<Vec<D>> x_listed_;
  Vec<D> L_listed_ = Vec<D>::Zero();
  double shear_listed_ = 0, offset_listed_ = 0, cutoff_listed_ = 0, skin_listed_ = 0;
  long searches_ = 0;

  bool candidates_valid(const std::vector<Vec<D>>& x, const Cell<D>& cell, double cutoff) const {
    if (skin <= 0 || x.size() != x_listed_.size() || cand_start_.size() != x.size() + 1 || cutoff != cutoff_listed_ ||
        cell.L != L_listed_ || cell.shear_rate != shear_listed_) {
      return false;
    }
    const int n = static_cast<int>(x.size());
    double dmax2 = 0;
#pragma omp parallel for schedule(static) reduction(max : dmax2)
    for (int i = 0; i < n; ++i) {
      int img;
      dmax2 = std::max(dmax2, cell.displacement(x[i], x_listed_[i], img).squaredNorm());
    }
    double doff = 0;
    if (cell.sheared()) {
      doff = std::fmod(std::fabs(cell.offset - offset_listed_), cell.L[0]);
      doff = std::min(doff, cell.L[0] - doff);
    }
    return 2.0 * std::sqrt(dmax2) + 2.0 * doff < skin_listed_;
  }

  // The cell-list search for candidates within cutoff (1 + skin); the skin is
  // narrowed where the cell is too small for it (every candidate must be
  // within half a cell edge, so that its minimum image is the listed one).
  void search(const std::vector<Vec<D>>& x, const Cell<D>& cell, double cutoff) {
    ++searches_;
    const int n = static_cast<int>(x.size());
    double s = std::max(0.0, skin);
    for (int k = 0; k < D; ++k) s = std::min(s, cell.L[k] / (2.0 * cutoff) - 1.0);
    const double rl = cutoff * (1.0 + std::max(0.0, s));
    for (int k = 0; k < D; ++k) {
      nc_[k] = std::max(1, static_cast<int>(std::floor(cell.L[k] / rl)));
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
    for (int q = 0; q < n; ++q) xs_[q] = x[sorted_[q]];
    // Each cell's stencil (the Lees-Edwards rows move with the offset):
    // neighbour cells with the image shift that applies to every particle in them.
    stencil_start_.assign(ncells + 1, 0);
    stencil_.clear();
    {
      std::vector<StencilEntry> entries;
      for (int c = 0; c < ncells; ++c) {
        stencil(c, cell, rl, entries);
        stencil_.insert(stencil_.end(), entries.begin(), entries.end());
        stencil_start_[c + 1] = static_cast<int>(stencil_.size());
      }
    }
    const double rl2 = rl * rl;
    cand_start_.assign(n + 1, 0);
    buffers_.resize(static_cast<size_t>(omp_get_max_threads()));
#pragma omp parallel
    {
      const int nt = omp_get_num_threads(), tid = omp_get_thread_num();
      const int lo = static_cast<int>(static_cast<long long>(n) * tid / nt);
      const int hi = static_cast<int>(static_cast<long long>(n) * (tid + 1) / nt);
      std::vector<int>& out = buffers_[static_cast<size_t>(tid)].j;
      out.clear();
      for (int i = lo; i < hi; ++i) {
        const int c = cell_of_[i];
        const Vec<D> xi = x[i];
        const size_t before = out.size();
        for (int k = stencil_start_[c]; k < stencil_start_[c + 1]; ++k) {
          const StencilEntry& e = stencil_[k];
          const Vec<D> xi_shifted = xi - e.shift;
          for (int q = cell_start_[e.cell]; q < cell_start_[e.cell + 1]; ++q) {
            if ((xi_shifted - xs_[q]).squaredNorm() < rl2) {
              const int j = sorted_[q];
              if (j != i) out.push_back(j);
            }
          }
        }
        // Ascending j, each once (a small cell's stencil may list a cell twice).
        std::sort(out.begin() + static_cast<long>(before), out.end());
        out.erase(std::unique(out.begin() + static_cast<long>(before), out.end()), out.end());
        cand_start_[i + 1] = static_cast<int>(out.size() - before);
      }
#pragma omp barrier
#pragma omp single
      {
        for (int i = 0; i < n; ++i) cand_start_[i + 1] += cand_start_[i];
        cand_.resize(cand_start_[n]);
      }
      std::copy(out.begin(), out.end(), cand_.begin() + cand_start_[lo]);
    }
    x_listed_ = x;
    L_listed_ = cell.L;
    shear_listed_ = cell.shear_rate;
    offset_listed_ = cell.offset;
    cutoff_listed_ = cutoff;
    skin_listed_ = rl - cutoff;
  }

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
